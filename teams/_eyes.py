"""Eyes for scripted teams: the colour tracker's blobs -> points in the robot's own frame.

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
  :func:`_mirror_pose`), from which both goals' posts follow.

The conversion runs for all five robots in one compiled call (:func:`blob_points`) so
a team's perception costs a few microseconds a frame.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numba import njit
from robocup97_teams._skills import Eyes, GoalSighting, View

from robocup97.field import WORLD
from robocup97.vision.camera import ATTACKER_CAMERA, GOALIE_CAMERA, OmniCamera, PerspectiveCamera
from robocup97.vision.geometry import (
    AREA,
    BEARING,
    BLOB_SIZE,
    CX,
    CY,
    ELEVATION,
    LEFT_H,
    N_SLOTS,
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

#: Columns of :func:`blob_points`' output: ball, target goal (centre, north post, south
#: post, complete), own goal (same), nearest robot. NaN where not seen.
BALL_X, TARGET, OWN, ROBOT_X = 0, 2, 9, 16
POINTS = 18
_NAN = math.nan

_BALL_R = WORLD.ball.radius
_GOAL_H = WORLD.field.goal_height
_GOAL_W = WORLD.field.goal_width
_HALF_LENGTH = WORLD.field.half_length
#: Post heights must differ by this many pixels before a wide-lens goal tells its side (L).
SIDE_MIN_PX = 0.75
#: Beyond this distance (m) a wide-lens goal is a few pixels wide and gives no pose fix (L,
#: measured: within 3 m the median fix is about 0.3 m off across the field, beyond it 1.5 m).
FIX_RANGE = 3.0


@njit(cache=True)
def _post_distance_omni(span_px, ppr, cz, height):
    """Horizontal distance of a vertical post ``height`` tall whose elevation span is ``span_px``.

    atan((h - cz) / d) + atan(cz / d) = s  ->  tan(s) d^2 - h d - tan(s) (h - cz) cz = 0.
    """
    s = span_px / ppr
    if s <= 1e-6:
        return _NAN
    t = math.tan(min(s, 1.5))
    return (height + math.sqrt(height * height + 4.0 * t * t * (height - cz) * cz)) / (2.0 * t)


@njit(cache=True)
def _put(out, col, fwd, left):
    out[col] = fwd
    out[col + 1] = left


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
    _put(out, col, offset + dn * math.cos(bc), dn * math.sin(bc))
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
        _put(out, col + 2, lx, ly)
        _put(out, col + 4, rx, ry)
    else:
        _put(out, col + 2, rx, ry)
        _put(out, col + 4, lx, ly)
    _put(out, col, 0.5 * (lx + rx), 0.5 * (ly + ry))
    out[col + 6] = 1.0


@njit(cache=True)
def _mirror_pose(target, own, ppr, cz):
    """The goalie's pose (x, y, heading) in its attacking frame from its mirror's goal blobs.

    Its distance ``u`` from its goal line comes from the own goal's largest radial extent
    (the nearest strip of the mouth, a 0.5 m tall plane); its heading from the bearing of
    the far goal, whose centre is 8 m away and so small in the mirror that its blob centre
    is its centre; its position along the line from the own goal's bearing. A few fixed-
    point rounds settle the three together. Returns ``(nan, nan, nan)`` without both goals.
    """
    if own[SEEN] < 0.5 or target[SEEN] < 0.5:
        return _NAN, _NAN, _NAN
    d_near = _post_distance_omni(own[SPAN], ppr, cz, _GOAL_H)
    if not d_near > 0.0:
        return _NAN, _NAN, _NAN
    half = 0.5 * _GOAL_W
    u, y, h = d_near, 0.0, 0.0
    for _ in range(4):
        h = math.atan2(-y, 2.0 * _HALF_LENGTH - u) - target[BEARING]
        phi = h + own[BEARING]
        c = math.cos(phi)
        # Direction to the own goal: (-u, -y) ~ (cos phi, sin phi), so y = u tan(phi);
        # it must point backwards (cos phi < 0).
        y = u * math.sin(phi) / c if c < -1e-3 else y
        off = abs(y) - half
        u = math.sqrt(max(d_near * d_near - off * off, 0.0)) if off > 0.0 else d_near
    return -_HALF_LENGTH + u, y, math.atan2(math.sin(h), math.cos(h))


@njit(cache=True)
def _to_robot(x, y, h, wx, wy):
    c, s = math.cos(h), math.sin(h)
    dx, dy = wx - x, wy - y
    return c * dx + s * dy, -s * dx + c * dy


@njit(cache=True)
def _goals_from_pose(x, y, h, out):
    """Both goals' centres and posts in the robot frame of a robot at pose (x, y, h)."""
    half = 0.5 * _GOAL_W
    for col, gx in ((TARGET, _HALF_LENGTH), (OWN, -_HALF_LENGTH)):
        fx, fy = _to_robot(x, y, h, gx, 0.0)
        _put(out, col, fx, fy)
        fx, fy = _to_robot(x, y, h, gx, half)
        _put(out, col + 2, fx, fy)
        fx, fy = _to_robot(x, y, h, gx, -half)
        _put(out, col + 4, fx, fy)
        out[col + 6] = 1.0


@njit(cache=True)
def blob_points(blobs, omni, cam_z, persp, omni_cam, out):
    """Robot-frame points (metres) of every robot's blobs: ``blobs`` (n, 6, 13) -> ``out`` (n, 18).

    ``omni[k]`` says robot k looks through the mirror; ``cam_z[k]`` is its lens height.
    ``persp`` = (f, u0, v_horizon, width, height, forward_offset); ``omni_cam`` =
    (radius, elevation_min, elevation_max). Columns: see :data:`BALL_X` etc.
    """
    f, u0, vh, width, height, offset = persp[0], persp[1], persp[2], persp[3], persp[4], persp[5]
    radius, emin, emax = omni_cam[0], omni_cam[1], omni_cam[2]
    ppr = radius / (emax - emin)
    out[:] = _NAN
    for k in range(blobs.shape[0]):
        o = out[k]
        cz = cam_z[k]
        ball = blobs[k, SLOT_BALL]
        is_omni = omni[k]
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
            _put(o, BALL_X, ox + d * math.cos(b), d * math.sin(b))
        if is_omni:
            x, y, h = _mirror_pose(blobs[k, SLOT_TARGET], blobs[k, SLOT_OWN], ppr, cz)
            if x == x:
                _goals_from_pose(x, y, h, o)
        else:
            _goal_persp(blobs[k, SLOT_TARGET], f, u0, width, offset, True, o, TARGET)
            _goal_persp(blobs[k, SLOT_OWN], f, u0, width, offset, False, o, OWN)
        robot = blobs[k, SLOT_ROBOTS]  # the largest black region: usually the nearest robot
        if robot[SEEN] > 0.5:
            b = robot[BEARING]
            if is_omni:
                d = 0.3 / max(math.tan(-robot[ELEVATION]), 0.05)
                _put(o, ROBOT_X, d * math.cos(b), d * math.sin(b))
            else:
                rows = robot[Y1] - vh
                d = f * cz / (rows * math.cos(b)) if rows > 0.5 else 6.0
                _put(o, ROBOT_X, offset + d * math.cos(b), d * math.sin(b))


@njit(cache=True)
def observed_points(flat, scale, blobs, omni, cam_z, persp, omni_cam, out):
    """:func:`blob_points` of a team's concatenated ``blobs`` observations (normalised as the
    blobs mode sends them): ``blobs[k] = flat[k] * scale[k]`` back to pixels, then points."""
    n, fields = blobs.shape[0], blobs.shape[2]
    per = blobs.shape[1] * fields
    for k in range(n):
        for q in range(blobs.shape[1]):
            for i in range(fields):
                blobs[k, q, i] = flat[k * per + q * fields + i] * scale[k, i]
    blob_points(blobs, omni, cam_z, persp, omni_cam, out)


def _goal(row: list[float], col: int) -> GoalSighting | None:
    x = row[col]
    if x != x:  # NaN: not seen
        return None
    complete = row[col + 6] == 1.0
    return GoalSighting(
        (x, row[col + 1]),
        (row[col + 2], row[col + 3]) if complete else None,
        (row[col + 4], row[col + 5]) if complete else None,
    )


class BlobEyes(Eyes):
    """Views of a whole team from its robots' ``blobs`` observations, in one compiled call.

    ``omni[k]`` / ``camera_height[k]`` describe robot k's camera. The cameras are the
    vision room's defaults (:data:`robocup97.vision.camera.ATTACKER_CAMERA`,
    :data:`~robocup97.vision.camera.GOALIE_CAMERA`).
    """

    def __init__(
        self,
        omni: Sequence[bool],
        camera_height: Sequence[float],
        perspective: PerspectiveCamera = ATTACKER_CAMERA,
        mirror: OmniCamera = GOALIE_CAMERA,
    ) -> None:
        self.omni = np.array(omni, dtype=np.bool_)
        self.cam_z = np.array(camera_height, dtype=np.float64)
        p = perspective
        self.persp = np.array([p.focal, p.centre_u, p.horizon_v, p.width, p.height, p.forward_offset])
        self.mirror = np.array([mirror.radius, mirror.elevation_min, mirror.elevation_max])
        self._blobs = np.zeros((len(self.omni), N_SLOTS, BLOB_SIZE))
        self._out = np.zeros((len(self.omni), POINTS))
        # The blobs mode divides image coordinates by the image size (robocup97.vision.observe):
        # multiply them back to pixels, per robot's camera.
        scale = np.ones((len(self.omni), BLOB_SIZE))
        for k, is_omni in enumerate(self.omni):
            w, h = (mirror.size, mirror.size) if is_omni else (p.width, p.height)
            scale[k, [CX, X0, X1]] = w
            scale[k, [CY, Y0, Y1, LEFT_H, RIGHT_H]] = h
            scale[k, AREA] = w * h
            scale[k, SPAN] = max(w, h)
        self._scale = scale
        # Compile (or load from numba's cache) now, not inside the first timed act().
        flat = np.zeros(len(self.omni) * N_SLOTS * BLOB_SIZE, dtype=np.float32)
        observed_points(flat, scale, self._blobs, self.omni, self.cam_z, self.persp, self.mirror, self._out)

    def see_all(self, observations: Sequence[np.ndarray]) -> list[View]:
        flat = np.concatenate(observations)
        if flat.shape != (len(self.omni) * N_SLOTS * BLOB_SIZE,):
            raise ValueError(
                f"BlobEyes: expected {len(self.omni)} blobs observations of {N_SLOTS * BLOB_SIZE} floats"
            )
        observed_points(
            flat, self._scale, self._blobs, self.omni, self.cam_z, self.persp, self.mirror, self._out
        )
        return [
            View(
                (row[0], row[1]) if row[0] == row[0] else None,
                _goal(row, TARGET),
                _goal(row, OWN),
                (row[ROBOT_X], row[ROBOT_X + 1]) if row[ROBOT_X] == row[ROBOT_X] else None,
            )
            for row in self._out.tolist()
        ]
