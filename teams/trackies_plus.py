"""``trackies_plus``: the Trackies' robots with attackers learnt beyond the paper (not a 1997 team).

Same bodies, cameras, video link, nine primitives and goal reward as the Trackies; robot 0
is the Trackies' rule-based mirror goalie (:class:`robocup97_teams.trackies.RuleGoalie`).
The four attackers play the learned plus model (:mod:`robocup97.learning.plus`) and
nothing else: each frame the attacker's ``blobs`` observation and its own memory make the
plus state (:func:`robocup97.learning.plus.senses.plus_state`, the very function the
training world calls), and the greedy held-primitive choice on the model
(:func:`robocup97.learning.plus.learner.choose`) is the action. No search reflex, no
override: a lost ball is found because finding it was learnt. At a kick-off each
attacker forgets what it saw and held (the referee re-placed everybody).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from robocup97_teams.trackies import GOALIE_RULES, GoalieRules, RuleGoalie, eyes_for, kickoff_in

from robocup97.field import ATTACKER, GOALIE
from robocup97.learning.plus import PlusModel, load_plus
from robocup97.learning.plus.learner import CONTROL_SIZE, choose, reset_control
from robocup97.learning.plus.senses import fresh_memory, pixel_blobs, plus_state
from robocup97.lineup import Lineup
from robocup97.teams import Team

#: The shipped model (``python -m robocup97.train plus --ship`` regenerates it).
MODEL = Path(__file__).resolve().parent / "data" / "trackies_plus.npz"


class PlusAttacker:
    """One attacker: its vision memory, its held primitive and its tie-break stream."""

    def __init__(self, model: PlusModel) -> None:
        self.values = np.ascontiguousarray(model.values)
        self.max_hold = model.settings.max_hold_steps
        self.memory = fresh_memory()
        self.control = np.zeros(CONTROL_SIZE, dtype=np.int64)
        self.out = np.zeros(5, dtype=np.int64)
        self.rng = np.random.default_rng(0)
        self.restart()

    def restart(self) -> None:
        """Forget what was seen and held (a kick-off)."""
        self.memory[:] = fresh_memory()
        reset_control(self.control)

    def act(self, observation: np.ndarray, info: dict) -> int:
        if info.get("events") and kickoff_in(info):
            self.restart()
        state = plus_state(pixel_blobs(observation), self.memory, self.out)
        primitive, _ = choose(self.values, state, self.control, self.max_hold, 0.0, self.rng)
        return int(primitive)


class TrackiesPlus(Team):
    """Robot 0 the Trackies' rule-based goalie, robots 1-4 plus attackers.

    ``model``: a :class:`~robocup97.learning.plus.PlusModel`, or None for the shipped
    ``teams/data/trackies_plus.npz``; ``goalie``: the goalie's :class:`GoalieRules`.
    """

    name = "Trackies+"
    positions = ("goalie", "attacker", "attacker", "attacker", "attacker")
    colours = ((255, 255, 255), (0, 120, 200))

    def __init__(self, model: PlusModel | None = None, goalie: GoalieRules = GOALIE_RULES) -> None:
        if model is None:
            model = load_plus(MODEL)
        if not isinstance(model, PlusModel):
            raise TypeError(
                f"TrackiesPlus: model must be a PlusModel (see load_plus), got {type(model).__name__}"
            )
        self.model = model
        self.goalie = RuleGoalie(goalie)
        self.goalie_eyes = eyes_for("blobs", (GOALIE,))
        self.attackers = [PlusAttacker(model) for _ in range(4)]

    def lineup(self) -> Lineup:
        return Lineup(self.name, (GOALIE,) + (ATTACKER,) * 4, ("blobs",) * 5)

    def reset(self, seed: int) -> None:
        rngs = np.random.default_rng(seed).spawn(5)
        self.goalie.restart()
        for attacker, rng in zip(self.attackers, rngs[1:], strict=True):
            attacker.rng = rng
            attacker.restart()

    def act(self, observations, infos):
        actions = [self.goalie.step(self.goalie_eyes.points(observations[:1]), infos[0])]
        for attacker, observation, info in zip(self.attackers, observations[1:], infos[1:], strict=True):
            actions.append(attacker.act(observation, info))
        return actions
