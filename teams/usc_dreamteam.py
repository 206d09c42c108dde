"""USC Dreamteam (USC/ISI, RoboCup-97): robust, simple, every robot on its own.

Known (``shared/design/FACTS.md``, opponents): five converted toy trucks, each fully
autonomous with an **on-board** camera and computer (so no radio-video noise:
``ONBOARD``), one shared architecture with different roles (goalkeeper, defender,
forwards), and "least sophistication" for robustness. They drew 2-2 and 0-0 with the
Trackies and shared the 1997 title; two of the Trackies' goals were USC own goals.

Ours (assumptions): the trucks are PWS-driven (tank-steered) like the Trackies' cars,
with the same wide-lens forward camera, except the goalkeeper, which (like every goalie
here) looks through an omnidirectional mirror; the behaviours and their settings below. The
roles share one skill set (:class:`~robocup97.kit.striker.Striker` and :class:`Guard`),
differing only in how far from home they go.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.calibration import team_defaults
from robocup97.field import CAR, Role, VisionLink
from robocup97.kit.actions import pws_actions, pws_primitive
from robocup97.kit.brains import Brain, BrainTeam, check_setting
from robocup97.kit.sightings import BALL_X, seen
from robocup97.kit.striker import Striker, striker
from robocup97.knobs import Knob
from robocup97.lineup import Lineup

jitcache.guard(__file__)

#: The settings :mod:`robocup97.calibration` may fit (``python -m robocup97.study.calibrate``).
KNOBS = (
    Knob(
        "aim_cone", 0.15, 0.8, 0.35, "rad",
        "how squarely a USC forward must face its target before it drives (smaller: "
        "straighter pushes, more time turning)",
    ),
    Knob(
        "think_every", 1, 6, 1, "frames",
        "frames per decision of USC's on-board computers (30 / think_every decisions a second)",
        integer=True,
    ),
)  # fmt: skip
#: Their defaults: the shipped calibration's values, else the priors.
DEFAULTS = team_defaults(__name__, KNOBS)

#: A converted toy truck: PWS, camera and computer on board (body numbers as the generic car's, L).
TRUCK = dataclasses.replace(CAR, vision=VisionLink.ONBOARD)
#: The goalkeeper truck (starts on its goal line, like every goalie).
KEEPER_TRUCK = dataclasses.replace(TRUCK, role=Role.GOALIE)


@dataclass(frozen=True)
class GuardSettings:
    """How a guarding robot reacts (L). ``reach``: rush a ball nearer than this (m);
    ``burst``: frames a rush lasts, after which it backs up as many frames to its spot."""

    reach: float = 0.9
    burst: int = 30


GUARD = 3


class Guard(Brain):
    """Goalkeeper and defender: stay home, turn to face the ball, rush a ball that comes
    within ``reach`` for ``burst`` frames, then back up the same number of frames (dead
    reckoning by counting: the least sophisticated way home). A kick-off ends a rush."""

    kind = GUARD
    goals = ()  # it never looks at a goal
    fields = (("reach", np.float64), ("burst", np.int64), ("rushing", np.int64), ("backing", np.int64))

    def __init__(self, settings: GuardSettings) -> None:
        self.settings = settings

    def reset(self, row: np.void, rng: np.random.Generator) -> None:
        super().reset(row, rng)
        row["reach"], row["burst"] = self.settings.reach, self.settings.burst


@njit(cache=True)
def guard(r, p):
    """:class:`Guard` ``r``'s primitive for points row ``p``."""
    if r.backing > 0:
        r.backing -= 1
        return pws_primitive(-1.0, 0.0)
    bx, by = p[BALL_X], p[BALL_X + 1]
    if r.rushing > 0:
        r.rushing -= 1
        if r.rushing == 0:
            r.backing = r.burst
        if seen(p, BALL_X):
            return pws_primitive(1.0, 2.0 * by / (0.1 if bx < 0.1 else bx))  # max(bx, 0.1)
        return pws_primitive(1.0, 0.0)
    if not seen(p, BALL_X):
        return pws_primitive(0.0, 1.0)
    if bx * bx + by * by < r.reach * r.reach and bx > 0:
        r.rushing = r.burst
        return pws_primitive(1.0, 0.0)
    if abs(by) > 0.3 * abs(bx) or bx < 0:
        return pws_primitive(0.0, 1.0 if by > 0 else -1.0)
    return pws_primitive(0.0, 0.0)


@njit(cache=True)
def _think(points, rows, think, actions):
    """The team's step (see :class:`~robocup97.kit.brains.BrainTeam`)."""
    for k in range(rows.shape[0]):
        r = rows[k]
        if r.kickoff:
            r.kickoff = False
            if r.kind == GUARD:
                r.rushing = r.backing = 0
        if think or not r.has_last:
            actions[k] = guard(r, points[k]) if r.kind == GUARD else striker(r, points[k])
            r.has_last = True
    return False, pws_actions(actions)


class UscDreamteam(BrainTeam):
    """Robot 0 goalkeeper, robot 1 defender, robots 2-4 forwards.

    Strength settings: ``keeper`` and ``defender`` (:class:`GuardSettings`), the
    forwards' ``aim_cone`` (rad: how straight they must face their target before
    driving) and ``think_every`` (frames per decision). The defaults of ``aim_cone`` and
    ``think_every`` are the shipped calibration's (:data:`KNOBS`, :mod:`robocup97.calibration`).
    """

    name = "USC Dreamteam"
    knobs = KNOBS
    positions = ("keeper", "defender", "forward", "forward", "forward")
    colours = ((153, 0, 0), (255, 204, 0))
    kernel = staticmethod(_think)

    def __init__(
        self,
        keeper: GuardSettings = GuardSettings(reach=0.8, burst=25),
        defender: GuardSettings = GuardSettings(reach=1.6, burst=45),
        aim_cone: float = DEFAULTS["aim_cone"],
        think_every: int = DEFAULTS["think_every"],
    ) -> None:
        check_setting(self.name, "aim_cone", aim_cone, 0.01, math.pi)
        self.keeper, self.defender, self.aim_cone = keeper, defender, aim_cone
        super().__init__(think_every)

    def lineup(self) -> Lineup:
        return Lineup(self.name, (KEEPER_TRUCK,) + (TRUCK,) * 4, (self.observation,) * 5)

    def make_brains(self) -> list[Brain]:
        return [
            Guard(self.keeper),
            Guard(self.defender),
            *(Striker(aim_cone=self.aim_cone) for _ in range(3)),
        ]
