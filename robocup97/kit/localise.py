"""Where am I: a pose from a goal's two posts, and odometry blended with those fixes.

A *pose* is ``(x, y, heading)`` in the team's attacking frame (:mod:`robocup97.kit.geometry`).
Two posts of one goal fix it in the plane (:func:`pose_from_posts`); between fixes a brain
dead-reckons the commands it sends (:func:`advance_pws`, :func:`advance_holonomic`), and
:func:`fix_pose` blends each new fix in. The odometry functions work on a brain record
(:mod:`robocup97.kit.brains`) with the fields ``has_pose, x, y, heading, max_speed,
track, max_turn``. Goalies looking through the mirror get a pose from both goals at once
instead (:mod:`robocup97.kit.mirror`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.field import STEP_SECONDS
from robocup97.kit.actions import MOTORS
from robocup97.kit.geometry import (
    GOAL_DEPTH,
    HALF_GOAL,
    HALF_LENGTH,
    HALF_WIDTH,
    Point,
    Pose,
    distance,
    hypot,
    wrap,
)
from robocup97.kit.sightings import OWN, TARGET, GoalSighting, Record, complete

# Its kernels inline the kit's other kernels and freeze field constants.
jitcache.guard(__file__)


@njit(cache=True)
def pose_from_posts(north: Point, south: Point, target: bool) -> Pose:
    """The robot's (x, y, heading) in the attacking frame, from the posts of one goal.

    Two landmarks fix a pose in the plane: the heading is the angle between the
    posts' world direction (+y) and the direction they appear in; the position
    follows from one post. ``target`` says which goal it is (the one attacked, at
    ``+x``, or the team's own, at ``-x``).
    """
    gx = HALF_LENGTH if target else -HALF_LENGTH
    nx, ny = north
    sx, sy = south
    heading = wrap(math.pi / 2.0 - math.atan2(ny - sy, nx - sx))
    c, s = math.cos(heading), math.sin(heading)
    # world north post = robot + R(heading) @ north
    x = gx - (c * nx - s * ny)
    y = HALF_GOAL - (s * nx + c * ny)
    return x, y, heading


def pose_from_goal(goal: GoalSighting, target: bool) -> tuple[float, float, float]:
    """:func:`pose_from_posts` of a complete :class:`GoalSighting`."""
    return pose_from_posts(goal.north, goal.south, target)


#: Weight of a new goal fix against the dead-reckoned pose (L: ours).
FIX_WEIGHT = 0.3


@njit(cache=True)
def on_the_field(pose: Pose) -> bool:
    """Whether a pose lies where a robot can be: on the field or in a goal box."""
    x, y, _ = pose
    return abs(x) <= HALF_LENGTH + GOAL_DEPTH and abs(y) <= HALF_WIDTH


@njit(cache=True)
def fix_pose(r: Record, p: np.ndarray) -> None:
    """Odometry of brain record ``r``: take a fix from the nearer complete goal in points row
    ``p`` (its posts are the sharper landmark).

    A fix from a pixel-quantised goal is rough, so it is blended into the dead-reckoned
    estimate (weight :data:`FIX_WEIGHT`) rather than replacing it; the first fix after a
    kick-off is taken whole. A fix off the field (posts paired wrongly, a clipped goal)
    is refused. ``r.has_pose`` is False until the first fix of a match and after every
    kick-off (the referee re-places robots, so the old estimate is void).
    """
    goal, own = complete(p, TARGET), complete(p, OWN)
    if goal and (not own or distance((p[TARGET], p[TARGET + 1])) <= distance((p[OWN], p[OWN + 1]))):
        fix = pose_from_posts((p[TARGET + 2], p[TARGET + 3]), (p[TARGET + 4], p[TARGET + 5]), True)
    elif own:
        fix = pose_from_posts((p[OWN + 2], p[OWN + 3]), (p[OWN + 4], p[OWN + 5]), False)
    else:
        return
    if not on_the_field(fix):
        return
    if not r.has_pose:
        r.x, r.y, r.heading = fix
        r.has_pose = True
        return
    x, y, h = r.x, r.y, r.heading
    w = FIX_WEIGHT
    r.x, r.y, r.heading = x + w * (fix[0] - x), y + w * (fix[1] - y), wrap(h + w * wrap(fix[2] - h))


@njit(cache=True)
def dead_reckon(r: Record, v: float, lateral: float, w: float) -> None:
    """Move record ``r``'s pose one step: forward ``v``, leftward ``lateral`` (m/s), turn ``w`` (rad/s)."""
    x, y, h = r.x, r.y, r.heading
    c, s = math.cos(h), math.sin(h)
    dt = STEP_SECONDS
    r.x, r.y, r.heading = x + (c * v - s * lateral) * dt, y + (s * v + c * lateral) * dt, wrap(h + w * dt)


@njit(cache=True)
def advance_pws(r: Record, primitive: int) -> None:
    """Dead-reckon one step of the PWS primitive just sent."""
    if r.has_pose:
        left, right = MOTORS[primitive, 0], MOTORS[primitive, 1]
        dead_reckon(r, 0.5 * (left + right) * r.max_speed, 0.0, (right - left) * r.max_speed / r.track)


@njit(cache=True)
def advance_holonomic(r: Record, f: float, lateral: float, turn: float) -> None:
    """Dead-reckon one step of the holonomic command just sent."""
    if r.has_pose:
        norm = hypot(f, lateral)
        if not norm > 1.0:  # max(1.0, norm)
            norm = 1.0
        dead_reckon(r, f / norm * r.max_speed, lateral / norm * r.max_speed, turn * r.max_turn)
