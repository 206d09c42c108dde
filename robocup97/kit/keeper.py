"""The holonomic line keeper: strafe along a line in front of the goal, clear what comes close."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.field import STEP_SECONDS, RobotSpec
from robocup97.kit.actions import holonomic
from robocup97.kit.brains import Brain
from robocup97.kit.geometry import HALF_GOAL, HALF_LENGTH, bearing, clip, distance, to_robot, to_world
from robocup97.kit.sightings import BALL_X, Record, seen
from robocup97.kit.skills import clearing_point, toward

# Its kernels inline the kit's other kernels and freeze field constants.
jitcache.guard(__file__)

#: :attr:`Brain.kind` of the holonomic keeper.
KEEPER = 2


@dataclass(frozen=True)
class KeeperSettings:
    """A holonomic line keeper's settings (L: ours). Metres, seconds, fractions of top speed."""

    #: Distance of its line in front of the goal line.
    line_offset: float = 0.3
    #: Fraction of the ball's lateral position it follows (1 = all of it, within the mouth).
    follow: float = 0.6
    #: Predict where a ball coming at the goal faster than this (m/s) will cross the line.
    predict_speed: float = 0.3
    #: Clear a ball within this distance of itself ...
    clear_radius: float = 0.5
    #: ... that is at least this much further from the goal line than the keeper (a ball
    #: beside or behind it would be pushed goalwards), driving through it towards the
    #: :func:`clearing_point` this far beyond it.
    clear_ahead: float = 0.1
    clear_through: float = 0.3
    #: Position gain (fraction of top speed per metre of error) and top speed fraction.
    gain: float = 3.0
    speed: float = 1.0


KEEPER_SETTINGS = KeeperSettings()


class HolonomicKeeper(Brain):
    """A keeper on an omnidirectional drive: it faces the field and strafes along a line
    ``line_offset`` in front of its goal, following the ball's lateral position (or the
    predicted crossing point of a ball coming at the goal), and clears a ball that comes
    within ``clear_radius`` in front of it, driving through it away from the goal (see
    :class:`KeeperSettings`). Its pose comes from odometry with goal fixes; without one
    it turns on the spot to find a goal."""

    kind = KEEPER
    fields = (
        *((name, np.float64) for name in KeeperSettings.__dataclass_fields__),
        ("has_last_ball", np.bool_),
        ("last_bx", np.float64),
        ("last_by", np.float64),
    )

    def __init__(self, spec: RobotSpec, settings: KeeperSettings = KEEPER_SETTINGS) -> None:
        self.body, self.settings = spec, settings

    def reset(self, row: np.void, rng: np.random.Generator) -> None:
        super().reset(row, rng)
        for name in KeeperSettings.__dataclass_fields__:
            row[name] = getattr(self.settings, name)


@njit(cache=True)
def holonomic_keeper(r: Record, p: np.ndarray) -> tuple[float, float, float]:
    """:class:`HolonomicKeeper` ``r``'s command for points row ``p``."""
    if not r.has_pose:
        return holonomic(0.0, 0.0, 1.0)
    pose = (r.x, r.y, r.heading)
    x, h = r.x, r.heading
    line_x = -HALF_LENGTH + r.line_offset
    target_y = 0.0
    if seen(p, BALL_X):
        ball = (p[BALL_X], p[BALL_X + 1])
        bx, by = to_world(pose, ball)
        if distance(ball) < r.clear_radius and bx > x + r.clear_ahead:
            forward, leftward = toward(to_robot(pose, clearing_point((bx, by), r.clear_through)), r.speed)
            return holonomic(forward, leftward, clip(2.0 * bearing(ball)))
        target_y = r.follow * by
        if r.has_last_ball:
            vx, vy = (bx - r.last_bx) / STEP_SECONDS, (by - r.last_by) / STEP_SECONDS
            if vx < -r.predict_speed and bx > line_x:
                target_y = by + vy * (line_x - bx) / vx
        r.has_last_ball, r.last_bx, r.last_by = True, bx, by
    else:
        r.has_last_ball = False
    target_y = clip(target_y, -HALF_GOAL, HALF_GOAL)
    ex, ey = to_robot(pose, (line_x, target_y))
    forward, leftward = clip(r.gain * ex, -r.speed, r.speed), clip(r.gain * ey, -r.speed, r.speed)
    return holonomic(forward, leftward, clip(-2.0 * h))
