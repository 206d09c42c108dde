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

#: What a robot's tracker reports each frame: one blob per slot (see :func:`all_blobs`).
SLOTS: tuple[str, ...] = ("ball", "target goal", "own goal", "robot 1", "robot 2", "robot 3")
SLOT_BALL, SLOT_TARGET, SLOT_OWN, SLOT_ROBOTS = 0, 1, 2, 3
N_SLOTS = len(SLOTS)
N_ROBOT_SLOTS = N_SLOTS - SLOT_ROBOTS

#: Columns of a silhouette row (see :func:`persp_silhouettes`).
S_VIS, S_U0, S_U1, S_VT, S_VB, S_DIST, S_BLO, S_BHI, S_ELO, S_EHI = range(10)
SIL_SIZE = 10


@njit(cache=True)
def _clear(out):
    for i in range(out.shape[0]):
        out[i] = 0.0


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
def _footprint_camera(cam_x, cam_y, c, s, ox, oy, oh, half_l, half_w, fw, lf):
    """Footprint corners of a box in the camera frame (forward, left), counter-clockwise."""
    co, so = math.cos(oh), math.sin(oh)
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
def persp_silhouettes(cam_x, cam_y, cam_z, heading, robots, self_index, f, u0, vh, width, height, out):
    """Image footprint of every robot body for a perspective camera, into ``out`` (N, 10).

    ``robots`` is ``(N, 6)``: x, y, heading, length, width, height. Row j of ``out``:
    visible, u0, u1, v_top, v_bottom (the silhouette's bounding box, clipped to the
    image), horizontal distance from the lens to the body's centre, and the bearing
    interval it covers. Row ``self_index`` is the camera's own body (never visible).
    """
    c, s = math.cos(heading), math.sin(heading)
    fw = np.empty(4)
    lf = np.empty(4)
    cfw = np.empty(8)
    clf = np.empty(8)
    for j in range(robots.shape[0]):
        for q in range(SIL_SIZE):
            out[j, q] = 0.0
        if j == self_index:
            continue
        _footprint_camera(
            cam_x,
            cam_y,
            c,
            s,
            robots[j, 0],
            robots[j, 1],
            robots[j, 2],
            0.5 * robots[j, 3],
            0.5 * robots[j, 4],
            fw,
            lf,
        )
        m = _clip_near(fw, lf, 4, NEAR, cfw, clf)
        if m == 0:
            continue
        hgt = robots[j, 5]
        ulo, uhi, vt, vb = 1e18, -1e18, 1e18, -1e18
        blo, bhi = 1e18, -1e18
        for i in range(m):
            u = u0 - f * clf[i] / cfw[i]
            ulo, uhi = min(ulo, u), max(uhi, u)
            vt = min(vt, vh - f * (hgt - cam_z) / cfw[i])
            vb = max(vb, vh + f * cam_z / cfw[i])
            b = math.atan2(clf[i], cfw[i])
            blo, bhi = min(blo, b), max(bhi, b)
        if uhi <= 0.0 or ulo >= width or vb <= 0.0 or vt >= height:
            continue
        out[j, S_VIS] = 1.0
        out[j, S_U0], out[j, S_U1] = max(ulo, 0.0), min(uhi, width)
        out[j, S_VT], out[j, S_VB] = max(vt, 0.0), min(vb, height)
        out[j, S_DIST] = math.hypot(robots[j, 0] - cam_x, robots[j, 1] - cam_y)
        out[j, S_BLO], out[j, S_BHI] = blo, bhi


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
def persp_ball(cam_x, cam_y, cam_z, heading, bx, by, r, f, u0, vh, width, height, sil, half_length, out):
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
    lo = np.empty(sil.shape[0] + 2)
    hi = np.empty(sil.shape[0] + 2)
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
    if best < 0 or best_area < MIN_AREA:
        return
    out[SEEN] = 1.0
    out[X0], out[X1], out[Y0], out[Y1] = lo[best], hi[best], y0b, y1b
    out[CX], out[CY] = 0.5 * (lo[best] + hi[best]), 0.5 * (y0b + y1b)
    out[AREA] = best_area
    out[LEFT_H] = out[RIGHT_H] = y1b - y0b
    out[SPAN] = max(y1b - y0b, hi[best] - lo[best])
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
def persp_goal(cam_x, cam_y, cam_z, heading, goal_x, half_w, goal_h, f, u0, vh, width, height, sil, out):
    """Blob of the goal whose mouth spans y in [-half_w, half_w] at x = goal_x (height goal_h).

    The mouth is a flat rectangle in the goal line, visible from the field side only.
    Its image is a trapezoid between the two posts; ``left_h``/``right_h`` are its
    heights at the leftmost and rightmost visible columns (a nearer post looks taller).
    A nearer robot covering an end column hides the goal below the robot's top there.
    """
    _clear(out)
    sign = 1.0 if goal_x > 0 else -1.0
    if cam_x * sign >= abs(goal_x):
        return
    c, s = math.cos(heading), math.sin(heading)
    pts_f = np.empty(2)
    pts_l = np.empty(2)
    for i, py in enumerate((half_w, -half_w)):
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
    xl, xr = max(ua, 0.0), min(ub, width)
    if xr <= xl:
        return
    span = ub - ua
    tl = ta + (tb - ta) * (xl - ua) / span
    tr = ta + (tb - ta) * (xr - ua) / span
    bl = ba + (bb - ba) * (xl - ua) / span
    br = ba + (bb - ba) * (xr - ua) / span
    # Robots in front of an end column cover the goal below their top edge there.
    for end in range(2):
        u = xl + 0.5 if end == 0 else xr - 0.5
        depth = _column_depth(cam_x, cam_y, c, s, u, f, u0, goal_x)
        for j in range(sil.shape[0]):
            if sil[j, S_VIS] > 0.0 and sil[j, S_DIST] < depth and sil[j, S_U0] <= u <= sil[j, S_U1]:
                if end == 0:
                    bl = min(bl, sil[j, S_VT])
                else:
                    br = min(br, sil[j, S_VT])
    tl, tr = min(max(tl, 0.0), height), min(max(tr, 0.0), height)
    bl, br = min(max(bl, 0.0), height), min(max(br, 0.0), height)
    hl_, hr_ = max(bl - tl, 0.0), max(br - tr, 0.0)
    area = (xr - xl) * 0.5 * (hl_ + hr_)
    if area < MIN_AREA or (hl_ <= 0.0 and hr_ <= 0.0):
        return
    out[SEEN] = 1.0
    out[X0], out[X1] = xl, xr
    out[Y0], out[Y1] = min(tl, tr), max(bl, br)
    out[CX], out[CY] = 0.5 * (xl + xr), 0.5 * (out[Y0] + out[Y1])
    out[AREA] = area
    out[LEFT_H], out[RIGHT_H] = hl_, hr_
    out[SPAN] = out[Y1] - out[Y0]
    out[BEARING], out[ELEVATION] = persp_direction(out[CX], out[CY], f, u0, vh)


# --- robots as blobs --------------------------------------------------------------------------


@njit(cache=True)
def robot_blobs(sil, out, f, u0, vh):
    """Merge overlapping robot silhouettes into black blobs, largest first, into ``out`` (K, 13).

    Touching black bodies make one region for the tracker, so overlapping boxes are
    merged (their bounding boxes joined). Returns the number of blobs written (<= K).
    """
    n = sil.shape[0]
    box = np.zeros((n, 5))  # u0, v0, u1, v1, area
    alive = np.zeros(n, np.bool_)
    for j in range(n):
        if sil[j, S_VIS] > 0.0:
            box[j, 0], box[j, 1], box[j, 2], box[j, 3] = (
                sil[j, S_U0],
                sil[j, S_VT],
                sil[j, S_U1],
                sil[j, S_VB],
            )
            box[j, 4] = (box[j, 2] - box[j, 0]) * (box[j, 3] - box[j, 1])
            alive[j] = box[j, 4] >= MIN_AREA
    merged = True
    while merged:
        merged = False
        for a in range(n):
            if not alive[a]:
                continue
            for b in range(a + 1, n):
                if not alive[b]:
                    continue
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
                    alive[b] = False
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
        alive[best] = False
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
def _wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


@njit(cache=True)
def _near(a, ref):
    """``a`` shifted by whole turns to lie within pi of ``ref``."""
    return ref + _wrap(a - ref)


@njit(cache=True)
def _rect_distance(px, py, ox, oy, oh, half_l, half_w):
    """Distance from point (px, py) to an oriented rectangle (0 inside)."""
    c, s = math.cos(oh), math.sin(oh)
    lx, ly = (px - ox) * c + (py - oy) * s, -(px - ox) * s + (py - oy) * c
    dx, dy = max(abs(lx) - half_l, 0.0), max(abs(ly) - half_w, 0.0)
    return math.hypot(dx, dy)


@njit(cache=True)
def omni_silhouettes(cam_x, cam_y, cam_z, heading, robots, self_index, radius, emin, emax, out):
    """Mirror-image footprint of every robot body, into ``out`` (N, 10) (see :func:`persp_silhouettes`).

    Per row: visible, bounding box (u0, u1, v_top, v_bottom), distance to the body's
    centre, bearing interval (lo <= hi, unwrapped about the body's centre bearing) and
    the elevation interval it covers (from its nearest foot up to its top edge).
    """
    c, s = math.cos(heading), math.sin(heading)
    fw = np.empty(4)
    lf = np.empty(4)
    for j in range(robots.shape[0]):
        for q in range(SIL_SIZE):
            out[j, q] = 0.0
        if j == self_index:
            continue
        ox, oy, oh = robots[j, 0], robots[j, 1], robots[j, 2]
        hl_, hw_ = 0.5 * robots[j, 3], 0.5 * robots[j, 4]
        _footprint_camera(cam_x, cam_y, c, s, ox, oy, oh, hl_, hw_, fw, lf)
        wx, wy = ox - cam_x, oy - cam_y
        bc = math.atan2(-wx * s + wy * c, wx * c + wy * s)
        blo, bhi, dfar = 1e18, -1e18, 0.0
        for i in range(4):
            b = _near(math.atan2(lf[i], fw[i]), bc)
            blo, bhi = min(blo, b), max(bhi, b)
            dfar = max(dfar, math.hypot(fw[i], lf[i]))
        dnear = max(_rect_distance(cam_x, cam_y, ox, oy, oh, hl_, hw_), NEAR)
        hgt = robots[j, 5]
        elo = math.atan2(-cam_z, dnear)
        ehi = math.atan2(hgt - cam_z, dfar if hgt < cam_z else dnear)
        elo, ehi = max(elo, emin), min(ehi, emax)
        if ehi <= elo:
            continue
        out[j, S_VIS] = 1.0
        out[j, S_DIST] = math.hypot(wx, wy)
        out[j, S_BLO], out[j, S_BHI] = blo, bhi
        out[j, S_ELO], out[j, S_EHI] = elo, ehi
        _polar_bbox(blo, bhi, elo, ehi, radius, emin, emax, out[j, S_U0 : S_VB + 1])


@njit(cache=True)
def _polar_bbox(b0, b1, e0, e1, radius, emin, emax, box):
    """Bounding box (u0, u1, v0, v1) of the image region bearing [b0, b1] x elevation [e0, e1]."""
    r0, r1 = omni_radius(e0, radius, emin, emax), omni_radius(e1, radius, emin, emax)
    u0, u1, v0, v1 = 1e18, -1e18, 1e18, -1e18
    n = 6
    for i in range(n + 1):
        b = b0 + (b1 - b0) * i / n
        for r in (r0, r1):
            x, y = omni_point(b, r, radius)
            u0, u1, v0, v1 = min(u0, x), max(u1, x), min(v0, y), max(v1, y)
    box[0], box[1], box[2], box[3] = u0, u1, v0, v1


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
    box = np.empty(4)
    _polar_bbox(b0, b1, e0, e1, radius, emin, emax, box)
    out[SEEN] = 1.0
    out[CX], out[CY] = omni_point(bm, rc, radius)
    out[X0], out[X1], out[Y0], out[Y1] = box[0], box[1], box[2], box[3]
    out[AREA] = area
    out[LEFT_H] = out[RIGHT_H] = out[SPAN] = r1 - r0
    out[BEARING], out[ELEVATION] = omni_direction(out[CX], out[CY], radius, emin, emax)


@njit(cache=True)
def omni_ball(cam_x, cam_y, cam_z, heading, bx, by, r, radius, emin, emax, sil, half_length, out):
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
    dh = math.hypot(fwd, left)
    if dh <= r * 1.05:
        return
    beta = math.atan2(left, fwd)
    gamma = math.asin(r / dh)
    zc = r - cam_z
    eps = math.atan2(zc, dh)
    delta = math.asin(min(r / math.hypot(dh, zc), 1.0))
    e0, e1 = eps - delta, eps + delta
    lo = np.empty(sil.shape[0] + 2)
    hi = np.empty(sil.shape[0] + 2)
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
def omni_goal(cam_x, cam_y, cam_z, heading, goal_x, half_w, goal_h, radius, emin, emax, sil, out):
    """Blob of a goal mouth in the mirror camera, integrated over 32 strips across the mouth.

    ``left_h``/``right_h`` are the radial extents at the counter-clockwise and clockwise
    ends (the nearer post spans more); nearer robots hide the mouth below their top edge.
    """
    _clear(out)
    sign = 1.0 if goal_x > 0 else -1.0
    if cam_x * sign >= abs(goal_x):
        return
    c, s = math.cos(heading), math.sin(heading)
    n = 33
    bs = np.empty(n)
    rb = np.empty(n)
    rt = np.empty(n)
    ref = 0.0
    for i in range(n):
        py = half_w - 2.0 * half_w * i / (n - 1)
        wx, wy = goal_x - cam_x, py - cam_y
        fwd, left = wx * c + wy * s, -wx * s + wy * c
        b = math.atan2(left, fwd)
        ref = b if i == 0 else _near(b, ref)
        bs[i] = ref
        d = math.hypot(wx, wy)
        eb, et = math.atan2(-cam_z, d), math.atan2(goal_h - cam_z, d)
        for j in range(sil.shape[0]):
            if sil[j, S_VIS] == 0.0 or sil[j, S_DIST] >= d:
                continue
            mid = 0.5 * (sil[j, S_BLO] + sil[j, S_BHI])
            shift = _near(mid, ref) - mid
            if sil[j, S_BLO] + shift <= ref <= sil[j, S_BHI] + shift:
                eb = max(eb, sil[j, S_EHI])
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
    # The counter-clockwise end (larger bearing) is the left one.
    if bs[first] >= bs[last]:
        out[LEFT_H], out[RIGHT_H] = rt[first] - rb[first], rt[last] - rb[last]
    else:
        out[LEFT_H], out[RIGHT_H] = rt[last] - rb[last], rt[first] - rb[first]
    out[SPAN] = span
    out[BEARING], out[ELEVATION] = omni_direction(out[CX], out[CY], radius, emin, emax)


@njit(cache=True)
def omni_robot_blobs(sil, out, radius, emin, emax):
    """Black blobs of the mirror camera, largest first, into ``out`` (K, 13); returns the count.

    Bodies whose image regions overlap make one region, as for the tracker: their
    bearing and elevation intervals are joined.
    """
    n = sil.shape[0]
    box = np.zeros((n, 5))  # bearing lo, hi, elevation lo, hi, area
    alive = np.zeros(n, np.bool_)
    for j in range(n):
        if sil[j, S_VIS] > 0.0:
            box[j, 0], box[j, 1], box[j, 2], box[j, 3] = (
                sil[j, S_BLO],
                sil[j, S_BHI],
                sil[j, S_ELO],
                sil[j, S_EHI],
            )
            r0 = omni_radius(box[j, 2], radius, emin, emax)
            r1 = omni_radius(box[j, 3], radius, emin, emax)
            box[j, 4] = 0.5 * (r1 * r1 - r0 * r0) * (box[j, 1] - box[j, 0])
            alive[j] = box[j, 4] >= MIN_AREA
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
                    alive[b] = False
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
        alive[best] = False
        _polar_blob(box[best, 0], box[best, 1], box[best, 2], box[best, 3], radius, emin, emax, out[k])
        if out[k, SEEN] > 0.0:
            out[k, AREA] = best_area
            k += 1
    return k


# --- every robot, one step -------------------------------------------------------------------


@njit(cache=True)
def all_blobs(cams, robots, ball_x, ball_y, ball_r, goal_half_w, goal_h, half_length, persp, omni, out):
    """The geometric tracker output of every observing robot for one step, into ``out`` (n, 6, 13).

    ``cams`` is ``(n, 6)``: lens x, y, height, robot index, mirror flag (0/1) and the x
    of the goal the robot attacks (its own goal is at minus that). ``robots`` is the
    ``(N, 6)`` body table; ``persp`` = (f, u0, v_horizon, width, height), ``omni`` =
    (radius, elevation_min, elevation_max). Slots: :data:`SLOTS`.
    """
    f, u0, vh, pw, ph = persp
    radius, emin, emax = omni
    sil = np.empty((robots.shape[0], SIL_SIZE))
    for k in range(cams.shape[0]):
        cx, cy, cz = cams[k, 0], cams[k, 1], cams[k, 2]
        j = int(cams[k, 3])
        heading = robots[j, 2]
        gx = cams[k, 5]
        o = out[k]
        if cams[k, 4] > 0.0:
            omni_silhouettes(cx, cy, cz, heading, robots, j, radius, emin, emax, sil)
            omni_ball(
                cx,
                cy,
                cz,
                heading,
                ball_x,
                ball_y,
                ball_r,
                radius,
                emin,
                emax,
                sil,
                half_length,
                o[SLOT_BALL],
            )
            omni_goal(cx, cy, cz, heading, gx, goal_half_w, goal_h, radius, emin, emax, sil, o[SLOT_TARGET])
            omni_goal(cx, cy, cz, heading, -gx, goal_half_w, goal_h, radius, emin, emax, sil, o[SLOT_OWN])
            omni_robot_blobs(sil, o[SLOT_ROBOTS:], radius, emin, emax)
        else:
            persp_silhouettes(cx, cy, cz, heading, robots, j, f, u0, vh, pw, ph, sil)
            persp_ball(
                cx, cy, cz, heading, ball_x, ball_y, ball_r, f, u0, vh, pw, ph, sil, half_length, o[SLOT_BALL]
            )
            persp_goal(cx, cy, cz, heading, gx, goal_half_w, goal_h, f, u0, vh, pw, ph, sil, o[SLOT_TARGET])
            persp_goal(cx, cy, cz, heading, -gx, goal_half_w, goal_h, f, u0, vh, pw, ph, sil, o[SLOT_OWN])
            robot_blobs(sil, o[SLOT_ROBOTS:], f, u0, vh)
