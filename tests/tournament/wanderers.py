"""Small teams for the runner's end-to-end tests, loaded by file path like a user's own team.

``Wanderers`` drives random PWS primitives from its seeded generator (so seeded replays
are reproducible); ``Roamers`` and ``Ramblers`` are the same under other names (a league
needs distinct teams); ``Crasher`` does the same but raises at step 5, like a buggy team.
"""

from __future__ import annotations

import numpy as np

from robocup97.field import ATTACKER, GOALIE
from robocup97.lineup import Lineup
from robocup97.teams import Team


class Wanderers(Team):
    name = "Wanderers"

    def lineup(self) -> Lineup:
        return Lineup(self.name, (GOALIE,) + (ATTACKER,) * 4, ("truth",) * 5)

    def reset(self, seed: int) -> None:
        self.rng = np.random.default_rng(seed)

    def act(self, observations, infos):
        return [int(a) for a in self.rng.integers(0, 9, size=5)]


class Crasher(Wanderers):
    name = "Crasher"

    def act(self, observations, infos):
        if infos[0]["step"] >= 5:
            raise RuntimeError("Crasher.act fails at step 5")
        return super().act(observations, infos)


class Roamers(Wanderers):
    name = "Roamers"


class Ramblers(Wanderers):
    name = "Ramblers"
