"""Memory: where and when a robot last saw the ball and each goal.

A camera loses the ball whenever it turns, a robot stands in the way or the link spoils
a frame; a robot that remembers where the ball went can turn back to it. The memory is
part of a brain record (:mod:`robocup97.kit.brains`): add :data:`MEMORY_FIELDS` to the
brain's fields, call :func:`remember` with each frame's points row and :func:`forget` at
a kick-off. A zeroed record remembers nothing, so :meth:`Brain.reset` needs no extra work.

With a pose (the record's ``has_pose``, ``x``, ``y``, ``heading``: odometry,
:mod:`robocup97.kit.localise`) the ball is remembered in the attacking frame, and
:func:`recalled_ball` gives it in the robot's *current* frame: the robot may turn and
drive and still steer back to it. Without a pose it is where the robot last saw it,
in the frame the robot had then.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.field import STEP_SECONDS
from robocup97.kit.geometry import Point, to_robot, to_world
from robocup97.kit.sightings import BALL_X, OWN, TARGET, Record, seen

# Its kernels inline the kit's other kernels and freeze field constants.
jitcache.guard(__file__)

#: Record fields of the memory: for the ball and each goal whether it was ever seen since
#: the last :func:`forget`, frames since, and where (robot frame at the time); for the
#: ball also where in the attacking frame (``ball_fixed``: a pose was known then).
MEMORY_FIELDS: tuple[tuple[str, type], ...] = (
    ("ball_known", np.bool_),
    ("ball_age", np.int64),
    ("ball_rx", np.float64),
    ("ball_ry", np.float64),
    ("ball_fixed", np.bool_),
    ("ball_wx", np.float64),
    ("ball_wy", np.float64),
    ("target_known", np.bool_),
    ("target_age", np.int64),
    ("target_rx", np.float64),
    ("target_ry", np.float64),
    ("own_known", np.bool_),
    ("own_age", np.int64),
    ("own_rx", np.float64),
    ("own_ry", np.float64),
)


@njit(cache=True)
def remember(r: Record, p: np.ndarray) -> None:
    """Age record ``r``'s memories by one frame and note what points row ``p`` shows."""
    r.ball_age += 1
    r.target_age += 1
    r.own_age += 1
    if seen(p, BALL_X):
        r.ball_known, r.ball_age = True, 0
        r.ball_rx, r.ball_ry = p[BALL_X], p[BALL_X + 1]
        r.ball_fixed = r.has_pose
        if r.has_pose:
            r.ball_wx, r.ball_wy = to_world((r.x, r.y, r.heading), (r.ball_rx, r.ball_ry))
    if seen(p, TARGET):
        r.target_known, r.target_age = True, 0
        r.target_rx, r.target_ry = p[TARGET], p[TARGET + 1]
    if seen(p, OWN):
        r.own_known, r.own_age = True, 0
        r.own_rx, r.own_ry = p[OWN], p[OWN + 1]


@njit(cache=True)
def forget(r: Record) -> None:
    """Forget everything (at a kick-off the referee re-places robots and ball)."""
    r.ball_known = r.target_known = r.own_known = False
    r.ball_fixed = False


@njit(cache=True)
def recalled_ball(r: Record) -> Point:
    """Where the ball was last seen, in the robot's frame now: through the attacking frame
    when a pose was known then and is now, else as it was seen. (NaN, NaN) if never seen."""
    if not r.ball_known:
        return math.nan, math.nan
    if r.ball_fixed and r.has_pose:
        return to_robot((r.x, r.y, r.heading), (r.ball_wx, r.ball_wy))
    return r.ball_rx, r.ball_ry


@njit(cache=True)
def ball_seconds_ago(r: Record) -> float:
    """Seconds since the ball was last seen (infinity if never since :func:`forget`)."""
    return r.ball_age * STEP_SECONDS if r.ball_known else math.inf
