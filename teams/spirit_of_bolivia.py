"""The Spirit of Bolivia (RoboCup-97): minimal reactive control.

Known (``shared/design/FACTS.md``, opponents, **L**): believed to be a USC-related team
built on minimal reactive control: a few simple behaviours, little state. It beat the
Trackies 1-0 in an exhibition match.

Ours (assumptions): PWS trucks with an on-board wide-lens camera, like USC's (the
goalkeeper, like every goalie here, looks through a mirror); the four
reflexes below, with no memory at all from one frame to the next. The first (do not
push towards your own goal) is the least any ball-pushing team had: without it these
robots put most of their goals into their own net.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.calibration import team_defaults
from robocup97.field import CAR, Role, VisionLink
from robocup97.kit.actions import pws_actions, pws_primitive
from robocup97.kit.brains import Brain, BrainTeam, check_setting
from robocup97.kit.sightings import BALL_X, OWN, ROBOT_X, seen
from robocup97.kit.skills import own_goal_beyond, steer_pws
from robocup97.knobs import Knob
from robocup97.lineup import Lineup
from robocup97.world.drive import PWS_STOP

jitcache.guard(__file__)

#: The settings :mod:`robocup97.calibration` may fit (``python -m robocup97.study.calibrate``).
KNOBS = (
    Knob(
        "aim_cone", 0.2, 1.0, 0.5, "rad",
        "how squarely a Bolivia robot must face the ball before it drives at it",
    ),
    Knob(
        "think_every", 1, 6, 1, "frames", "frames per decision of Bolivia's on-board computers",
        integer=True,
    ),
)  # fmt: skip
#: Their defaults: the shipped calibration's values, else the priors.
DEFAULTS = team_defaults(__name__, KNOBS)

ROBOT = dataclasses.replace(CAR, vision=VisionLink.ONBOARD)
KEEPER = dataclasses.replace(ROBOT, role=Role.GOALIE)
#: The turn of the swerve away from a ball with the robot's own goal beyond it (L): 0.5
#: pivots on one track (the other stopped), so the robot edges forward away from the ball.
SWERVE = 0.5


class Reflexes(Brain):
    """Four reflexes, first match wins, nothing remembered:

    1. the ball in view with its own goal beyond it -> pivot away from the ball on one
       track, never at it;
    2. a ball in view (nearer than ``reach`` m) -> drive at it;
    3. a robot close ahead (``bump`` m, within 30 degrees) -> back away turning;
    4. otherwise -> spin on the spot (always the same way).
    """

    kind = 4
    goals = (OWN,)  # it looks only at its own goal, and only to keep the ball away from it
    fields = (("reach2", np.float64), ("aim_cone", np.float64), ("bump", np.float64))

    def __init__(self, reach: float, aim_cone: float, bump: float = 0.45) -> None:
        self.reach2, self.aim_cone, self.bump = reach * reach, aim_cone, bump

    def reset(self, row: np.void, rng: np.random.Generator) -> None:
        super().reset(row, rng)
        row["reach2"], row["aim_cone"], row["bump"] = self.reach2, self.aim_cone, self.bump


@njit(cache=True)
def reflexes(r, p):
    """:class:`Reflexes` ``r``'s primitive for points row ``p``."""
    ball = seen(p, BALL_X)
    bx, by = p[BALL_X], p[BALL_X + 1]
    if ball and bx * bx + by * by < r.reach2 and own_goal_beyond(p):
        return pws_primitive(1.0, -SWERVE if by >= 0 else SWERVE)  # pivot away from the ball
    if ball and bx * bx + by * by < r.reach2:
        forward, turn = steer_pws((bx, by), r.aim_cone)
        return pws_primitive(forward, turn)
    ox, oy = p[ROBOT_X], p[ROBOT_X + 1]
    if seen(p, ROBOT_X) and 0 < ox < r.bump and abs(oy) < 0.6 * ox:
        return pws_primitive(-1.0, 0.5)
    if ball:  # seen but beyond reach (the goalkeeper): face it
        return pws_primitive(0.0, 1.0 if by > 0 else -1.0) if abs(by) > 0.3 * bx else PWS_STOP
    return pws_primitive(0.0, -1.0)


@njit(cache=True)
def _think(points, rows, think, actions):
    """The team's step (see :class:`~robocup97.kit.brains.BrainTeam`): reflexes have no
    memory, so a kick-off changes nothing."""
    for k in range(rows.shape[0]):
        r = rows[k]
        r.kickoff = False
        if think or not r.has_last:
            actions[k] = reflexes(r, points[k])
            r.has_last = True
    return False, pws_actions(actions)


class SpiritOfBolivia(BrainTeam):
    """Five copies of :class:`Reflexes`; robot 0 only chases balls within ``keeper_reach``.

    Strength settings: ``keeper_reach`` (m), ``aim_cone`` (rad), ``think_every``. The
    defaults of ``aim_cone`` and ``think_every`` are the shipped calibration's
    (:mod:`robocup97.calibration`).
    """

    name = "The Spirit of Bolivia"
    knobs = KNOBS
    positions = ("keeper", "forward", "forward", "forward", "forward")
    colours = ((0, 122, 51), (255, 215, 0))
    kernel = staticmethod(_think)

    def __init__(
        self,
        keeper_reach: float = 1.0,
        aim_cone: float = DEFAULTS["aim_cone"],
        think_every: int = DEFAULTS["think_every"],
    ) -> None:
        check_setting(self.name, "keeper_reach", keeper_reach, 0.0, 10.0)
        check_setting(self.name, "aim_cone", aim_cone, 0.01, math.pi)
        self.keeper_reach, self.aim_cone = keeper_reach, aim_cone
        super().__init__(think_every)

    def lineup(self) -> Lineup:
        return Lineup(self.name, (KEEPER,) + (ROBOT,) * 4, (self.observation,) * 5)

    def make_brains(self) -> list[Brain]:
        reaches = [self.keeper_reach] + [float("inf")] * 4
        return [Reflexes(r, self.aim_cone) for r in reaches]
