"""Small kernels both cameras use: the pixel grid, column intervals, fast angles, and the
robots' body table, footprints and horizontal ray casts."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.vision.geometry.layout import MIN_AREA, S_AREA, S_VIS, TWO_PI

# These kernels inline kernels and constants of the sibling modules, which numba's cache
# does not track (see robocup97.jitcache).
jitcache.guard(__file__)


@njit(cache=True)
def _clear(out):
    for i in range(out.shape[0]):
        out[i] = 0.0


@njit(cache=True)
def pixel_lo(a):
    """First pixel whose centre lies at or after continuous coordinate ``a``."""
    return math.ceil(a - 0.5)


@njit(cache=True)
def pixel_hi(b):
    """One past the last pixel whose centre lies at or before ``b`` (an exclusive edge)."""
    return math.floor(b - 0.5) + 1


@njit(cache=True)
def _row_col(p, size, inv_size):
    """Row and column of the flat pixel index ``p >= 0`` of an image ``size`` pixels wide,
    ``inv_size = 1.0 / size``: ``divmod(p, size)`` without the integer division, which costs
    twice to three times as much a pixel and the mirror's raster takes hundreds a frame.

    Exact: (p + 0.5) / size lies at least 0.5 / size from a whole number, and the product's
    rounding moves it by under p / size * 2**-52 (less than that below p = 2**50).
    """
    y = int((p + 0.5) * inv_size)
    return y, p - y * size


@njit(cache=True)
def _subtract(lo, hi, n, a, b):
    """Remove [a, b] from the disjoint intervals lo/hi[:n] in place; returns the new count."""
    m = n
    i = 0
    while i < m:
        if b <= lo[i] or a >= hi[i]:
            i += 1
            continue
        left_keep = a > lo[i]
        right_keep = b < hi[i]
        if left_keep and right_keep:
            lo[m], hi[m] = b, hi[i]
            hi[i] = a
            m += 1
            i += 1
        elif left_keep:
            hi[i] = a
            i += 1
        elif right_keep:
            lo[i] = b
            i += 1
        else:
            lo[i], hi[i] = lo[m - 1], hi[m - 1]
            m -= 1
    return m


#: Odd polynomial for atan on [0, 1] (least-squares fit towards minimax; error < 4e-8 rad).
_ATAN_COEFFS = (
    0.9999993356972791, -0.3332986103137708, 0.19946567268461854, -0.13908634173641343,
    0.09642203459748983, -0.055912357227670635, 0.021862952587408748, -0.004054560364233485,
)  # fmt: skip


@njit(cache=True)
def fast_atan2(y, x):
    """``math.atan2`` to within 4e-8 rad (a thousandth of a pixel here) at a quarter of
    the cost: the mirror's kernels take hundreds a frame."""
    ax, ay = abs(x), abs(y)
    if ax == 0.0 and ay == 0.0:
        return math.atan2(y, x)
    swap = ay > ax
    t = ax / ay if swap else ay / ax
    t2 = t * t
    r = _ATAN_COEFFS[7]
    for k in range(6, -1, -1):  # Horner
        r = r * t2 + _ATAN_COEFFS[k]
    r *= t
    if swap:
        r = 0.5 * math.pi - r
    if x < 0.0:
        r = math.pi - r
    return math.copysign(r, y)  # the sign of y, -0.0 included, as math.atan2


@njit(cache=True)
def fast_hypot(x, y):
    """``math.hypot`` without its overflow guard (field distances are small)."""
    return math.sqrt(x * x + y * y)


@njit(cache=True)
def _wrap(a):
    """``a`` wrapped into [-pi, pi) by whole turns."""
    return a - TWO_PI * math.floor((a + math.pi) / TWO_PI)


@njit(cache=True)
def _near(a, ref):
    """``a`` shifted by whole turns to lie within pi of ``ref``."""
    return ref + _wrap(a - ref)


@njit(cache=True)
def body_table(robots):
    """The ``(N, 6)`` robot table with the cos and sin of each heading appended (N, 8)."""
    body = np.empty((robots.shape[0], 8))
    for j in range(robots.shape[0]):
        for f in range(6):  # element by element: a slice copy compiles a shape-error path (seconds)
            body[j, f] = robots[j, f]
        body[j, 6], body[j, 7] = math.cos(robots[j, 2]), math.sin(robots[j, 2])
    return body


@njit(cache=True)
def _footprint_camera(cam_x, cam_y, c, s, robots, j, fw, lf):
    """Footprint corners of body ``j`` of the body table in the camera frame (forward, left),
    counter-clockwise."""
    ox, oy, co, so = robots[j, 0], robots[j, 1], robots[j, 6], robots[j, 7]
    half_l, half_w = 0.5 * robots[j, 3], 0.5 * robots[j, 4]
    for k in range(4):
        a = 1.0 if k == 0 or k == 3 else -1.0
        b = 1.0 if k < 2 else -1.0
        px = ox + a * half_l * co - b * half_w * so - cam_x
        py = oy + a * half_l * so + b * half_w * co - cam_y
        fw[k] = px * c + py * s
        lf[k] = -px * s + py * c


@njit(cache=True)
def _rect_distance(px, py, robots, j):
    """Distance from point (px, py) to body ``j``'s footprint (0 inside)."""
    ox, oy, c, s = robots[j, 0], robots[j, 1], robots[j, 6], robots[j, 7]
    half_l, half_w = 0.5 * robots[j, 3], 0.5 * robots[j, 4]
    lx, ly = (px - ox) * c + (py - oy) * s, -(px - ox) * s + (py - oy) * c
    dx, dy = max(abs(lx) - half_l, 0.0), max(abs(ly) - half_w, 0.0)
    return fast_hypot(dx, dy)


@njit(cache=True)
def _ray_box_2d(cam_x, cam_y, dx, dy, robots, j):
    """Entry and exit distances of the horizontal ray (unit (dx, dy)) through robot j's footprint.

    A miss returns entry > exit.
    """
    c, sn = robots[j, 6], robots[j, 7]  # the body table's cos and sin of the heading
    ox, oy = cam_x - robots[j, 0], cam_y - robots[j, 1]
    px, py = ox * c + oy * sn, -ox * sn + oy * c
    qx, qy = dx * c + dy * sn, -dx * sn + dy * c
    t0, t1 = -1e18, 1e18
    for axis in range(2):
        p_, q_, h_ = (px, qx, 0.5 * robots[j, 3]) if axis == 0 else (py, qy, 0.5 * robots[j, 4])
        if abs(q_) < 1e-12:
            if abs(p_) > h_:
                return 1.0, 0.0
        else:
            a_, b_ = (-h_ - p_) / q_, (h_ - p_) / q_
            if a_ > b_:
                a_, b_ = b_, a_
            t0, t1 = max(t0, a_), min(t1, b_)
    return t0, t1


@njit(cache=True)
def _sil_boxes(sil, i0, i1, i2, i3, work):
    """Four chosen columns of every visible silhouette plus its area (``box`` (n, 5), a view
    of work rows 0-4), and which are big enough (``alive``, work row 5: 1.0 or 0.0)."""
    n = sil.shape[0]
    box, alive = work[:5, :n].T, work[5, :n]
    for j in range(n):
        alive[j] = 0.0
        if sil[j, S_VIS] > 0.0:
            box[j, 0], box[j, 1], box[j, 2], box[j, 3] = sil[j, i0], sil[j, i1], sil[j, i2], sil[j, i3]
            box[j, 4] = sil[j, S_AREA]
            alive[j] = 1.0 if box[j, 4] >= MIN_AREA else 0.0
    return box, alive
