"""The colour tracker's blobs -> sightings in the robot's own frame, five robots in one call.

A ``blobs`` observation is what a robot's tracker reports each frame (see
:mod:`robocup97.vision.geometry`): one 13-field blob per slot, for the ball, the goal the
team attacks, its own goal and the three largest black (robot) regions. Turning blobs
into metres needs nothing but the camera's optics and heights a 1997 team would have
calibrated by hand:

* **Perspective (wide-lens) camera.** A blob's column gives its bearing; the ball's
  distance follows from the elevation of its centre (it rests on the carpet with its
  centre ``radius`` up), or from its angular width when the image bottom cuts it; a
  goal post's distance from its apparent height (the mouth is ``goal_height`` tall); a
  robot's from the row where it meets the carpet.
* **Omnidirectional mirror.** Bearings come straight from the mirror; the ball's
  distance from its elevation; the robot's whole pose from its two goals (see
  :func:`robocup97.kit.mirror.mirror_pose`), from which both goals' posts follow.

The conversion runs for all five robots in one compiled call (:func:`observed_points5`),
into the points rows of :mod:`robocup97.kit.sightings`, so a team's perception costs a
microsecond or two a frame.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Sequence

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.field import WORLD
from robocup97.kit.mirror import goals_from_pose, mirror_pose
from robocup97.kit.sightings import BALL_X, OWN, ROBOT_X, TARGET, put_point
from robocup97.vision.camera import OmniCamera, PerspectiveCamera
from robocup97.vision.geometry import (
    AREA,
    BEARING,
    BLOB_SIZE,
    CX,
    CY,
    ELEVATION,
    LEFT_H,
    RIGHT_H,
    SEEN,
    SLOT_BALL,
    SLOT_OWN,
    SLOT_ROBOTS,
    SLOT_TARGET,
    SPAN,
    X0,
    X1,
    Y0,
    Y1,
)

# Its kernels inline the kit's other kernels and freeze field constants.
jitcache.guard(__file__)

_NAN = math.nan
_BALL_R = WORLD.ball.radius
_GOAL_H = WORLD.field.goal_height
_GOAL_W = WORLD.field.goal_width


#: Post heights must differ by this many pixels before a wide-lens goal tells its side (L).
SIDE_MIN_PX = 0.75


#: Beyond this distance (m) a wide-lens goal is a few pixels wide and gives no pose fix (L,
#: measured: within 3 m the median fix is about 0.3 m off across the field, beyond it 1.5 m).
FIX_RANGE = 3.0


@njit(cache=True)
def _nearest_distance(u, v, half):
    """Distance from (u, v) to the goal-mouth segment u = 0, |v| <= half."""
    off = abs(v) - half
    return math.hypot(u, off) if off > 0.0 else u


@njit(cache=True)
def _goal_persp(blob, f, u0, width, offset, north_is_left, out, col):
    """A goal seen by the wide-lens camera, from the blob's column extent and height.

    The two ends of the mouth (the image columns ``x0`` and ``x1``) subtend an angle;
    every point that sees the 1.5 m mouth under that angle lies on one circle arc
    through the posts. The blob's height (its tallest column is the nearest part of the
    0.5 m mouth) gives the distance to the mouth, which picks the point on the arc; the
    taller end says on which side of the centre line it is (when the ends look equally
    tall, the goal is reported without its posts: no pose fix).
    """
    if blob[SEEN] < 0.5:
        return
    bc = blob[BEARING]
    dn = f * _GOAL_H / (max(blob[SPAN], 0.5) * math.cos(bc))
    put_point(out, col, offset + dn * math.cos(bc), dn * math.sin(bc))
    out[col + 6] = 0.0
    bl = math.atan((u0 - blob[X0]) / f)
    br = math.atan((u0 - blob[X1]) / f)
    theta = bl - br
    if blob[X0] <= 0.5 or blob[X1] >= width - 0.5 or theta < 1e-3:
        return  # cut by the image edge: the ends are not both in view
    if dn > FIX_RANGE:
        return  # too few pixels across the mouth for a usable fix
    half = 0.5 * _GOAL_W
    cu, radius = half / math.tan(theta), half / math.sin(theta)
    # Arc u = cu + R cos a, v = R sin a; a = 0 is the farthest point, the posts at a_max.
    a_max = math.acos(max(-1.0, min(1.0, -cu / radius)))
    a = 0.0
    if _nearest_distance(cu + radius, 0.0, half) > dn:
        lo, hi = 0.0, a_max
        for _ in range(24):  # 2**-24 of the arc: far below a pixel
            mid = 0.5 * (lo + hi)
            if _nearest_distance(cu + radius * math.cos(mid), radius * math.sin(mid), half) > dn:
                lo = mid
            else:
                hi = mid
        a = 0.5 * (lo + hi)
    # Nearer the end that looks taller once the lens's stretch towards the image sides is
    # taken out (apparent height ~ 1 / (distance * cos(bearing))). Ends that look alike
    # (pixel-quantised) leave the side unknown, and a fix could be mirrored: report the
    # goal without its posts rather than guess.
    near_left = blob[LEFT_H] * math.cos(bl)
    near_right = blob[RIGHT_H] * math.cos(br)
    if abs(near_left - near_right) < SIDE_MIN_PX:
        return
    side = 1.0 if near_left > near_right else -1.0
    u, v = cu + radius * math.cos(a), side * radius * math.sin(a)
    dl, dr = math.hypot(u, v - half), math.hypot(u, v + half)
    lx, ly = offset + dl * math.cos(bl), dl * math.sin(bl)
    rx, ry = offset + dr * math.cos(br), dr * math.sin(br)
    if north_is_left:
        put_point(out, col + 2, lx, ly)
        put_point(out, col + 4, rx, ry)
    else:
        put_point(out, col + 2, rx, ry)
        put_point(out, col + 4, lx, ly)
    put_point(out, col, 0.5 * (lx + rx), 0.5 * (ly + ry))
    out[col + 6] = 1.0


#: Columns of a robot's row of camera settings (:func:`camera_rows`): the blob fields'
#: scale back to pixels, then whether it looks through the mirror, its lens height, the
#: perspective camera's (f, u0, v_horizon, width, height, forward_offset), the mirror's
#: (radius, elevation_min, elevation_max), and whether its brain reads the goal it
#: attacks and its own goal (1.0 or 0.0).
C_OMNI = BLOB_SIZE


C_Z, C_PERSP, C_MIRROR, C_GOALS = C_OMNI + 1, C_OMNI + 2, C_OMNI + 8, C_OMNI + 11


CAMERA_FIELDS = C_GOALS + 2


@njit(cache=True)
def blob_points(blobs: np.ndarray, cameras: np.ndarray, mirrors: np.ndarray, out: np.ndarray) -> None:
    """Robot-frame points (metres) of every robot's blobs: ``blobs`` (n, 6, 13) -> ``out`` (n, 18).

    ``cameras[k]`` describes robot k's camera (columns :data:`C_OMNI` etc.), ``mirrors[k]``
    is its mirror's calibration (:func:`mirror_table`; unread for a wide lens). A goal its
    brain does not read is left unseen: working out a goal's mouth is most of the cost.
    Columns of ``out``: see :data:`BALL_X` etc.
    """
    out[:] = _NAN
    for k in range(blobs.shape[0]):
        cam = cameras[k]
        f, u0, vh = cam[C_PERSP], cam[C_PERSP + 1], cam[C_PERSP + 2]
        width, height, offset = cam[C_PERSP + 3], cam[C_PERSP + 4], cam[C_PERSP + 5]
        ppr = cam[C_MIRROR] / (cam[C_MIRROR + 2] - cam[C_MIRROR + 1])
        o = out[k]
        cz = cam[C_Z]
        ball = blobs[k, SLOT_BALL]
        is_omni = cam[C_OMNI] > 0.5
        wants_target, wants_own = cam[C_GOALS] > 0.5, cam[C_GOALS + 1] > 0.5
        if ball[SEEN] > 0.5:
            b, e = ball[BEARING], ball[ELEVATION]
            if (not is_omni) and ball[Y1] >= height - 0.5:
                # Cut by the image bottom: its angular width gives the distance.
                half_angle = 0.5 * (math.atan((u0 - ball[X0]) / f) - math.atan((u0 - ball[X1]) / f))
                d = _BALL_R / math.sin(max(half_angle, 1e-3))
            elif e < -1e-3:
                d = (cz - _BALL_R) / math.tan(-e)
            else:
                d = 6.0
            ox = 0.0 if is_omni else offset
            put_point(o, BALL_X, ox + d * math.cos(b), d * math.sin(b))
        # The goal routines return at once for a goal not in view; checking here as well
        # halves the cost of a frame without goals (measured: LLVM hoists some of their
        # side-effect-free trigonometry above that return).
        if is_omni:
            both_seen = not (blobs[k, SLOT_OWN, SEEN] < 0.5 or blobs[k, SLOT_TARGET, SEEN] < 0.5)
            if (wants_target or wants_own) and both_seen:
                x, y, h = mirror_pose(blobs[k, SLOT_TARGET], blobs[k, SLOT_OWN], ppr, cz, mirrors[k])
                if x == x:
                    goals_from_pose(x, y, h, o)
        else:
            if wants_target and not blobs[k, SLOT_TARGET, SEEN] < 0.5:
                _goal_persp(blobs[k, SLOT_TARGET], f, u0, width, offset, True, o, TARGET)
            if wants_own and not blobs[k, SLOT_OWN, SEEN] < 0.5:
                _goal_persp(blobs[k, SLOT_OWN], f, u0, width, offset, False, o, OWN)
        robot = blobs[k, SLOT_ROBOTS]  # the largest black region: usually the nearest robot
        if robot[SEEN] > 0.5:
            b = robot[BEARING]
            if is_omni:
                d = 0.3 / max(math.tan(-robot[ELEVATION]), 0.05)
                put_point(o, ROBOT_X, d * math.cos(b), d * math.sin(b))
            else:
                rows = robot[Y1] - vh
                d = f * cz / (rows * math.cos(b)) if rows > 0.5 else 6.0
                put_point(o, ROBOT_X, offset + d * math.cos(b), d * math.sin(b))


#: The slots :func:`blob_points` reads: ball, both goals and the largest robot region.
_READ_SLOTS = SLOT_ROBOTS + 1


@njit(cache=True)
def _unscale(flat, start, k, cameras, blobs):
    """``blobs[k]`` from robot k's normalised blobs at ``flat[start:]`` (as the blobs mode
    sends them: image coordinates divided by the image size), back in pixels.

    Only what :func:`blob_points` reads: the slots up to the largest robot region, and of
    an unseen slot (``SEEN`` < 0.5) only its ``SEEN`` field (nothing else of it is read).
    """
    fields = blobs.shape[2]
    for q in range(_READ_SLOTS):
        at = start + q * fields
        blobs[k, q, SEEN] = flat[at + SEEN] * cameras[k, SEEN]
        if not blobs[k, q, SEEN] < 0.5:
            for i in range(fields):
                blobs[k, q, i] = flat[at + i] * cameras[k, i]


@njit(cache=True)
def observed_points(
    flat: np.ndarray, cameras: np.ndarray, mirrors: np.ndarray, blobs: np.ndarray, out: np.ndarray
) -> bool:
    """:func:`blob_points` of a team's concatenated ``blobs`` observations; False (and
    nothing computed) unless ``flat`` holds exactly one observation per robot."""
    n, per = blobs.shape[0], blobs.shape[1] * blobs.shape[2]
    if flat.shape[0] != n * per:
        return False
    for k in range(n):
        _unscale(flat, k * per, k, cameras, blobs)
    blob_points(blobs, cameras, mirrors, out)
    return True


@njit(cache=True)
def observed_points5(
    o0: np.ndarray,
    o1: np.ndarray,
    o2: np.ndarray,
    o3: np.ndarray,
    o4: np.ndarray,
    cameras: np.ndarray,
    mirrors: np.ndarray,
    blobs: np.ndarray,
    out: np.ndarray,
) -> bool:
    """:func:`observed_points` of five robots' observations as they come: a team's usual
    call, without joining them into one array first (that costs more than the kernel)."""
    per = blobs.shape[1] * blobs.shape[2]
    if not (
        blobs.shape[0] == 5
        and o0.shape[0] == per
        and o1.shape[0] == per
        and o2.shape[0] == per
        and o3.shape[0] == per
        and o4.shape[0] == per
    ):
        return False
    _unscale(o0, 0, 0, cameras, blobs)
    _unscale(o1, 0, 1, cameras, blobs)
    _unscale(o2, 0, 2, cameras, blobs)
    _unscale(o3, 0, 3, cameras, blobs)
    _unscale(o4, 0, 4, cameras, blobs)
    blob_points(blobs, cameras, mirrors, out)
    return True


def camera_rows(
    omni: Sequence[bool],
    camera_height: Sequence[float],
    perspective: PerspectiveCamera,
    mirror: OmniCamera,
    goals: Sequence[Collection[int]],
) -> np.ndarray:
    """Each robot's row of camera settings (columns :data:`C_OMNI` etc.) for the kernels;
    ``goals[k]``: the goal columns (``TARGET``, ``OWN``) robot k's brain reads."""
    p = perspective
    rows = np.zeros((len(omni), CAMERA_FIELDS))
    for k, is_omni in enumerate(omni):
        # The blobs mode divides image coordinates by the image size
        # (robocup97.vision.observe): multiply them back to pixels, per robot's camera.
        w, h = (mirror.size, mirror.size) if is_omni else (p.width, p.height)
        rows[k, :BLOB_SIZE] = 1.0
        rows[k, [CX, X0, X1]] = w
        rows[k, [CY, Y0, Y1, LEFT_H, RIGHT_H]] = h
        rows[k, AREA] = w * h
        rows[k, SPAN] = max(w, h)
        rows[k, C_OMNI] = 1.0 if is_omni else 0.0
        rows[k, C_Z] = camera_height[k]
        persp = (p.focal, p.centre_u, p.horizon_v, p.width, p.height, p.forward_offset)
        rows[k, C_PERSP : C_PERSP + 6] = persp
        rows[k, C_MIRROR : C_MIRROR + 3] = (mirror.radius, mirror.elevation_min, mirror.elevation_max)
        rows[k, C_GOALS : C_GOALS + 2] = (TARGET in goals[k], OWN in goals[k])
    return rows
