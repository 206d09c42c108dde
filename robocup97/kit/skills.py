"""Skills: where to drive and how, from what a robot sees (compiled, robot frame unless named).

Each skill returns an intent, a point to drive to or a ``(forward, turn)`` pair, that
:func:`robocup97.kit.actions.pws_primitive` or :func:`~robocup97.kit.actions.holonomic`
turns into an action: steer to a point (PWS :func:`steer_pws`, holonomic :func:`toward`),
get behind the ball (:func:`behind_ball`, :func:`round_the_ball`), push it at the goal
(:func:`attack_point`), clear it (:func:`clearing_point`), keep it from one's own goal
(:func:`own_goal_beyond`), notice being stuck (:func:`stalled`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.kit.geometry import HALF_LENGTH, Point, bearing, clip, distance, hypot, wrap
from robocup97.kit.sightings import BALL_X, OWN, TARGET, Record, seen

# Its kernels inline the kit's other kernels and freeze field constants.
jitcache.guard(__file__)


@njit(cache=True)
def steer_pws(target: Point, aim_cone: float, turn_gain: float = 2.0) -> tuple[float, float]:
    """(forward, turn) that drives a PWS robot at ``target``: spin until it lies within
    ``aim_cone`` (rad) of straight ahead, then drive at it correcting the heading."""
    b = bearing(target)
    turn = clip(turn_gain * b)
    if abs(b) > aim_cone:
        return 0.0, 1.0 if b > 0 else -1.0
    return 1.0, turn


@njit(cache=True)
def behind_ball(ball: Point, goal: Point, offset: float) -> Point:
    """The point ``offset`` m behind the ball on the line from the goal through the ball:
    standing there, a robot that drives at the ball pushes it at the goal."""
    dx, dy = goal[0] - ball[0], goal[1] - ball[1]
    d = hypot(dx, dy)
    if d == 0.0:
        d = 1.0
    return ball[0] - dx / d * offset, ball[1] - dy / d * offset


@njit(cache=True)
def lined_up(ball: Point, goal: Point, tolerance: float) -> bool:
    """True when the robot, the ball and the goal lie on one line within ``tolerance`` (rad)."""
    return abs(wrap(bearing((goal[0] - ball[0], goal[1] - ball[1])) - bearing(ball))) < tolerance


@njit(cache=True)
def attack_point(p: np.ndarray, offset: float, tolerance: float) -> Point:
    """Where an attacker should drive (points row ``p``): through the ball at the goal when
    lined up, else to the point behind the ball; at the ball itself when the goal is not
    in view. (NaN, NaN) when the ball is not in view."""
    if not seen(p, BALL_X):
        return math.nan, math.nan
    ball = (p[BALL_X], p[BALL_X + 1])
    if not seen(p, TARGET):
        return ball
    goal = (p[TARGET], p[TARGET + 1])
    if lined_up(ball, goal, tolerance) or distance(ball) < offset * 0.5:
        return ball
    return behind_ball(ball, goal, offset)


@njit(cache=True)
def clearing_point(ball: Point, distance: float) -> Point:
    """Where a keeper drives to clear a ball (attacking frame): ``distance`` beyond it on the
    line from the centre of its own goal through the ball. Coming from the goal side, it
    pushes the ball away from the goal."""
    dx, dy = ball[0] + HALF_LENGTH, ball[1]
    d = hypot(dx, dy)
    if d == 0.0:
        d = 1.0
    return ball[0] + dx / d * distance, ball[1] + dy / d * distance


@njit(cache=True)
def toward(p: Point, speed: float) -> tuple[float, float]:
    """A holonomic (forward, leftward) at ``speed`` towards a robot-frame point."""
    d = distance(p)
    if d == 0.0:
        d = 1.0
    return p[0] / d * speed, p[1] / d * speed


@njit(cache=True)
def round_the_ball(ball: Point, own: Point, offset: float, wide: float) -> tuple[Point, bool]:
    """Where a robot that sees the ball and, beyond it, its own goal should drive (robot
    frame): to the point ``offset`` m on the own-goal side of the ball, by way of a point
    ``wide`` m beside that when the robot is not yet on that side; True when it is already
    goal-side (then driving at the ball pushes it away from the goal)."""
    ux, uy = own[0] - ball[0], own[1] - ball[1]
    d = hypot(ux, uy)
    if d == 0.0:
        d = 1.0
    ux, uy = ux / d, uy / d
    # The robot (at the origin) relative to the ball, along and across the ball-to-goal line.
    along, across = -ball[0] * ux - ball[1] * uy, ball[0] * uy - ball[1] * ux
    if along > 0.5 * offset and abs(across) < 0.5 * wide:
        return ball, True
    side = 1.0 if across >= 0.0 else -1.0
    spread = wide if along < 0.5 * offset else 0.0
    return (ball[0] + ux * offset - uy * side * spread, ball[1] + uy * offset + ux * side * spread), False


@njit(cache=True)
def own_goal_beyond(p: np.ndarray) -> bool:
    """Whether points row ``p`` shows the ball and, further away, the robot's own goal
    within 60 degrees of it: driving at the ball would push it goalwards."""
    if not (seen(p, BALL_X) and seen(p, OWN)):
        return False
    ball, own = (p[BALL_X], p[BALL_X + 1]), (p[OWN], p[OWN + 1])
    return distance(own) > distance(ball) and abs(wrap(bearing(own) - bearing(ball))) < 1.05


@njit(cache=True)
def same_view(r: Record, p: np.ndarray) -> bool:
    """Whether what robot ``r`` sees (ball and both goal centres) is as in its last frame (to
    a centimetre: pixel-quantised blobs of a still scene repeat exactly); remembers it."""
    same = True
    for j, col in enumerate((BALL_X, BALL_X + 1, TARGET, OWN)):
        a, b = p[col], r.last_view[j]
        if not ((a != a and b != b) or abs(a - b) < 0.01):
            same = False
        r.last_view[j] = a
    return same


@njit(cache=True)
def stalled(r: Record, p: np.ndarray, moving: bool) -> bool:
    """Count the frames robot ``r``'s view (``p``) has stood still while it drove (``moving``:
    it sent a command other than stop); True when that reaches its ``stall_frames``. The
    record needs the fields ``last_view`` (4 floats), ``still`` and ``stall_frames``."""
    if same_view(r, p) and moving:
        r.still += 1
    else:
        r.still = 0
    if r.still >= r.stall_frames:
        r.still = 0
        return True
    return False
