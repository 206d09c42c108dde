"""One step of the geometric fast path: the tracker output of every observing robot."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.vision.geometry.common import _clear, _wrap, body_table, fast_atan2, fast_hypot
from robocup97.vision.geometry.layout import (
    AREA,
    N_SLOTS,
    OMNI_GOAL_STRIPS,
    SCRATCH_ROWS,
    SEEN,
    SIL_SIZE,
    SLOT_BALL,
    SLOT_OWN,
    SLOT_ROBOTS,
    SLOT_TARGET,
)
from robocup97.vision.geometry.mirror import (
    _omni_goal_box,
    _polar_bbox,
    omni_ball,
    omni_goal,
    omni_robot_blobs,
    omni_silhouettes,
)
from robocup97.vision.geometry.perspective import persp_ball, persp_goal, persp_silhouettes, robot_blobs
from robocup97.vision.geometry.raster import (
    OMNI_RASTER,
    OMNI_RASTER_ROBOTS,
    _blob_box,
    _countable,
    _robots_near_a_boundary,
    _sort_robot_slots,
    omni_raster,
)

# These kernels inline kernels and constants of the sibling modules, which numba's cache
# does not track (see robocup97.jitcache).
jitcache.guard(__file__)


@njit(cache=True)
def all_blobs(
    cams, robots, ball_x, ball_y, ball_r, goal_half_w, goal_h, half_length, persp, omni, rays, refine, out
):  # fmt: skip
    """The geometric tracker output of every observing robot for one step, into ``out`` (n, 6, 13).

    ``cams`` is ``(n, 6)`` or ``(n, 7)``: lens x, y, height, robot index, mirror flag
    (0/1), the x of the goal the robot attacks (its own goal is at minus that) and
    whether its own goal is wanted (0 leaves that slot empty: the states never read it;
    without the column it is always worked out). ``robots`` is the
    ``(N, 6)`` body table; ``persp`` = (f, u0, v_horizon, width, height), ``omni`` =
    (radius, elevation_min, elevation_max), ``rays`` the mirror's ray table
    (:func:`mirror_rays`; small mirror blobs are counted on it), ``refine`` the state
    boundaries near which the mirror's robot blobs are worth counting on its pixel grid
    (see :func:`_robots_near_a_boundary`). Slots: :data:`SLOTS`.
    """
    f, u0, vh, pw, ph = persp
    radius, emin, emax = omni
    n = robots.shape[0]
    body = body_table(robots)
    sil = np.empty((n, SIL_SIZE))
    # The kernels' scratch, made once here rather than as small arrays in every call
    # (allocations were a tenth of the time): float rows long enough for any of them
    # and int rows for robot indices and, with a mirror, its pixels.
    work = np.empty((SCRATCH_ROWS, max(256, n + 2, int(pw) + 1, OMNI_GOAL_STRIPS + 1)))
    mirrors = False
    for k in range(cams.shape[0]):
        mirrors = mirrors or cams[k, 4] > 0.0
    iwork = np.empty((3, max(n, rays[7].shape[0] if mirrors else 0)), np.int64)
    box = work[7, :4]
    # The raster's kinds as int64 values, not literals: numba compiles a literal argument once
    # per value (three copies of omni_raster, over a quarter of the vision kernels' compile time).
    ball_kind, goal_kind, robots_kind = np.int64(0), np.int64(1), np.int64(2)
    for k in range(cams.shape[0]):
        cx, cy, cz = cams[k, 0], cams[k, 1], cams[k, 2]
        j = int(cams[k, 3])
        heading = robots[j, 2]
        gx = cams[k, 5]
        own_goal = cams.shape[1] < 7 or cams[k, 6] > 0.0
        o = out[k]
        if not own_goal:
            _clear(o[SLOT_OWN])
        if cams[k, 4] > 0.0:
            omni_silhouettes(cx, cy, cz, heading, body, j, radius, emin, emax, sil, work)
            omni_robot_blobs(sil, o[SLOT_ROBOTS:], radius, emin, emax, work)
            # Small regions: count their pixels on the mirror's grid (see omni_raster). A
            # small ball or goal is only counted (the count replaces the whole blob); a goal
            # whose whole image (hidden parts included) is large is worked out analytically
            # first, then counted if what is left in view is small.
            for slot, gxs in ((SLOT_TARGET, gx), (SLOT_OWN, -gx)):
                b = o[slot]
                if slot == SLOT_OWN and not own_goal:
                    continue
                if not _omni_goal_box(cx, cy, cz, heading, gxs, goal_half_w, goal_h, radius, emin, emax, box):
                    _clear(b)
                    continue
                if not _countable(box, OMNI_RASTER):
                    omni_goal(
                        cx, cy, cz, heading, gxs, goal_half_w, goal_h, radius, emin, emax, sil, b, work, iwork
                    )
                    if b[SEEN] == 0.0 or not _countable(_blob_box(b, box), OMNI_RASTER):
                        continue
                omni_raster(
                    goal_kind, cx, cy, cz, heading, body, j, sil, ball_x, ball_y, ball_r, half_length, gxs,
                    goal_half_w, goal_h, rays, box, radius, emin, emax, b, work, iwork,
                )  # fmt: skip
            counted = False
            wx, wy = ball_x - cx, ball_y - cy
            dh = fast_hypot(wx, wy)
            if dh > ball_r * 1.05:
                beta = _wrap(fast_atan2(wy, wx) - heading)
                gam = math.asin(ball_r / dh)
                eps = fast_atan2(ball_r - cz, dh)
                dlt = math.asin(min(ball_r / fast_hypot(dh, ball_r - cz), 1.0))
                e0, e1 = max(eps - dlt, emin), min(eps + dlt, emax)
                if e1 > e0:
                    box[0], box[1], box[2], box[3] = _polar_bbox(
                        beta - gam, beta + gam, e0, e1, radius, emin, emax
                    )
                    if _countable(box, OMNI_RASTER):
                        omni_raster(
                            ball_kind, cx, cy, cz, heading, body, j, sil, ball_x, ball_y, ball_r, half_length,
                            gx, goal_half_w, goal_h, rays, box, radius, emin, emax, o[SLOT_BALL], work, iwork,
                        )  # fmt: skip
                        counted = True
            if not counted:
                omni_ball(
                    cx, cy, cz, heading, ball_x, ball_y, ball_r, radius, emin, emax, sil, half_length,
                    o[SLOT_BALL], work,
                )  # fmt: skip
            # Only robots that could be the largest (the opponent of the states) are worth
            # counting exactly, and only when the analytic blob is near a state boundary;
            # the others keep their analytic blobs.
            contender = 0.6 * o[SLOT_ROBOTS, AREA]
            if not _robots_near_a_boundary(o, contender, radius, refine):
                continue
            for slot in range(SLOT_ROBOTS, N_SLOTS):
                b = o[slot]
                if b[AREA] < contender:
                    continue
                if b[SEEN] > 0.0 and _countable(_blob_box(b, box), OMNI_RASTER_ROBOTS):
                    omni_raster(
                        robots_kind, cx, cy, cz, heading, body, j, sil, ball_x, ball_y, ball_r, half_length,
                        gx, goal_half_w, goal_h, rays, box, radius, emin, emax, b, work, iwork,
                    )  # fmt: skip
            _sort_robot_slots(o)
        else:
            persp_silhouettes(cx, cy, cz, heading, body, j, f, u0, vh, pw, ph, sil, work)
            persp_ball(
                cx, cy, cz, heading, ball_x, ball_y, ball_r, f, u0, vh, pw, ph, sil, half_length,
                o[SLOT_BALL], work,
            )  # fmt: skip
            for slot, gxs in ((SLOT_TARGET, gx), (SLOT_OWN, -gx)):
                if slot == SLOT_TARGET or own_goal:
                    persp_goal(
                        cx,
                        cy,
                        cz,
                        heading,
                        gxs,
                        goal_half_w,
                        goal_h,
                        f,
                        u0,
                        vh,
                        pw,
                        ph,
                        sil,
                        o[slot],
                        work,
                        iwork,
                    )
            robot_blobs(sil, o[SLOT_ROBOTS:], f, u0, vh, work)
