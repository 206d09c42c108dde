"""Teams for the match room's tests: a seeded pusher and a pusher that misbehaves on cue."""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from robocup97.field import ATTACKER, GOALIE, Drive
from robocup97.lineup import Lineup
from robocup97.referee import MatchRules
from robocup97.teams import Team

SHORT = MatchRules(match_seconds=3.0)  # 90 steps
HOLO = dataclasses.replace(ATTACKER, drive=Drive.HOLONOMIC)


class Pusher(Team):
    """Drives everything forward; seeded wobble so seeds matter to the team too."""

    name = "Pushers"

    def __init__(self, robots: tuple = (GOALIE,) + (ATTACKER,) * 4) -> None:
        self.robots = robots
        self.steps = 0

    def lineup(self) -> Lineup:
        return Lineup(self.name, self.robots, ("truth",) * 5)

    def reset(self, seed: int) -> None:
        self.rng = np.random.default_rng(seed)
        self.steps = 0

    def act(self, observations, infos):
        assert len(observations) == 5 and len(infos) == 5
        self.steps += 1
        out = []
        for spec in self.robots:
            if spec.drive is Drive.PWS:
                out.append(int(self.rng.choice([5, 7, 8, 8, 8])))
            else:
                out.append(self.rng.uniform(-1, 1, size=3))
        return out


class Faulty(Pusher):
    """A pusher that misbehaves at step ``at`` in the way ``how`` says."""

    name = "Faulty"

    def __init__(
        self, how: str, at: int = 10, robots: tuple = (GOALIE,) + (ATTACKER,) * 4, sleep_s: float = 0.03
    ) -> None:
        super().__init__(robots)
        self.how, self.at, self.sleep_s = how, at, sleep_s

    def reset(self, seed: int) -> None:
        if self.how == "reset":
            raise RuntimeError("cannot find the batteries")
        super().reset(seed)

    def act(self, observations, infos):
        actions = super().act(observations, infos)
        if self.steps < self.at:
            return actions
        how = self.how
        if how == "raise":
            raise ZeroDivisionError("the motor controller divided by zero")
        if how == "sleep":
            time.sleep(self.sleep_s)
            return actions
        if how == "hang":
            while True:
                pass
        if how == "out of space":
            actions[2] = 9
        elif how == "negative":
            actions[3] = -1
        elif how == "float":
            actions[1] = 3.5
        elif how == "none":
            actions[4] = None
        elif how == "string":
            actions[0] = "fast"
        elif how == "nan":
            actions[1] = np.array([0.0, math.nan, 0.0])
        elif how == "booleans":
            actions[1] = [True, False, True]
        elif how == "too big":
            actions[1] = (0.0, 2.0, 0.0)
        elif how == "missing list":
            actions = actions[:4]
        elif how == "six":
            actions = [*actions, 8]
        elif how == "six in an array":
            actions = np.array([*actions, 8])
        elif how == "missing key":
            actions = {k: a for k, a in enumerate(actions) if k != 3}
        elif how == "unknown key":
            actions = {**dict(enumerate(actions)), 7: 8}
        elif how == "not a container":
            actions = None
        return actions
