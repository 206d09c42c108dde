"""``trackies_plus``: the Trackies' robots with attackers learnt beyond the paper (not a 1997 team).

Same bodies, cameras, video link, nine primitives and goal reward as the Trackies; robot 0
is the Trackies' rule-based mirror goalie (:class:`robocup97_teams.trackies.RuleGoalie`).
The four attackers play the learned plus model (:mod:`robocup97.learning.plus`, PPO's
policy as a table over the plus states) and nothing else: each frame the attacker's
``blobs`` observation and its own memory make the plus state
(:func:`robocup97.learning.plus.senses.plus_state`, the very function the training world
calls), and the held decision rule on the model
(:func:`robocup97.learning.plus.learner.choose`, the rule of training) is the action
(both in one compiled call, :func:`~robocup97.learning.plus.learner.act_on_blobs`). No search reflex, no
override: a lost ball is found because finding it was learnt. At a kick-off each
attacker forgets what it saw and held (the referee re-placed everybody).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from robocup97_teams.trackies import GOALIE_RULES, GoalieRules, RuleGoalie

from robocup97.field import ATTACKER, GOALIE
from robocup97.kit.brains import kickoff_in
from robocup97.kit.eyes import eyes_for
from robocup97.learning.plus import SAMPLED, PlusModel, load_plus
from robocup97.learning.plus.learner import CONTROL_SIZE, act_on_blobs, reset_control
from robocup97.learning.plus.senses import BLOB_DIVISORS, fresh_memory
from robocup97.lineup import Lineup
from robocup97.teams import Team
from robocup97.vision.observe import BLOBS_SIZE

#: The shipped model (``python -m robocup97.train plus --ship`` regenerates it).
MODEL = Path(__file__).resolve().parent / "data" / "trackies_plus.npz"


class PlusAttacker:
    """One attacker: its vision memory, its held primitive and its decision stream (draws, tie-breaks)."""

    def __init__(self, model: PlusModel, sample: bool = SAMPLED) -> None:
        self.values = np.ascontiguousarray(model.values)
        self.max_hold, self.sample = model.settings.max_hold_steps, bool(sample)
        self.memory = fresh_memory()
        self.control = np.zeros(CONTROL_SIZE, dtype=np.int64)
        self.out = np.zeros(5, dtype=np.int64)
        self.rng = np.random.default_rng(0)
        # Compile (or load from numba's cache) the kernels now, not in a timed act().
        self.act(np.zeros(BLOBS_SIZE, dtype=np.float32), {})
        self.restart()

    def restart(self) -> None:
        """Forget what was seen and held (a kick-off)."""
        self.memory[:] = fresh_memory()
        reset_control(self.control)

    def act(self, observation: np.ndarray, info: dict) -> int:
        if info.get("events") and kickoff_in(info):
            self.restart()
        values = np.asarray(observation, dtype=np.float32)
        if values.shape != (BLOBS_SIZE,):
            raise ValueError(
                f"a plus attacker reads a blobs observation of {BLOBS_SIZE} values, got {values.shape}"
            )
        return int(act_on_blobs(values, BLOB_DIVISORS, self.memory, self.control, self.out, self.values,
                                self.max_hold, self.sample, self.rng))  # fmt: skip


class TrackiesPlus(Team):
    """Robot 0 the Trackies' rule-based goalie, robots 1-4 plus attackers.

    ``model``: a :class:`~robocup97.learning.plus.PlusModel`, or None for the shipped
    ``teams/data/trackies_plus.npz``; ``goalie``: the goalie's :class:`GoalieRules`;
    ``sample``: how the attackers decide (:data:`robocup97.learning.plus.SAMPLED`).
    """

    name = "Trackies+"
    positions = ("goalie", "attacker", "attacker", "attacker", "attacker")
    colours = ((255, 255, 255), (0, 120, 200))

    def __init__(
        self, model: PlusModel | None = None, goalie: GoalieRules = GOALIE_RULES, sample: bool = SAMPLED
    ) -> None:
        if model is None:
            model = load_plus(MODEL)
        if not isinstance(model, PlusModel):
            raise TypeError(
                f"TrackiesPlus: model must be a PlusModel (see load_plus), got {type(model).__name__}"
            )
        self.model = model
        self.goalie = RuleGoalie(goalie)
        self.goalie_eyes = eyes_for("blobs", (GOALIE,))
        self.attackers = [PlusAttacker(model, sample) for _ in range(4)]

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
