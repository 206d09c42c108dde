"""The geometric fast path: the colour tracker's blobs computed analytically from a world pose.

Instead of drawing an image and thresholding it, these numba kernels project the known
shapes (the ball's sphere, the goal mouth's 1.5 x 0.5 m rectangle, the robots' black
boxes) through the same camera models as :mod:`robocup97.vision.camera` and return the
blob the tracker would report, in the same layout (:data:`BLOB_FIELDS`, pixel units).
Occlusion by nearer robots is applied column by column (a robot hides the columns it
covers, since bodies are as tall as the attackers' cameras); the ball hidden behind
the goal mouth (inside the goal) is not seen.

Every kernel is ``@njit(cache=True)`` with scalar and array arguments only, so other
numba code (the learning engineer's training world) calls the very same functions the
env uses. Signatures are documented in ``docs/vision-kernel-api.md``.

Blob vector (``float64[13]``), written into ``out``:
``seen`` (0/1), ``cx, cy`` (the blob's centre: bounding-box centre for the perspective
camera, centroid for the mirror), ``x0, y0, x1, y1`` (bounding box, ``x1``/``y1``
exclusive), ``area`` (pixels), ``left_h, right_h`` (extent of the blob at its leftmost
and rightmost columns: the goal's apparent post heights; for the mirror, the radial
extent at the two bearing ends, left = counter-clockwise), ``bearing`` (radians, CCW
from the heading, of the blob centre), ``elevation`` (radians above the horizon, of the
blob centre), ``span`` (pixels: the blob's apparent height, i.e. bounding-box height,
for the ball the larger of width and height; for the mirror the largest radial extent).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from robocup97.field import WORLD
from robocup97.vision.camera import ATTACKER_CAMERA, GOALIE_CAMERA

BLOB_FIELDS: tuple[str, ...] = (
    "seen", "cx", "cy", "x0", "y0", "x1", "y1", "area", "left_h", "right_h", "bearing", "elevation", "span",
)  # fmt: skip
SEEN, CX, CY, X0, Y0, X1, Y1, AREA, LEFT_H, RIGHT_H, BEARING, ELEVATION, SPAN = range(13)
BLOB_SIZE = len(BLOB_FIELDS)

#: Smallest blob, in pixels, that the tracker reports (L: below it a region is noise).
MIN_AREA: float = 2.0
#: Rows of the float scratch the kernels share (made by :func:`all_blobs`, used one
#: kernel at a time): rows 0-5 for a kernel's own arrays (the raster's only 0-4, since it
#: hands rows 5-6 on to :func:`omni_pixel_features`), row 7 for all_blobs' region box.
SCRATCH_ROWS: int = 8
#: Strips across a goal mouth when integrating its mirror image.
OMNI_GOAL_STRIPS: int = 16
#: Blobs whose bounding box holds at most this many pixels are counted pixel by pixel.
SMALL_BLOB: int = 64
TWO_PI: float = 2.0 * math.pi
#: Lens near plane (m): geometry closer than this in front of the lens is clipped.
NEAR: float = 0.02

# Module constants for the default cameras and field, read by the scalar kernels.
PF: float = ATTACKER_CAMERA.focal
PU0: float = ATTACKER_CAMERA.centre_u
PVH: float = ATTACKER_CAMERA.horizon_v
PW: float = float(ATTACKER_CAMERA.width)
PH: float = float(ATTACKER_CAMERA.height)
P_OFFSET: float = ATTACKER_CAMERA.forward_offset
OR_: float = GOALIE_CAMERA.radius
OEMIN: float = GOALIE_CAMERA.elevation_min
OEMAX: float = GOALIE_CAMERA.elevation_max
BALL_R: float = WORLD.ball.radius
HALF_LENGTH: float = WORLD.field.half_length
GOAL_HALF_W: float = WORLD.field.goal_width / 2.0
GOAL_H: float = WORLD.field.goal_height
#: The default mirror's ray table as :func:`all_blobs` takes it (see :func:`mirror_rays`).
OMNI_RAYS = None  # set below, once the helpers exist

#: What a robot's tracker reports each frame: one blob per slot (see :func:`all_blobs`).
SLOTS: tuple[str, ...] = ("ball", "target goal", "own goal", "robot 1", "robot 2", "robot 3")
SLOT_BALL, SLOT_TARGET, SLOT_OWN, SLOT_ROBOTS = 0, 1, 2, 3
N_SLOTS = len(SLOTS)
N_ROBOT_SLOTS = N_SLOTS - SLOT_ROBOTS

#: Columns of a silhouette row (see :func:`persp_silhouettes`).
S_VIS, S_U0, S_U1, S_VT, S_VB, S_DIST, S_BLO, S_BHI, S_ELO, S_EHI, S_AREA = range(11)
SIL_SIZE = 11
#: Image columns cast across a robot to find its silhouette's vertical extent.
SIL_COLUMNS = 8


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
def persp_direction(cx, cy, f, u0, vh):
    """Bearing (CCW, radians) and elevation of the ray through image point (cx, cy)."""
    b = math.atan((u0 - cx) / f)
    return b, math.atan((vh - cy) * math.cos(b) / f)


@njit(cache=True)
def camera_pose(rx, ry, rh, offset):
    """Lens position of a robot at (rx, ry) heading rh whose camera sits ``offset`` ahead."""
    return rx + offset * math.cos(rh), ry + offset * math.sin(rh)


# --- robots: silhouettes (occluders and black blobs) ----------------------------------------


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


# --- the ball ---------------------------------------------------------------------------------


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


# --- the goal ---------------------------------------------------------------------------------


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


# --- robots as blobs --------------------------------------------------------------------------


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


# --- the omnidirectional camera -------------------------------------------------------------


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
    for i in range(n):
        y, x = divmod(pixels[i], size)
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
def _rect_distance(px, py, robots, j):
    """Distance from point (px, py) to body ``j``'s footprint (0 inside)."""
    ox, oy, c, s = robots[j, 0], robots[j, 1], robots[j, 6], robots[j, 7]
    half_l, half_w = 0.5 * robots[j, 3], 0.5 * robots[j, 4]
    lx, ly = (px - ox) * c + (py - oy) * s, -(px - ox) * s + (py - oy) * c
    dx, dy = max(abs(lx) - half_l, 0.0), max(abs(ly) - half_w, 0.0)
    return fast_hypot(dx, dy)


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


# --- small regions of the mirror image, counted on its pixel grid -------------------------------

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
                y, x = divmod(p, size)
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


# --- every robot, one step -------------------------------------------------------------------


@njit(cache=True)
def body_table(robots):
    """The ``(N, 6)`` robot table with the cos and sin of each heading appended (N, 8)."""
    body = np.empty((robots.shape[0], 8))
    for j in range(robots.shape[0]):
        body[j, :6] = robots[j, :6]
        body[j, 6], body[j, 7] = math.cos(robots[j, 2]), math.sin(robots[j, 2])
    return body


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
                    1, cx, cy, cz, heading, body, j, sil, ball_x, ball_y, ball_r, half_length, gxs,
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
                            0, cx, cy, cz, heading, body, j, sil, ball_x, ball_y, ball_r, half_length, gx,
                            goal_half_w, goal_h, rays, box, radius, emin, emax, o[SLOT_BALL], work, iwork,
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
                        2, cx, cy, cz, heading, body, j, sil, ball_x, ball_y, ball_r, half_length, gx,
                        goal_half_w, goal_h, rays, box, radius, emin, emax, b, work, iwork,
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


OMNI_RAYS = mirror_rays(GOALIE_CAMERA)
