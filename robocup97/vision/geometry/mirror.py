"""The goalies' omnidirectional mirror: its image geometry and ray tables, the blob features
of a region of its image, and the analytic blobs of robots, the ball and the goal mouths.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.vision.camera import GOALIE_CAMERA
from robocup97.vision.geometry.common import (
    _clear,
    _footprint_camera,
    _near,
    _ray_box_2d,
    _rect_distance,
    _row_col,
    _sil_boxes,
    _subtract,
    fast_atan2,
    fast_hypot,
)
from robocup97.vision.geometry.layout import (
    AREA,
    BEARING,
    CX,
    CY,
    ELEVATION,
    LEFT_H,
    MIN_AREA,
    NEAR,
    OMNI_GOAL_STRIPS,
    RIGHT_H,
    S_AREA,
    S_BHI,
    S_BLO,
    S_DIST,
    S_EHI,
    S_ELO,
    S_VIS,
    SCRATCH_ROWS,
    SEEN,
    SIL_COLUMNS,
    SIL_SIZE,
    SPAN,
    X0,
    X1,
    Y0,
    Y1,
)

# These kernels inline kernels and constants of the sibling modules, which numba's cache
# does not track (see robocup97.jitcache).
jitcache.guard(__file__)


@njit(cache=True)
def omni_radius(elevation, radius, emin, emax):
    """Image radius (pixels from the centre) of a ray at ``elevation``: the mirror is equiangular."""
    return radius * (elevation - emin) / (emax - emin)


@njit(cache=True)
def omni_point(bearing, rho, radius):
    """Image point (x, y) at image radius ``rho`` along ``bearing`` (up = heading, left = left)."""
    return radius - rho * math.sin(bearing), radius - rho * math.cos(bearing)


@njit(cache=True)
def omni_direction(x, y, radius, emin, emax):
    """Bearing and elevation of the ray through image point (x, y) of the omni camera."""
    dx, dy = x - radius, y - radius
    rho = math.hypot(dx, dy)
    return math.atan2(-dx, -dy), emin + rho / radius * (emax - emin)


@njit(cache=True)
def omni_mask_features(mask, x0, y0, radius, emin, emax, polar, out):
    """Blob features of a region of the mirror image given as a mask over its box at (x0, y0)
    (see :func:`omni_pixel_features`)."""
    size = int(2 * radius)
    h, w = mask.shape
    work, iwork = np.empty((SCRATCH_ROWS, 256)), np.empty((3, max(h * w, 1)), np.int64)
    pixels = iwork[1]
    n = 0
    for r in range(h):
        for c in range(w):
            if mask[r, c]:
                pixels[n] = (r + y0) * size + c + x0
                n += 1
    omni_pixel_features(pixels, n, radius, emin, emax, polar, out, work, iwork)


@njit(cache=True)
def omni_pixel_features(pixels, n, radius, emin, emax, polar, out, work, iwork):
    """Blob features of the mirror-image region made of the first ``n`` flat pixel indices
    of ``pixels`` (row-major order: ``y * size + x``).

    Shared by the tracker and the fast path, so both measure alike: centroid, bearing
    and elevation of the centroid, bounding box, pixel count, and the radial extents
    per bearing bin of about one pixel at the centroid radius: ``span`` the largest,
    ``left_h``/``right_h`` the mean over the counter-clockwise and clockwise halves.
    Leaves ``out`` cleared if the region has fewer than :data:`MIN_AREA` pixels.
    ``polar`` = (bearing, radius) of every pixel of the image (:func:`mirror_polar`);
    float rows 5-6 of ``work`` (256 long) and int row 2 of ``iwork`` (``n`` long) are
    its scratch.
    """
    _clear(out)
    if n < MIN_AREA:
        return
    pix_bearing, pix_rho = polar
    size = int(2 * radius)
    sx, sy = 0.0, 0.0
    bx0, bx1, by0, by1 = 1 << 30, -1, 1 << 30, -1
    inv_size = 1.0 / size
    for i in range(n):
        y, x = _row_col(pixels[i], size, inv_size)
        sx += x
        sy += y
        bx0, bx1, by0, by1 = min(bx0, x), max(bx1, x + 1), min(by0, y), max(by1, y + 1)
    cx, cy = sx / n + 0.5, sy / n + 0.5
    bc, ec = omni_direction(cx, cy, radius, emin, emax)
    rc = max(math.hypot(cx - radius, cy - radius), 1.0)
    nb = 256
    # Each pixel's bin first, then extents over just the bins in use.
    bins = iwork[2]
    bmin, bmax = nb, -1
    for i in range(n):
        rel = pix_bearing[pixels[i]] - bc
        if rel > math.pi:
            rel -= 2.0 * math.pi
        elif rel < -math.pi:
            rel += 2.0 * math.pi
        b = min(max(math.floor(rel * rc) + nb // 2, 0), nb - 1)
        bins[i] = b
        bmin, bmax = min(bmin, b), max(bmax, b)
    lo_r, hi_r = work[5, :nb], work[6, :nb]
    for b in range(bmin, bmax + 1):
        lo_r[b], hi_r[b] = 1e18, -1e18
    for i in range(n):
        b, rho = bins[i], pix_rho[pixels[i]]
        lo_r[b], hi_r[b] = min(lo_r[b], rho), max(hi_r[b], rho)
    span = 0.0
    mid = 0.5 * (bmin + bmax)
    sl, nl, sr, nr = 0.0, 0, 0.0, 0
    for b in range(bmin, bmax + 1):
        if hi_r[b] < lo_r[b]:
            continue
        ext = hi_r[b] - lo_r[b] + 1.0
        span = max(span, ext)
        if b > mid:
            sl, nl = sl + ext, nl + 1
        elif b < mid:
            sr, nr = sr + ext, nr + 1
    out[SEEN] = 1.0
    out[CX], out[CY] = cx, cy
    out[X0], out[X1], out[Y0], out[Y1] = bx0, bx1, by0, by1
    out[AREA] = n
    out[BEARING], out[ELEVATION] = bc, ec
    out[SPAN] = span
    out[LEFT_H] = sl / nl if nl else span
    out[RIGHT_H] = sr / nr if nr else span


@njit(cache=True)
def omni_silhouettes(cam_x, cam_y, cam_z, heading, robots, self_index, radius, emin, emax, out, work):
    """Mirror-image footprint of every robot body, into ``out`` (N, 10) (see :func:`persp_silhouettes`).

    Per row: visible, distance to the body's centre, bearing interval (lo <= hi,
    unwrapped about the body's centre bearing), the elevation interval it covers (from
    its nearest foot up to its top edge) and the image area; the bounding-box columns
    stay 0 (nothing of the mirror reads them).
    """
    c, s = math.cos(heading), math.sin(heading)
    fw, lf = work[0, :4], work[1, :4]
    for j in range(robots.shape[0]):
        for q in range(SIL_SIZE):
            out[j, q] = 0.0
        if j == self_index:
            continue
        _footprint_camera(cam_x, cam_y, c, s, robots, j, fw, lf)
        wx, wy = robots[j, 0] - cam_x, robots[j, 1] - cam_y
        bc = fast_atan2(-wx * s + wy * c, wx * c + wy * s)
        blo, bhi, dfar = 1e18, -1e18, 0.0
        for i in range(4):
            b = _near(fast_atan2(lf[i], fw[i]), bc)
            blo, bhi = min(blo, b), max(bhi, b)
            dfar = max(dfar, fast_hypot(fw[i], lf[i]))
        dnear = max(_rect_distance(cam_x, cam_y, robots, j), NEAR)
        hgt = robots[j, 5]
        elo = fast_atan2(-cam_z, dnear)
        ehi = fast_atan2(hgt - cam_z, dfar if hgt < cam_z else dnear)
        elo, ehi = max(elo, emin), min(ehi, emax)
        if ehi <= elo:
            continue
        out[j, S_VIS] = 1.0
        out[j, S_DIST] = fast_hypot(wx, wy)
        out[j, S_BLO], out[j, S_BHI] = blo, bhi
        out[j, S_ELO], out[j, S_EHI] = elo, ehi
        # Image area: cast rays across the bearings it covers; each sees the box from its
        # entry foot up to its top edge.
        area = 0.0
        th = heading + blo + 0.5 * (bhi - blo) / SIL_COLUMNS
        dc, ds_ = math.cos(th), math.sin(th)
        step_c, step_s = math.cos((bhi - blo) / SIL_COLUMNS), math.sin((bhi - blo) / SIL_COLUMNS)
        for q in range(SIL_COLUMNS):
            if q > 0:
                dc, ds_ = dc * step_c - ds_ * step_s, ds_ * step_c + dc * step_s
            t0, t1 = _ray_box_2d(cam_x, cam_y, dc, ds_, robots, j)
            if t1 <= t0 or t1 <= 0.0:
                continue
            t0 = max(t0, NEAR)
            e_b = max(fast_atan2(-cam_z, t0), emin)
            e_t = min(fast_atan2(hgt - cam_z, t1 if hgt < cam_z else t0), emax)
            if e_t > e_b:
                r0, r1 = omni_radius(e_b, radius, emin, emax), omni_radius(e_t, radius, emin, emax)
                area += 0.5 * (r1 * r1 - r0 * r0) * (bhi - blo) / SIL_COLUMNS
        out[j, S_AREA] = area


@njit(cache=True)
def _polar_bbox(b0, b1, e0, e1, radius, emin, emax):
    """Bounding box (u0, u1, v0, v1) of the image region bearing [b0, b1] x elevation [e0, e1]."""
    r0, r1 = omni_radius(e0, radius, emin, emax), omni_radius(e1, radius, emin, emax)
    u0, u1, v0, v1 = 1e18, -1e18, 1e18, -1e18
    n = 6
    # Bearings b0 .. b1 in n steps, turned by a fixed rotation (no trigonometry per step).
    c, s = math.cos(b0), math.sin(b0)
    cd, sd = math.cos((b1 - b0) / n), math.sin((b1 - b0) / n)
    for _ in range(n + 1):
        for r in (r0, r1):
            x, y = radius - r * s, radius - r * c
            u0, u1, v0, v1 = min(u0, x), max(u1, x), min(v0, y), max(v1, y)
        c, s = c * cd - s * sd, s * cd + c * sd
    return u0, u1, v0, v1


@njit(cache=True)
def _polar_blob(b0, b1, e0, e1, radius, emin, emax, out):
    """Blob of the annular sector bearing [b0, b1] x elevation [e0, e1] (a ball or a robot)."""
    r0, r1 = omni_radius(e0, radius, emin, emax), omni_radius(e1, radius, emin, emax)
    d = b1 - b0
    area = 0.5 * (r1 * r1 - r0 * r0) * d
    if area < MIN_AREA or r1 <= r0:
        return
    # Centroid of an annular sector: radius 2/3 (r1^3 - r0^3)/(r1^2 - r0^2) * sinc(d/2).
    half = 0.5 * d
    sinc = math.sin(half) / half if half > 1e-9 else 1.0
    rc = 2.0 / 3.0 * (r1**3 - r0**3) / (r1 * r1 - r0 * r0) * sinc
    bm = 0.5 * (b0 + b1)
    out[SEEN] = 1.0
    out[CX], out[CY] = omni_point(bm, rc, radius)
    out[X0], out[X1], out[Y0], out[Y1] = _polar_bbox(b0, b1, e0, e1, radius, emin, emax)
    out[AREA] = area
    out[LEFT_H] = out[RIGHT_H] = out[SPAN] = r1 - r0
    out[BEARING], out[ELEVATION] = omni_direction(out[CX], out[CY], radius, emin, emax)


@njit(cache=True)
def omni_ball(cam_x, cam_y, cam_z, heading, bx, by, r, radius, emin, emax, sil, half_length, out, work):
    """Blob of the ball in the mirror camera; nearer robots hide it (see :func:`persp_ball`).

    A robot covering the ball's whole bearing range leaves only the part above the
    robot's top edge; one covering part of it and reaching above the ball hides those
    bearings; the largest visible piece is the blob.
    """
    _clear(out)
    if abs(bx) > half_length:
        return
    c, s = math.cos(heading), math.sin(heading)
    wx, wy = bx - cam_x, by - cam_y
    fwd, left = wx * c + wy * s, -wx * s + wy * c
    dh = fast_hypot(fwd, left)
    if dh <= r * 1.05:
        return
    beta = fast_atan2(left, fwd)
    gamma = math.asin(r / dh)
    zc = r - cam_z
    eps = fast_atan2(zc, dh)
    delta = math.asin(min(r / fast_hypot(dh, zc), 1.0))
    e0, e1 = eps - delta, eps + delta
    lo, hi = work[0], work[1]
    lo[0], hi[0] = beta - gamma, beta + gamma
    n = 1
    for j in range(sil.shape[0]):
        if sil[j, S_VIS] == 0.0 or sil[j, S_DIST] >= dh:
            continue
        mid = 0.5 * (sil[j, S_BLO] + sil[j, S_BHI])
        shift = _near(mid, beta) - mid
        a, b = sil[j, S_BLO] + shift, sil[j, S_BHI] + shift
        if b <= beta - gamma or a >= beta + gamma:
            continue
        if a <= beta - gamma and b >= beta + gamma:
            e0 = max(e0, sil[j, S_EHI])
        elif sil[j, S_EHI] >= e1:
            n = _subtract(lo, hi, n, a, b)
    e0, e1 = max(e0, emin), min(e1, emax)
    if e1 <= e0 or n == 0:
        return
    best, width = 0, -1.0
    for i in range(n):
        if hi[i] - lo[i] > width:
            best, width = i, hi[i] - lo[i]
    _polar_blob(lo[best], hi[best], e0, e1, radius, emin, emax, out)


@njit(cache=True)
def omni_goal(
    cam_x, cam_y, cam_z, heading, goal_x, half_w, goal_h, radius, emin, emax, sil, out, work, iwork
):
    """Blob of a goal mouth in the mirror camera, integrated over strips across the mouth.

    ``left_h``/``right_h`` are the mean radial extents over the counter-clockwise and
    clockwise halves of the goal (the nearer post's half spans more); nearer robots hide
    the mouth below their top edge.
    """
    _clear(out)
    sign = 1.0 if goal_x > 0 else -1.0
    if cam_x * sign >= abs(goal_x):
        return
    c, s = math.cos(heading), math.sin(heading)
    n = OMNI_GOAL_STRIPS + 1
    bs, rb, rt = work[0], work[1], work[2]
    ref = 0.0
    # The robots in front of the goal, their bearing intervals unwrapped about its middle.
    wx, wy = goal_x - cam_x, -cam_y
    mid_goal = fast_atan2(-wx * s + wy * c, wx * c + wy * s)
    far = fast_hypot(abs(wx), abs(cam_y) + half_w)
    occ, occ_lo, occ_hi = iwork[0], work[3], work[4]
    n_occ = 0
    for j in range(sil.shape[0]):
        if sil[j, S_VIS] > 0.0 and sil[j, S_DIST] < far:
            mid = 0.5 * (sil[j, S_BLO] + sil[j, S_BHI])
            shift = _near(mid, mid_goal) - mid
            occ[n_occ], occ_lo[n_occ], occ_hi[n_occ] = j, sil[j, S_BLO] + shift, sil[j, S_BHI] + shift
            n_occ += 1
    for i in range(n):
        py = half_w - 2.0 * half_w * i / (n - 1)
        wx, wy = goal_x - cam_x, py - cam_y
        fwd, left = wx * c + wy * s, -wx * s + wy * c
        b = fast_atan2(left, fwd)
        ref = _near(b, mid_goal) if i == 0 else _near(b, ref)
        bs[i] = ref
        d = fast_hypot(wx, wy)
        eb, et = fast_atan2(-cam_z, d), fast_atan2(goal_h - cam_z, d)
        for q in range(n_occ):
            if sil[occ[q], S_DIST] < d and occ_lo[q] <= ref <= occ_hi[q]:
                eb = max(eb, sil[occ[q], S_EHI])
        eb, et = max(eb, emin), min(et, emax)
        if et > eb:
            rb[i], rt[i] = omni_radius(eb, radius, emin, emax), omni_radius(et, radius, emin, emax)
        else:
            rb[i], rt[i] = 0.0, 0.0
    area, sx, sy, span = 0.0, 0.0, 0.0, 0.0
    u0, u1, v0, v1 = 1e18, -1e18, 1e18, -1e18
    first, last = -1, -1
    for i in range(n):
        if rt[i] <= rb[i]:
            continue
        if first < 0:
            first = i
        last = i
        span = max(span, rt[i] - rb[i])
        for r in (rb[i], rt[i]):
            x, y = omni_point(bs[i], r, radius)
            u0, u1, v0, v1 = min(u0, x), max(u1, x), min(v0, y), max(v1, y)
        if i + 1 < n and rt[i + 1] > rb[i + 1]:
            d = abs(bs[i + 1] - bs[i])
            r0, r1 = 0.5 * (rb[i] + rb[i + 1]), 0.5 * (rt[i] + rt[i + 1])
            a = 0.5 * (r1 * r1 - r0 * r0) * d
            rc = 2.0 / 3.0 * (r1**3 - r0**3) / (r1 * r1 - r0 * r0)
            x, y = omni_point(0.5 * (bs[i] + bs[i + 1]), rc, radius)
            area += a
            sx += a * x
            sy += a * y
    if first < 0 or area < MIN_AREA:
        return
    out[SEEN] = 1.0
    out[CX], out[CY] = sx / area, sy / area
    out[X0], out[X1], out[Y0], out[Y1] = u0, u1, v0, v1
    out[AREA] = area
    # Mean radial extent over the counter-clockwise (left) and clockwise halves of the
    # bearing range, weighted by the bearing each strip covers (robust to the pixel grid).
    mid = 0.5 * (bs[first] + bs[last])
    sl, wl, sr, wr = 0.0, 0.0, 0.0, 0.0
    for i in range(first, last):
        if rt[i] <= rb[i] or rt[i + 1] <= rb[i + 1]:
            continue
        wgt = abs(bs[i + 1] - bs[i])
        ext = 0.5 * (rt[i] - rb[i] + rt[i + 1] - rb[i + 1])
        if 0.5 * (bs[i] + bs[i + 1]) > mid:
            sl, wl = sl + wgt * ext, wl + wgt
        else:
            sr, wr = sr + wgt * ext, wr + wgt
    out[LEFT_H] = sl / wl if wl > 0 else span
    out[RIGHT_H] = sr / wr if wr > 0 else span
    out[SPAN] = span
    out[BEARING], out[ELEVATION] = omni_direction(out[CX], out[CY], radius, emin, emax)


@njit(cache=True)
def _omni_goal_box(cam_x, cam_y, cam_z, heading, goal_x, half_w, goal_h, radius, emin, emax, box):
    """Whether a goal mouth is in the mirror's view; ``box`` (x0, x1, y0, y1) set to the box
    of its whole image (its bearings between the posts, its elevations from the foot to
    the crossbar at the nearest and farthest points), whatever robots hide of it."""
    sign = 1.0 if goal_x > 0 else -1.0
    if cam_x * sign >= abs(goal_x):
        return False
    c, s = math.cos(heading), math.sin(heading)
    wx = goal_x - cam_x
    b0, b1 = 0.0, 0.0
    for i in range(2):
        wy = (half_w if i == 0 else -half_w) - cam_y
        b = fast_atan2(-wx * s + wy * c, wx * c + wy * s)
        if i == 0:
            b0 = b
        else:
            b1 = _near(b, b0)
    near = abs(wx) if abs(cam_y) <= half_w else fast_hypot(wx, abs(cam_y) - half_w)
    far = fast_hypot(wx, abs(cam_y) + half_w)
    e0 = max(fast_atan2(-cam_z, near), emin)
    e1 = min(max(fast_atan2(goal_h - cam_z, near), fast_atan2(goal_h - cam_z, far)), emax)
    if e1 <= e0:
        return False
    box[0], box[1], box[2], box[3] = _polar_bbox(min(b0, b1), max(b0, b1), e0, e1, radius, emin, emax)
    return True


@njit(cache=True)
def omni_robot_blobs(sil, out, radius, emin, emax, work):
    """Black blobs of the mirror camera, largest first, into ``out`` (K, 13); returns the count.

    Bodies whose image regions overlap make one region, as for the tracker: their
    bearing and elevation intervals are joined.
    """
    n = sil.shape[0]
    box, alive = _sil_boxes(sil, S_BLO, S_BHI, S_ELO, S_EHI, work)  # bearing lo, hi, elevation lo, hi, area
    merged = True
    while merged:
        merged = False
        for a in range(n):
            if not alive[a]:
                continue
            for b in range(a + 1, n):
                if not alive[b]:
                    continue
                mid = 0.5 * (box[b, 0] + box[b, 1])
                shift = _near(mid, 0.5 * (box[a, 0] + box[a, 1])) - mid
                b0, b1 = box[b, 0] + shift, box[b, 1] + shift
                if box[a, 0] <= b1 and b0 <= box[a, 1] and box[a, 2] <= box[b, 3] and box[b, 2] <= box[a, 3]:
                    box[a, 0], box[a, 1] = min(box[a, 0], b0), max(box[a, 1], b1)
                    box[a, 2], box[a, 3] = min(box[a, 2], box[b, 2]), max(box[a, 3], box[b, 3])
                    box[a, 4] += box[b, 4]
                    alive[b] = 0.0
                    merged = True
    for q in range(out.shape[0]):
        _clear(out[q])
    k = 0
    while k < out.shape[0]:
        best, best_area = -1, 0.0
        for j in range(n):
            if alive[j] and box[j, 4] > best_area:
                best, best_area = j, box[j, 4]
        if best < 0:
            break
        alive[best] = 0.0
        _polar_blob(box[best, 0], box[best, 1], box[best, 2], box[best, 3], radius, emin, emax, out[k])
        if out[k, SEEN] > 0.0:
            out[k, AREA] = best_area
            k += 1
    return k


def mirror_polar(camera) -> tuple[np.ndarray, np.ndarray]:
    """Bearing and image radius of every pixel centre of a mirror camera (flattened)."""
    xs = np.arange(camera.size) + 0.5 - camera.radius
    dx, dy = np.meshgrid(xs, xs)
    return np.arctan2(-dx, -dy).ravel(), np.hypot(dx, dy).ravel()


def mirror_rays(camera) -> tuple:
    """A mirror camera's ray table as :func:`all_blobs` takes it.

    (ray-plane bearing, its cos and sin, pixel bearing, pixel radius (flat pixel index),
    then the planes' pixels: plane ``k`` holds entries ``start[k]:start[k + 1]`` of the
    slopes (falling) and flat pixel indices; see :attr:`camera.RayTable.planes`).
    """
    r = camera.rays
    start, slope, _, row, col = r.planes[:5]
    pixel = row.astype(np.int64) * r.width + col.astype(np.int64)
    return (r.bearing, np.cos(r.bearing), np.sin(r.bearing), *mirror_polar(camera), start, slope, pixel)


#: The default mirror's ray table as :func:`~robocup97.vision.geometry.all_blobs` takes it.
OMNI_RAYS = mirror_rays(GOALIE_CAMERA)
