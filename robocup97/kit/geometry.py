"""Frame geometry for the kit: the field's half-sizes, and compiled point arithmetic.

Points are ``(forward, leftward)`` metres in a robot's own frame, or ``(x, y)`` metres in
the team's *attacking frame*: the goal the team attacks at ``x = +HALF_LENGTH``, its own
goal at ``-HALF_LENGTH``, ``y`` to the left looking at the attacked goal, angles
counter-clockwise. Every function here is numba-compiled and callable from Python too.
"""

from __future__ import annotations

import math

from numba import njit

from robocup97.field import WORLD

_FIELD = WORLD.field
#: Half the field's length and width, half the goal mouth, and the goal boxes' depth (m).
HALF_LENGTH = _FIELD.half_length
HALF_WIDTH = _FIELD.half_width
HALF_GOAL = _FIELD.goal_width / 2.0
GOAL_DEPTH = _FIELD.goal_depth
TAU = 2.0 * math.pi

#: A point in the robot frame (forward m, leftward m) or the attacking frame (x, y m).
Point = tuple[float, float]
#: A robot's pose in the attacking frame: x, y (m), heading (rad, counter-clockwise from +x).
Pose = tuple[float, float, float]


@njit(cache=True)
def hypot(x: float, y: float) -> float:
    """``math.hypot`` for the kernels and for Python callers alike."""
    return math.hypot(x, y)


@njit(cache=True)
def bearing(p: Point) -> float:
    """Angle of a robot-frame point, counter-clockwise from straight ahead (rad)."""
    return math.atan2(p[1], p[0])


@njit(cache=True)
def distance(p: Point) -> float:
    """Distance of a robot-frame point from the robot (m)."""
    return hypot(p[0], p[1])


@njit(cache=True)
def wrap(angle: float) -> float:
    """An angle in [-pi, pi)."""
    return (angle + math.pi) % TAU - math.pi


@njit(cache=True)
def clip(v: float, lo: float = -1.0, hi: float = 1.0) -> float:
    """``v`` within ``[lo, hi]``."""
    return lo if v < lo else hi if v > hi else v


@njit(cache=True)
def to_world(pose: Pose, p: Point) -> Point:
    """A robot-frame point in the attacking frame, given the robot's pose there."""
    x, y, h = pose
    c, s = math.cos(h), math.sin(h)
    return x + c * p[0] - s * p[1], y + s * p[0] + c * p[1]


@njit(cache=True)
def to_robot(pose: Pose, w: Point) -> Point:
    """An attacking-frame point in the robot frame."""
    x, y, h = pose
    c, s = math.cos(h), math.sin(h)
    dx, dy = w[0] - x, w[1] - y
    return c * dx + s * dy, -s * dx + c * dy
