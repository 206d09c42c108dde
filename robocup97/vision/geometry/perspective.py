"""The attackers' wide-lens (perspective) camera: robot silhouettes, the ball, the goal
mouth and the black robot blobs, as the tracker would report them.

Occlusion by nearer robots is applied column by column (a robot hides the columns it
covers, since bodies are as tall as the attackers' cameras); the ball hidden behind the
goal mouth (inside the goal) is not seen.
"""

from __future__ import annotations

import math

from numba import njit

from robocup97 import jitcache
from robocup97.vision.geometry.common import (
    _clear,
    _footprint_camera,
    _ray_box_2d,
    _sil_boxes,
    _subtract,
    pixel_hi,
    pixel_lo,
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
    RIGHT_H,
    S_AREA,
    S_DIST,
    S_U0,
    S_U1,
    S_VB,
    S_VIS,
    S_VT,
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

#: Blobs whose bounding box holds at most this many pixels are counted pixel by pixel.
SMALL_BLOB: int = 64


@njit(cache=True)
def persp_direction(cx, cy, f, u0, vh):
    """Bearing (CCW, radians) and elevation of the ray through image point (cx, cy)."""
    b = math.atan((u0 - cx) / f)
    return b, math.atan((vh - cy) * math.cos(b) / f)


@njit(cache=True)
def camera_pose(rx, ry, rh, offset):
    """Lens position of a robot at (rx, ry) heading rh whose camera sits ``offset`` ahead."""
    return rx + offset * math.cos(rh), ry + offset * math.sin(rh)


@njit(cache=True)
def _clip_near(fw, lf, n, near, cfw, clf):
    """Sutherland-Hodgman clip of polygon (fw, lf)[:n] to fw >= near; returns vertex count."""
    m = 0
    for i in range(n):
        j = (i + 1) % n
        a_in, b_in = fw[i] >= near, fw[j] >= near
        if a_in:
            cfw[m], clf[m] = fw[i], lf[i]
            m += 1
        if a_in != b_in:
            t = (near - fw[i]) / (fw[j] - fw[i])
            cfw[m], clf[m] = near, lf[i] + t * (lf[j] - lf[i])
            m += 1
    return m


@njit(cache=True)
def persp_silhouettes(cam_x, cam_y, cam_z, heading, robots, self_index, f, u0, vh, width, height, out, work):
    """Image footprint of every robot body for a perspective camera, into ``out`` (N, 10).

    ``robots`` is the ``(N, 8)`` body table (:func:`body_table`). Row j of ``out``:
    visible, u0, u1, v_top, v_bottom (the silhouette's bounding box, clipped to the
    image), horizontal distance from the lens to the body's centre and the image area
    (the bearing columns, used by the mirror only, stay 0). Row ``self_index`` is the
    camera's own body (never visible).
    """
    c, s = math.cos(heading), math.sin(heading)
    fw, lf, cfw, clf = work[0, :4], work[1, :4], work[2, :8], work[3, :8]
    # The image's left and right edges as lines left = k * forward in the camera frame
    # (with the lengths of their normals), to pass over bodies wholly outside the view.
    k_left, k_right = u0 / f, (width - u0) / f
    n_left, n_right = math.sqrt(1.0 + k_left * k_left), math.sqrt(1.0 + k_right * k_right)
    for j in range(robots.shape[0]):
        for q in range(SIL_SIZE):
            out[j, q] = 0.0
        if j == self_index:
            continue
        # The footprint lies within `reach` of its centre: behind the near plane or beyond
        # an image edge means no silhouette (the margin keeps rounding on the safe side).
        wx, wy = robots[j, 0] - cam_x, robots[j, 1] - cam_y
        fc, lc = wx * c + wy * s, -wx * s + wy * c
        reach = 0.5 * math.sqrt(robots[j, 3] ** 2 + robots[j, 4] ** 2) + 1e-6
        if fc + reach < NEAR or lc - k_left * fc > reach * n_left or -lc - k_right * fc > reach * n_right:
            continue
        _footprint_camera(cam_x, cam_y, c, s, robots, j, fw, lf)
        m = _clip_near(fw, lf, 4, NEAR, cfw, clf)
        if m == 0:
            continue
        hgt = robots[j, 5]
        ulo, uhi = 1e18, -1e18
        for i in range(m):
            u = u0 - f * clf[i] / cfw[i]
            ulo, uhi = min(ulo, u), max(uhi, u)
        if uhi <= 0.0 or ulo >= width:
            continue
        ulo, uhi = max(pixel_lo(ulo), 0), min(pixel_hi(uhi), width)
        if uhi <= ulo:
            continue
        # Vertical extent: cast the columns across the visible part (image columns are
        # vertical planes): bottom at the nearest footprint point, top at the top edge.
        vt, vb = 1e18, -1e18
        col_sum, col_n = 0.0, 0
        ncol = min(SIL_COLUMNS, uhi - ulo)
        for q in range(ncol):
            # Pixel-column centres spread from the first to the last covered column.
            u = ulo + 0.5 + (uhi - ulo - 1) * (q / (ncol - 1) if ncol > 1 else 0.5)
            k = (u0 - u) / f
            norm = math.sqrt(1.0 + k * k)
            dx, dy = (c - s * k) / norm, (s + c * k) / norm
            t0, t1 = _ray_box_2d(cam_x, cam_y, dx, dy, robots, j)
            t0 = max(t0, 0.0)
            if t1 <= t0:
                continue
            fwd_in, fwd_out = max(t0, NEAR) / norm, t1 / norm
            cb = vh + f * cam_z / fwd_in
            ct = vh - f * (hgt - cam_z) / (fwd_in if hgt > cam_z else fwd_out)
            vb, vt = max(vb, cb), min(vt, ct)
            col_sum += max(min(pixel_hi(cb), height) - max(pixel_lo(ct), 0), 0)
            col_n += 1
        vt, vb = max(pixel_lo(vt), 0), min(pixel_hi(vb), height)
        if vb <= vt:
            continue
        out[j, S_VIS] = 1.0
        out[j, S_U0], out[j, S_U1] = ulo, uhi
        out[j, S_VT], out[j, S_VB] = vt, vb
        out[j, S_DIST] = math.hypot(robots[j, 0] - cam_x, robots[j, 1] - cam_y)
        out[j, S_AREA] = col_sum / max(col_n, 1) * (uhi - ulo)


@njit(cache=True)
def persp_ball(
    cam_x, cam_y, cam_z, heading, bx, by, r, f, u0, vh, width, height, sil, half_length, out, work
):
    """Blob of the ball (sphere of radius r resting at (bx, by)) in a perspective camera.

    ``sil`` are the robots' silhouettes (:func:`persp_silhouettes`; pass ``(0, 10)`` for
    none): a robot nearer than the ball hides the columns it covers, and the largest
    visible piece is the blob (the tracker keeps the largest region). A ball whose
    centre is behind a goal line is behind the goal mouth and not seen.
    """
    _clear(out)
    if abs(bx) > half_length:
        return
    c, s = math.cos(heading), math.sin(heading)
    wx, wy = bx - cam_x, by - cam_y
    fwd, left = wx * c + wy * s, -wx * s + wy * c
    zc = r - cam_z
    dh = math.hypot(fwd, left)
    if dh <= r * 1.05 or fwd <= NEAR:
        return
    beta = math.atan2(left, fwd)
    gamma = math.asin(r / dh)
    lim = 0.5 * math.pi - 1e-3
    b_hi = min(beta + gamma, lim)
    b_lo = max(beta - gamma, -lim)
    u_left = u0 - f * math.tan(b_hi)
    u_right = u0 - f * math.tan(b_lo)
    d3 = math.hypot(dh, zc)
    eps = math.atan2(zc, dh)
    delta = math.asin(min(r / d3, 1.0))
    cb = math.cos(beta)
    v_top = vh - f * math.tan(min(eps + delta, lim)) / cb
    v_bot = vh - f * math.tan(max(eps - delta, -lim)) / cb
    uc, vc = 0.5 * (u_left + u_right), 0.5 * (v_top + v_bot)
    ax, ay = 0.5 * (u_right - u_left), 0.5 * (v_bot - v_top)
    if ax <= 0.0 or ay <= 0.0:
        return
    lo, hi = work[0], work[1]
    lo[0], hi[0] = max(u_left, 0.0), min(u_right, width)
    n = 1 if hi[0] > lo[0] else 0
    for j in range(sil.shape[0]):
        if n == 0:
            break
        if sil[j, S_VIS] > 0.0 and sil[j, S_DIST] < dh and sil[j, S_VT] <= max(v_top, 0.0):
            n = _subtract(lo, hi, n, sil[j, S_U0], sil[j, S_U1])
    best, best_area = -1, 0.0
    y0b, y1b = 0.0, 0.0
    for i in range(n):
        a, b = lo[i], hi[i]
        # Ellipse area between columns a and b, with the chord height at the widest column.
        ta, tb = max(min((a - uc) / ax, 1.0), -1.0), max(min((b - uc) / ax, 1.0), -1.0)
        area = (
            ax
            * ay
            * (tb * math.sqrt(1 - tb * tb) + math.asin(tb) - ta * math.sqrt(1 - ta * ta) - math.asin(ta))
        )
        if a <= uc <= b:
            half = ay
        else:
            t = ta if a > uc else tb
            half = ay * math.sqrt(max(0.0, 1.0 - t * t))
        y0, y1 = max(vc - half, 0.0), min(vc + half, height)
        if y1 <= y0:
            continue
        area *= (y1 - y0) / (2.0 * half)
        if area > best_area:
            best, best_area, y0b, y1b = i, area, y0, y1
    if best < 0:
        return
    # The tracker counts pixels whose centres fall inside: snap the box to that grid.
    x0, x1, y0, y1 = pixel_lo(lo[best]), pixel_hi(hi[best]), pixel_lo(y0b), pixel_hi(y1b)
    if x1 <= x0 or y1 <= y0:
        return
    if (x1 - x0) * (y1 - y0) <= SMALL_BLOB:
        # A small ball: count the pixel centres inside its outline, as the tracker does,
        # so that whether it is seen at all (two pixels or more) matches the pixel path.
        count, nx0, nx1, ny0, ny1 = 0, x1, x0, y1, y0
        for y in range(y0, y1):
            for x in range(x0, x1):
                dx, dy = (x + 0.5 - uc) / ax, (y + 0.5 - vc) / ay
                if dx * dx + dy * dy <= 1.0:
                    count += 1
                    nx0, nx1, ny0, ny1 = min(nx0, x), max(nx1, x + 1), min(ny0, y), max(ny1, y + 1)
        if count < MIN_AREA:
            return
        best_area, x0, x1, y0, y1 = float(count), nx0, nx1, ny0, ny1
    elif best_area < MIN_AREA:
        return
    out[SEEN] = 1.0
    out[X0], out[X1], out[Y0], out[Y1] = x0, x1, y0, y1
    out[CX], out[CY] = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    out[AREA] = best_area
    out[LEFT_H] = out[RIGHT_H] = y1 - y0
    out[SPAN] = max(y1 - y0, x1 - x0)
    out[BEARING], out[ELEVATION] = persp_direction(out[CX], out[CY], f, u0, vh)


@njit(cache=True)
def _column_depth(cam_x, cam_y, c, s, u, f, u0, goal_x):
    """Horizontal distance from the lens to the goal line x = goal_x along image column u."""
    k = (u0 - u) / f
    dx, dy = c - s * k, s + c * k
    if abs(dx) < 1e-12:
        return 1e18
    t = (goal_x - cam_x) / dx
    return t * math.hypot(dx, dy) if t > 0 else 1e18


@njit(cache=True)
def persp_goal(
    cam_x, cam_y, cam_z, heading, goal_x, half_w, goal_h, f, u0, vh, width, height, sil, out, work, iwork
):
    """Blob of the goal whose mouth spans y in [-half_w, half_w] at x = goal_x (height goal_h).

    The mouth is a flat rectangle in the goal line, visible from the field side only.
    Its image is a trapezoid between the two posts. A nearer robot that reaches above
    the goal's top edge hides the columns it covers (the largest visible piece is the
    blob); a lower one hides the goal below its own top edge. ``left_h``/``right_h``
    are the mean column heights over the left and right halves of the blob (the nearer
    post's half is taller), counted on the pixel grid like the tracker does.
    """
    _clear(out)
    sign = 1.0 if goal_x > 0 else -1.0
    if cam_x * sign >= abs(goal_x):
        return
    c, s = math.cos(heading), math.sin(heading)
    pts_f, pts_l = work[4, :2], work[5, :2]
    for i in range(2):
        py = half_w if i == 0 else -half_w
        wx, wy = goal_x - cam_x, py - cam_y
        pts_f[i], pts_l[i] = wx * c + wy * s, -wx * s + wy * c
    if pts_f[0] < NEAR and pts_f[1] < NEAR:
        return
    for i in range(2):
        if pts_f[i] < NEAR:
            o = 1 - i
            t = (NEAR - pts_f[o]) / (pts_f[i] - pts_f[o])
            pts_l[i] = pts_l[o] + t * (pts_l[i] - pts_l[o])
            pts_f[i] = NEAR
    ua = u0 - f * pts_l[0] / pts_f[0]
    ub = u0 - f * pts_l[1] / pts_f[1]
    ta = vh - f * (goal_h - cam_z) / pts_f[0]
    tb = vh - f * (goal_h - cam_z) / pts_f[1]
    ba = vh + f * cam_z / pts_f[0]
    bb = vh + f * cam_z / pts_f[1]
    if ua > ub:
        ua, ub, ta, tb, ba, bb = ub, ua, tb, ta, bb, ba
    if ub <= 0.0 or ua >= width or ub - ua < 1e-9:
        return
    span = ub - ua
    # Visible column intervals: the image minus robots that hide the goal's full height.
    n_sil = sil.shape[0]
    lo, hi = work[0], work[1]
    lo[0], hi[0] = max(ua, 0.0), min(ub, width)
    n = 1 if hi[0] > lo[0] else 0
    for j in range(n_sil):
        if n == 0:
            break
        if sil[j, S_VIS] == 0.0:
            continue
        uc = 0.5 * (sil[j, S_U0] + sil[j, S_U1])
        if sil[j, S_DIST] >= _column_depth(cam_x, cam_y, c, s, uc, f, u0, goal_x):
            continue
        top = min(
            ta + (tb - ta) * (min(max(sil[j, S_U0], ua), ub) - ua) / span,
            ta + (tb - ta) * (min(max(sil[j, S_U1], ua), ub) - ua) / span,
        )
        if sil[j, S_VT] <= max(top, 0.0) + 0.5:
            n = _subtract(lo, hi, n, sil[j, S_U0], sil[j, S_U1])
    # The robots whose columns meet the goal's: only they can hide its bottom anywhere.
    near = iwork[0]
    n_near = 0
    for j in range(n_sil):
        if sil[j, S_VIS] > 0.0 and sil[j, S_U1] > max(ua, 0.0) - 1.0 and sil[j, S_U0] < min(ub, width) + 1.0:
            near[n_near] = j
            n_near += 1
    best_area, best = 0.0, -1
    x0b, x1b, y0b, y1b = 0, 0, 0, 0
    hs, best_h = work[2], work[3]
    for i in range(n):
        x0, x1 = max(pixel_lo(lo[i]), 0), min(pixel_hi(hi[i]), int(width))
        area, y0, y1 = 0.0, 1 << 30, -1
        # Height of the goal in every pixel column, as the tracker counts it.
        for x in range(x0, x1):
            u = x + 0.5
            depth = _column_depth(cam_x, cam_y, c, s, u, f, u0, goal_x)
            top = ta + (tb - ta) * (u - ua) / span
            bot = ba + (bb - ba) * (u - ua) / span
            for q in range(n_near):
                j = near[q]
                if sil[j, S_DIST] < depth and sil[j, S_U0] <= x < sil[j, S_U1]:
                    bot = min(bot, sil[j, S_VT])
            r0, r1 = max(pixel_lo(top), 0), min(pixel_hi(bot), int(height))
            h = max(r1 - r0, 0)
            hs[x - x0] = h
            if h > 0:
                y0, y1 = min(y0, r0), max(y1, r1)
            area += h
        if area > best_area:
            best_area, best, x0b, x1b, y0b, y1b = area, i, x0, x1, y0, y1
            for q in range(x1 - x0):  # element by element: a slice copy costs more here
                best_h[q] = hs[q]
    if best < 0 or best_area < MIN_AREA:
        return
    ncol = x1b - x0b
    mid = 0.5 * (ncol - 1)
    sl, nl, sr, nr = 0.0, 0, 0.0, 0
    for q in range(ncol):
        if q < mid:
            sl, nl = sl + best_h[q], nl + 1
        elif q > mid:
            sr, nr = sr + best_h[q], nr + 1
    out[SEEN] = 1.0
    out[X0], out[X1] = x0b, x1b
    out[Y0], out[Y1] = y0b, y1b
    out[CX], out[CY] = 0.5 * (x0b + x1b), 0.5 * (y0b + y1b)
    out[AREA] = best_area
    out[LEFT_H] = sl / nl if nl else y1b - y0b
    out[RIGHT_H] = sr / nr if nr else y1b - y0b
    out[SPAN] = y1b - y0b
    out[BEARING], out[ELEVATION] = persp_direction(out[CX], out[CY], f, u0, vh)


@njit(cache=True)
def robot_blobs(sil, out, f, u0, vh, work):
    """Merge overlapping robot silhouettes into black blobs, largest first, into ``out`` (K, 13).

    Touching black bodies make one region for the tracker, so overlapping boxes are
    merged (their bounding boxes joined). Returns the number of blobs written (<= K).
    """
    n = sil.shape[0]
    box, alive = _sil_boxes(sil, S_U0, S_VT, S_U1, S_VB, work)  # u0, v0, u1, v1, area
    merged = True
    while merged:
        merged = False
        for a in range(n):
            if not alive[a]:
                continue
            for b in range(a + 1, n):
                if not alive[b]:
                    continue
                # Boxes on the pixel grid (exclusive ends) that overlap or share an edge
                # touch for the tracker's 8-way connectivity.
                if (
                    box[a, 0] <= box[b, 2]
                    and box[b, 0] <= box[a, 2]
                    and box[a, 1] <= box[b, 3]
                    and box[b, 1] <= box[a, 3]
                ):
                    ox = min(box[a, 2], box[b, 2]) - max(box[a, 0], box[b, 0])
                    oy = min(box[a, 3], box[b, 3]) - max(box[a, 1], box[b, 1])
                    box[a, 4] = box[a, 4] + box[b, 4] - max(ox, 0.0) * max(oy, 0.0)
                    box[a, 0], box[a, 1] = min(box[a, 0], box[b, 0]), min(box[a, 1], box[b, 1])
                    box[a, 2], box[a, 3] = max(box[a, 2], box[b, 2]), max(box[a, 3], box[b, 3])
                    alive[b] = 0.0
                    merged = True
    k = 0
    for q in range(out.shape[0]):
        _clear(out[q])
    while k < out.shape[0]:
        best, best_area = -1, 0.0
        for j in range(n):
            if alive[j] and box[j, 4] > best_area:
                best, best_area = j, box[j, 4]
        if best < 0:
            break
        alive[best] = 0.0
        o = out[k]
        o[SEEN] = 1.0
        o[X0], o[Y0], o[X1], o[Y1] = box[best, 0], box[best, 1], box[best, 2], box[best, 3]
        o[CX], o[CY] = 0.5 * (o[X0] + o[X1]), 0.5 * (o[Y0] + o[Y1])
        o[AREA] = best_area
        o[LEFT_H] = o[RIGHT_H] = o[SPAN] = o[Y1] - o[Y0]
        o[BEARING], o[ELEVATION] = persp_direction(o[CX], o[CY], f, u0, vh)
        k += 1
    return k
