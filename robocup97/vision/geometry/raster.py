"""Small regions of the mirror image counted on its pixel grid, ray by ray as the renderer
casts them, and when the mirror's blobs are worth counting."""

from __future__ import annotations

import math

from numba import njit

from robocup97 import jitcache
from robocup97.vision.geometry.common import (
    _clear,
    _near,
    _ray_box_2d,
    _row_col,
    _wrap,
    fast_atan2,
    fast_hypot,
)
from robocup97.vision.geometry.layout import (
    AREA,
    BEARING,
    BLOB_SIZE,
    CX,
    CY,
    N_SLOTS,
    S_BHI,
    S_BLO,
    S_VIS,
    SEEN,
    SLOT_ROBOTS,
    SPAN,
    TWO_PI,
    X0,
    X1,
    Y0,
    Y1,
)
from robocup97.vision.geometry.mirror import omni_pixel_features

# These kernels inline kernels and constants of the sibling modules, which numba's cache
# does not track (see robocup97.jitcache).
jitcache.guard(__file__)

#: Mirror blobs whose box holds at most this many pixels are counted pixel by pixel
#: (both trade speed for agreement; measured on 10,000 random robot-poses: agreement is
#: 97.85 % with robot boxes up to 400 pixels counted, 97.33 % up to 200, 97.25 % with none).
OMNI_RASTER: int = 400
OMNI_RASTER_ROBOTS: int = 400
#: A mirror robot blob is counted on the pixel grid only when its analytic span or
#: bearing lies within this many pixels of a state boundary (measured on 10,000 random
#: robot-poses: 97.94 % agreement with a margin of 2 pixels and with 1.25).
MIRROR_REFINE_MARGIN_PX: float = 1.25


@njit(cache=True)
def _slope_window(t0, t1, cam_z, hgt):
    """The pixel-ray slopes that hit a box of height ``hgt`` whose footprint the ray's
    horizontal line enters at ``t0`` and leaves at ``t1``: ``(lo, hi)``, empty if lo > hi.

    The same hits as :func:`_slope_hit` as a window: the side faces from the foot up
    to the top edge, then the roof (seen from above) out to the far side.
    """
    if t1 < 0.0 or t0 > t1:
        return 1.0, -1.0
    t0 = max(t0, 1e-12)
    lo, hi = -cam_z / t0, (hgt - cam_z) / t0
    if hgt < cam_z:
        hi = max(hi, min((hgt - cam_z) / t1, 0.0))
    return lo, hi


@njit(cache=True)
def _slope_hit(t0, t1, cam_z, s, hgt):
    """Distance along a pixel ray of slope ``s`` to a box of height ``hgt`` whose footprint
    the ray's horizontal line enters at ``t0`` and leaves at ``t1`` (1e18: a miss)."""
    if t1 < 0.0 or t0 > t1:
        return 1e18
    t0 = max(t0, 0.0)
    za = cam_z + s * t0
    if 0.0 <= za <= hgt:
        return t0
    if za > hgt and s < 0.0:
        t_top = (hgt - cam_z) / s
        if t_top <= t1:
            return t_top
    return 1e18


@njit(cache=True)
def _slope_run(slopes, a, b, lo, hi):
    """The run ``[i0, i1)`` of ``slopes[a:b]`` (falling) that lies within [lo, hi]."""
    left, right = a, b
    while left < right:  # the first slope <= hi
        m = (left + right) // 2
        if slopes[m] > hi:
            left = m + 1
        else:
            right = m
    i0, right = left, b
    while left < right:  # the first slope < lo
        m = (left + right) // 2
        if slopes[m] >= lo:
            left = m + 1
        else:
            right = m
    return i0, left


#: Slack on the slope windows that pick a plane's pixels, past rounding; each pixel is
#: then tested exactly.
_SLOPE_SLACK = 1e-9


@njit(cache=True)
def omni_raster(
    kind, cam_x, cam_y, cam_z, heading, robots, self_index, sil, bx, by, r, half_length, goal_x, half_w,
    goal_h, rays, box, radius, emin, emax, out, work, iwork,
):  # fmt: skip
    """Blob of the ball (``kind`` 0), a goal mouth (1) or robots (2) counted on the mirror's pixel rays.

    ``rays`` is the mirror's ray table (:func:`mirror_rays`), ``robots`` the body table
    and ``sil`` the robots' mirror silhouettes. Each pixel's ray is cast at the object
    and at the nearer robots (and, for a goal, the ball), exactly as the renderer casts
    it, so a small blob gets the same pixels on both paths; its features come from
    :func:`omni_pixel_features`. For robots every black pixel in ``box`` (x0, x1, y0,
    y1; with a one-pixel border) counts. ``work``/``iwork`` are :func:`all_blobs`'s
    scratch (float rows 0-6, int rows 0-2).

    The renderer's pixels share ray planes (one per bearing column), each a line on
    the floor with the plane's pixels sorted by slope. So the raster goes plane by
    plane over the bearings the object covers: it works out once per plane which robot
    footprints the line crosses ahead (and where), where it meets the goal mouth and
    how near the ball it passes, and then tests only the run of the plane's pixels
    whose slopes can see the object.
    """
    bearing, cos_b, sin_b, pix_bearing, pix_rho, start, pslope, ppix = rays
    n_planes = bearing.shape[0]
    size = int(2 * radius)
    inv_size = 1.0 / size
    x0, x1 = max(int(box[0]) - 1, 0), min(int(box[1]) + 2, size)
    y0, y1 = max(int(box[2]) - 1, 0), min(int(box[3]) + 2, size)
    c, sn = math.cos(heading), math.sin(heading)
    wx, wy = bx - cam_x, by - cam_y
    zr = cam_z - r
    ball_in_play = abs(bx) <= half_length
    goal_ahead = cam_x * (1.0 if goal_x > 0 else -1.0) < abs(goal_x)
    # The bearings (from the heading) to visit, mid +- half, and for the ball its slopes.
    s_lo, s_hi = -1e18, 1e18
    if kind == 0:
        dh = fast_hypot(wx, wy)
        if not ball_in_play or dh <= r:
            _clear(out)
            return
        b_mid, b_half = fast_atan2(-wx * sn + wy * c, wx * c + wy * sn), math.asin(r / dh)
        eps = fast_atan2(r - cam_z, dh)
        dlt = math.asin(min(r / fast_hypot(dh, r - cam_z), 1.0))
        s_lo = math.tan(max(eps - dlt, -1.55)) - _SLOPE_SLACK
        s_hi = math.tan(min(eps + dlt, 1.55)) + _SLOPE_SLACK
    elif kind == 1:
        gx = goal_x - cam_x
        b0 = fast_atan2(-gx * sn + (half_w - cam_y) * c, gx * c + (half_w - cam_y) * sn)
        b1 = _near(fast_atan2(-gx * sn + (-half_w - cam_y) * c, gx * c + (-half_w - cam_y) * sn), b0)
        b_mid, b_half = 0.5 * (b0 + b1), 0.5 * abs(b1 - b0)
    else:
        if x1 <= x0 or y1 <= y0:
            _clear(out)
            return
        # A pixel's ray takes its plane's bearing, within half a plane of its own.
        b_mid, b_half = _box_bearings(x0, x1, y0, y1, radius)
        b_half += math.pi / n_planes
    b_half += 1e-6  # past the bearings' rounding
    # Only robots whose bearings meet these can hide (or, kind 2, be) the object.
    cand, mid, half = iwork[0], work[0], work[1]  # each one's bearings: middle, half width
    nc = 0
    for j in range(robots.shape[0]):
        if j == self_index or sil[j, S_VIS] == 0.0:
            continue
        m = 0.5 * (sil[j, S_BLO] + sil[j, S_BHI])
        h = 0.5 * (sil[j, S_BHI] - sil[j, S_BLO]) + 1e-6
        if abs(_wrap(m - b_mid)) <= h + b_half:
            cand[nc], mid[nc], half[nc] = j, m, h
            nc += 1
    # The planes whose bearing lies within b_mid +- b_half.
    step = TWO_PI / n_planes
    k0 = math.floor((b_mid - b_half) / step)
    k1 = math.ceil((b_mid + b_half) / step)
    if k1 - k0 + 1 > n_planes:
        k0, k1 = 0, n_planes - 1
    pixels = iwork[1]  # at most every pixel of the mirror
    hits = work[2:5].T  # this plane's robots: (entry, exit, height) or a slope window
    n = 0
    for kk in range(k0, k1 + 1):
        k = kk % n_planes
        dx = c * cos_b[k] - sn * sin_b[k]
        dy = sn * cos_b[k] + c * sin_b[k]
        m = 0
        w_lo, w_hi = 1e18, -1e18
        for q in range(nc):
            if abs(_wrap(bearing[k] - mid[q])) > half[q]:
                continue  # a line outside a footprint's bearings misses it
            j = cand[q]
            t0, t1 = _ray_box_2d(cam_x, cam_y, dx, dy, robots, j)
            if kind == 2:
                lo, hi = _slope_window(t0, t1, cam_z, robots[j, 5])
                if lo <= hi:
                    hits[m, 0], hits[m, 1] = lo, hi
                    w_lo, w_hi = min(w_lo, lo), max(w_hi, hi)
                    m += 1
            elif t1 >= 0.0 and t0 <= t1:  # else a miss (see _slope_hit)
                hits[m, 0], hits[m, 1], hits[m, 2] = t0, t1, robots[j, 5]
                m += 1
        t_goal = 1e18
        if kind == 2:
            if m == 0:
                continue
            s_lo, s_hi = w_lo - _SLOPE_SLACK, w_hi + _SLOPE_SLACK
        elif kind == 1:
            if abs(dx) > 1e-12 and goal_ahead:
                t = (goal_x - cam_x) / dx
                if t > 0.0 and abs(cam_y + t * dy) <= half_w:
                    t_goal = t
            if t_goal >= 1e17:
                continue
            s_lo, s_hi = -cam_z / t_goal - _SLOPE_SLACK, (goal_h - cam_z) / t_goal + _SLOPE_SLACK
        tc, dp, ball_near = 0.0, 0.0, False  # robots (kind 2) ignore the ball
        if kind != 2:
            tc = wx * dx + wy * dy
            dp = abs(-wx * dy + wy * dx)
            ball_near = dp < r and ball_in_play
            if kind == 0 and not ball_near:
                continue
        i0, i1 = _slope_run(pslope, start[k], start[k + 1], s_lo, s_hi)
        for i in range(i0, i1):
            p, s = ppix[i], pslope[i]
            if kind == 2:
                y, x = _row_col(p, size, inv_size)
                if not (x0 <= x < x1 and y0 <= y < y1):
                    continue
                for q in range(m):
                    if hits[q, 0] <= s <= hits[q, 1]:
                        pixels[n] = p
                        n += 1
                        break
                continue
            t_obj = 1e18
            if kind == 1:
                if not 0.0 <= cam_z + s * t_goal <= goal_h:
                    continue
                t_obj = t_goal
            # The ball along this ray (ray-sphere, as the renderer does it): the object
            # itself (kind 0) or in front of the goal.
            if ball_near:
                qa, qb = 1.0 + s * s, -2.0 * tc + 2.0 * s * zr
                qc = tc * tc + dp * dp + zr * zr - r * r
                disc = qb * qb - 4.0 * qa * qc
                if disc >= 0.0:
                    t = (-qb - math.sqrt(disc)) / (2.0 * qa)
                    if t > 0.0 and t < t_obj:
                        if kind == 1:
                            continue  # the ball hides the goal here
                        t_obj = t
            if t_obj >= 1e17:
                continue
            hidden = False
            for q in range(m):
                if _slope_hit(hits[q, 0], hits[q, 1], cam_z, s, hits[q, 2]) < t_obj:
                    hidden = True
                    break
            if not hidden:
                pixels[n] = p
                n += 1
    omni_pixel_features(pixels, n, radius, emin, emax, (pix_bearing, pix_rho), out, work, iwork)


@njit(cache=True)
def _box_bearings(x0, x1, y0, y1, radius):
    """Middle and half width of the bearings of the mirror-image rectangle [x0, x1] x [y0, y1]
    (half a turn if it holds the image centre)."""
    if x0 <= radius <= x1 and y0 <= radius <= y1:
        return 0.0, math.pi
    lo, hi, ref = 1e18, -1e18, 0.0
    for i in range(4):
        x = x0 if i < 2 else x1
        y = y0 if i % 2 == 0 else y1
        b = fast_atan2(radius - x, radius - y)  # up is forward, left is left (omni_point)
        ref = b if i == 0 else ref
        b = _near(b, ref)
        lo, hi = min(lo, b), max(hi, b)
    return 0.5 * (lo + hi), 0.5 * (hi - lo)


@njit(cache=True)
def _blob_box(blob, box):
    """``box`` (x0, x1, y0, y1) set to the blob's bounding box; returns it."""
    box[0], box[1], box[2], box[3] = blob[X0], blob[X1], blob[Y0], blob[Y1]
    return box


@njit(cache=True)
def _countable(box, limit):
    """Whether the region ``box`` (with the raster's one-pixel border) is small enough to count."""
    return (box[1] - box[0] + 2) * (box[3] - box[2] + 2) <= limit


#: Columns of the ``refine`` argument of :func:`all_blobs`.
REFINE_FIELDS = ("centre_half_angle", "robot_medium_px", "robot_large_px", "margin_px")


@njit(cache=True)
def _robot_class(blob, radius, refine):
    """The opponent class (position * 3 + size) of a mirror robot blob, and whether its
    analytic bearing or span lies within ``margin_px`` of a class boundary."""
    centre, medium, large, margin = refine[0], refine[1], refine[2], refine[3]
    rc = max(math.hypot(blob[CX] - radius, blob[CY] - radius), 1.0)
    bearing, span = blob[BEARING], blob[SPAN]
    position = 0 if bearing > centre else (2 if bearing < -centre else 1)
    size = 2 if span >= large else (1 if span >= medium else 0)
    near_edge = abs(abs(bearing) - centre) * rc < margin
    near = near_edge or abs(span - medium) < margin or abs(span - large) < margin
    return position * 3 + size, near


@njit(cache=True)
def _robots_near_a_boundary(blobs, contender, radius, refine):
    """Whether counting the mirror's robot blobs on the pixel grid could change the state.

    The analytic blobs differ from the counted ones by a pixel or two, so only a largest
    robot blob within ``margin_px`` of a class boundary (the centre sector's edges, the
    medium and large spans) needs them, or a second blob that could be the largest
    (area at least ``contender``) and would give another opponent substate.
    """
    top = blobs[SLOT_ROBOTS]
    if top[SEEN] == 0.0:
        return False
    top_class, near = _robot_class(top, radius, refine)
    if near:
        return True
    for slot in range(SLOT_ROBOTS + 1, N_SLOTS):
        b = blobs[slot]
        if b[SEEN] > 0.0 and b[AREA] >= contender:
            cls, near = _robot_class(b, radius, refine)
            if near or cls != top_class:
                return True
    return False


@njit(cache=True)
def _sort_robot_slots(blobs):
    """Keep the robot slots ordered by area, largest first, seen before unseen."""
    for a in range(SLOT_ROBOTS, N_SLOTS):
        for b in range(a + 1, N_SLOTS):
            seen_first = blobs[b, SEEN] > blobs[a, SEEN]
            if seen_first or (blobs[b, SEEN] == blobs[a, SEEN] and blobs[b, AREA] > blobs[a, AREA]):
                for f in range(BLOB_SIZE):  # swap in place (no temporary array)
                    blobs[a, f], blobs[b, f] = blobs[b, f], blobs[a, f]
