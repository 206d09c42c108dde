"""RMIT Raiders (Melbourne, RoboCup-97): omnidirectional drive, enthusiastic chaos.

Known (``shared/design/FACTS.md``, opponents): five autonomous robots (so on-board
vision: ``ONBOARD``); the Engineering Challenge Award for a novel omnidirectional drive
(``HOLONOMIC``); 1997-era play was chaotic, robots "headed off in the wrong direction,
kicked own goals"; their first match win came in 1999. They lost 0-1 to the Trackies.

Ours (assumptions): the tactics below. Four *swarmers* make for the ball by the
straightest path (a holonomic robot needs no turning to move), pushing it whichever way
they arrive, and now and then lose the plot and wander off in a random direction for a
while (``confusion``); a holonomic line keeper (looking through a mirror, like every
goalie here) guards the goal.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.calibration import team_defaults
from robocup97.field import CAR, STEP_SECONDS, Drive, Role, VisionLink
from robocup97.kit.actions import holonomic, holonomic_actions
from robocup97.kit.brains import Brain, BrainTeam, check_setting, holonomic_turn_begins, holonomic_turn_ends
from robocup97.kit.geometry import bearing, clip, distance
from robocup97.kit.keeper import HolonomicKeeper, KeeperSettings, holonomic_keeper
from robocup97.kit.sightings import BALL_X, seen
from robocup97.knobs import Knob
from robocup97.lineup import Lineup

jitcache.guard(__file__)

#: The settings :mod:`robocup97.calibration` may fit (``python -m robocup97.study.calibrate``).
KNOBS = (
    Knob(
        "confusion", 0.0, 8.0, 2.0, "per robot per minute",
        "how often an RMIT swarmer loses the plot and wanders off ('headed off in the wrong "
        "direction')",
    ),
    Knob("speed", 0.4, 1.0, 0.9, "of top speed", "the speed RMIT's omnidirectional drives run at"),
)  # fmt: skip
#: Their defaults: the shipped calibration's values, else the priors.
DEFAULTS = team_defaults(__name__, KNOBS)

#: An omnidirectional-drive robot with an on-board camera (body numbers as the generic car's, L).
OMNI_ROBOT = dataclasses.replace(CAR, drive=Drive.HOLONOMIC, vision=VisionLink.ONBOARD)
OMNI_KEEPER = dataclasses.replace(OMNI_ROBOT, role=Role.GOALIE)
#: The keeper follows the ball less and never predicts a shot (a simpler keeper than UTTORI's).
RMIT_KEEPER = KeeperSettings(follow=0.5, predict_speed=math.inf, speed=0.7)

SWARMER = 5
#: A swarmer draws its random numbers in blocks of this many (one numpy call per block);
#: its record holds two blocks, and the team tops them up between steps.
BLOCK = 1024


class Swarmer(Brain):
    """Straight at the ball, turning to keep it in view; spin when it is lost. With
    ``confusion`` episodes per minute it wanders off in a random direction for
    ``confusion_seconds``."""

    kind = SWARMER
    goals = ()  # it never looks at a goal
    fields = (
        ("speed", np.float64),
        ("p_confused", np.float64),
        ("confused_steps", np.int64),
        ("confused", np.int64),
        ("wander_f", np.float64),
        ("wander_l", np.float64),
        ("wander_t", np.float64),
        ("next", np.int64),
        ("draws", np.float64, (2 * BLOCK,)),
    )

    def __init__(self, speed: float, confusion: float, confusion_seconds: float) -> None:
        self.speed = speed
        self.p_confused = confusion / 60.0 * STEP_SECONDS
        self.confused_steps = max(1, round(confusion_seconds / STEP_SECONDS))
        self.rng: np.random.Generator | None = None

    def reset(self, row: np.void, rng: np.random.Generator) -> None:
        super().reset(row, rng)
        row["speed"], row["p_confused"] = self.speed, self.p_confused
        row["confused_steps"] = self.confused_steps
        self.rng = rng
        row["draws"] = rng.random(2 * BLOCK)

    def refill(self, row: np.void) -> None:
        """A used block out, the next one in (the draws stay the generator's stream, in order)."""
        if row["next"] >= BLOCK:
            draws = row["draws"]
            draws[:BLOCK] = draws[BLOCK:]
            draws[BLOCK:] = self.rng.random(BLOCK)
            row["next"] -= BLOCK


@njit(cache=True)
def _uniform(r):
    r.next += 1
    return r.draws[r.next - 1]


@njit(cache=True)
def swarmer(r, p):
    """:class:`Swarmer` ``r``'s command for points row ``p`` (at most two draws a step)."""
    if r.confused > 0:
        r.confused -= 1
        return r.wander_f, r.wander_l, r.wander_t
    if _uniform(r) < r.p_confused:
        angle = 2.0 * math.pi * _uniform(r)
        r.confused = r.confused_steps
        wander = holonomic(math.cos(angle) * r.speed, math.sin(angle) * r.speed, 0.0)
        r.wander_f, r.wander_l, r.wander_t = wander
        return wander
    if not seen(p, BALL_X):
        return holonomic(0.0, 0.0, 0.8)
    ball = (p[BALL_X], p[BALL_X + 1])
    d = distance(ball)
    if d == 0.0:
        d = 1.0
    return holonomic(ball[0] / d * r.speed, ball[1] / d * r.speed, clip(2.0 * bearing(ball)))


@njit(cache=True)
def _think(points, rows, think, actions):
    """The team's step (see :class:`~robocup97.kit.brains.BrainTeam`); True when a
    swarmer has used up a block of draws."""
    refill = False
    for k in range(rows.shape[0]):
        r, p = rows[k], points[k]
        if holonomic_turn_begins(r, p, think):
            actions[k] = swarmer(r, p) if r.kind == SWARMER else holonomic_keeper(r, p)
            refill |= r.next >= BLOCK
        holonomic_turn_ends(r, actions[k])
    return refill, holonomic_actions(actions)


class RmitRaiders(BrainTeam):
    """Robot 0 a holonomic line keeper, robots 1-4 swarmers.

    Strength settings: ``speed`` (fraction of top speed), ``confusion`` (wander episodes
    per robot per minute), ``confusion_seconds``, ``keeper`` (:class:`KeeperSettings`),
    ``think_every``. The defaults of ``speed`` and ``confusion`` are the shipped
    calibration's (:data:`KNOBS`, :mod:`robocup97.calibration`).
    """

    name = "RMIT Raiders"
    knobs = KNOBS
    positions = ("keeper", "swarmer", "swarmer", "swarmer", "swarmer")
    colours = ((0, 51, 153), (230, 0, 0))
    holonomic = True
    kernel = staticmethod(_think)

    def __init__(
        self,
        speed: float = DEFAULTS["speed"],
        confusion: float = DEFAULTS["confusion"],
        confusion_seconds: float = 2.0,
        keeper: KeeperSettings = RMIT_KEEPER,
        think_every: int = 1,
    ) -> None:
        check_setting(self.name, "speed", speed, 0.05, 1.0)
        check_setting(self.name, "confusion", confusion, 0.0, 60.0)
        check_setting(self.name, "confusion_seconds", confusion_seconds, STEP_SECONDS, 60.0)
        self.speed, self.confusion, self.confusion_seconds, self.keeper = (
            speed,
            confusion,
            confusion_seconds,
            keeper,
        )
        super().__init__(think_every)

    def lineup(self) -> Lineup:
        return Lineup(self.name, (OMNI_KEEPER,) + (OMNI_ROBOT,) * 4, (self.observation,) * 5)

    def make_brains(self) -> list[Brain]:
        return [
            HolonomicKeeper(OMNI_KEEPER, self.keeper),
            *(Swarmer(self.speed, self.confusion, self.confusion_seconds) for _ in range(4)),
        ]

    def refill(self) -> None:
        for brain, row in zip(self.brains, self.rows, strict=True):
            if isinstance(brain, Swarmer):
                brain.refill(row)
