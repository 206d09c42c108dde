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

The conversion runs for all five robots in one compiled call (:func:`observed_points5`),
into the points rows of :mod:`robocup97_teams._skills`, so a team's perception costs a
microsecond or two a frame.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Collection, Sequence

import numpy as np
from numba import njit
from robocup97_teams._skills import BALL_X, OWN, POINTS, ROBOT_X, TARGET, Eyes, guard_jit_cache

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

_NAN = math.nan

guard_jit_cache(__file__)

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


#: The hand calibration of a mirror's own-goal bearing (:func:`mirror_table`): the goalie
#: stood at distances ``MIRROR_U`` (m) from its goal line and positions ``MIRROR_Y`` (m)
#: along it (L: the grid a team would have measured in an afternoon).
MIRROR_U = np.arange(0.10, 1.61, 0.10)
MIRROR_Y = np.arange(-1.40, 1.401, 0.10)


def mirror_table(mirror: OmniCamera, camera_height: float) -> np.ndarray:
    """Where a mirror sees its own goal's blob centre from known spots: ``table[i, j]`` is the
    field-frame bearing (rad) of the blob centre seen from ``MIRROR_U[i]`` m in front of the
    goal line at ``MIRROR_Y[j]`` along it.

    The blob centre is not the goal's centre: the nearer half of the mouth looks larger in
    the mirror, so the centre leans towards the nearer post (measured: read as the goal's
    centre, it put a goalie 0.3 m from a post 0.1 m from the middle). A 1997 team would
    stand its goalie on a grid of marked spots and write the bearings down; here the same
    camera model the match uses does it, once per mirror and camera height.
    """
    from robocup97.field import GOALIE, Side
    from robocup97.vision.sight import Sight
    from robocup97.world.snapshot import Snapshot

    spec = dataclasses.replace(GOALIE, camera_height=camera_height)
    sight = Sight((spec,), [0], WORLD, "clean", "geometric", mirror=mirror)
    sight.reset(np.random.default_rng(0))
    heading = -math.pi / 2.0
    table = np.full((len(MIRROR_U), len(MIRROR_Y)), np.nan)
    for i, u in enumerate(MIRROR_U.tolist()):
        for j, y in enumerate(MIRROR_Y.tolist()):
            robots = np.array([[-_HALF_LENGTH + u, y, heading, 0.0, 0.0, 0.0]])
            snap = Snapshot(0, 0.0, np.array([_HALF_LENGTH - 1.0, 0.0, 0.0, 0.0]), robots,
                            np.zeros(1, np.int64), (spec,), (Side.YELLOW, Side.BLUE), 0.0, WORLD)  # fmt: skip
            sight.step(snap)
            blob = sight.blobs[0, SLOT_OWN]
            if blob[SEEN] > 0.5:
                table[i, j] = math.atan2(math.sin(blob[BEARING] + heading), math.cos(blob[BEARING] + heading))
    return table


@njit(cache=True)
def _along_line(u, phi, table):
    """Position along the goal line of a mirror ``u`` m in front of it that sees its own goal's
    blob centre at field bearing ``phi``, from its calibration ``table`` (NaN outside it)."""
    nu, ny = table.shape
    du = MIRROR_U[1] - MIRROR_U[0]
    fu = min(max((u - MIRROR_U[0]) / du, 0.0), nu - 1.0)
    i = min(int(fu), nu - 2)
    w = fu - i
    # The bearing seen along the line at this distance; it falls as the position rises
    # (the goal swings from behind-left to behind-right), so the crossing is unique.
    # Interpolating two bearings either side of +-pi needs them unwrapped: work with each
    # one's difference from phi, wrapped to [-pi, pi).
    prev_y, prev_d = math.nan, math.nan
    for j in range(ny):
        d = (1.0 - w) * _wrapped(table[i, j] - phi) + w * _wrapped(table[i + 1, j] - phi)
        if prev_d == prev_d and d == d and prev_d * d <= 0.0 and abs(prev_d - d) < 1.0:
            t = prev_d / (prev_d - d) if prev_d != d else 0.0
            return prev_y + t * (MIRROR_Y[j] - prev_y)
        prev_y, prev_d = MIRROR_Y[j], d
    return math.nan


@njit(cache=True)
def _wrapped(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True)
def _mirror_pose(target, own, ppr, cz, table):
    """The goalie's pose (x, y, heading) in its attacking frame from its mirror's goal blobs.

    Its distance ``u`` from its goal line comes from the own goal's largest radial extent
    (the nearest strip of the mouth, a 0.5 m tall plane); its heading from the bearing of
    the far goal, whose centre is 8 m away and so small in the mirror that its blob centre
    is its centre; its position along the line from the own goal's bearing, read off the
    mirror's calibration ``table`` (:func:`mirror_table`). A few fixed-point rounds settle
    the three together. Returns ``(nan, nan, nan)`` without both goals, or off the table.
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
        y = _along_line(u, h + own[BEARING], table)
        if y != y:
            return _NAN, _NAN, _NAN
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


#: Columns of a robot's row of camera settings (:func:`camera_rows`): the blob fields'
#: scale back to pixels, then whether it looks through the mirror, its lens height, the
#: perspective camera's (f, u0, v_horizon, width, height, forward_offset), the mirror's
#: (radius, elevation_min, elevation_max), and whether its brain reads the goal it
#: attacks and its own goal (1.0 or 0.0).
C_OMNI = BLOB_SIZE
C_Z, C_PERSP, C_MIRROR, C_GOALS = C_OMNI + 1, C_OMNI + 2, C_OMNI + 8, C_OMNI + 11
CAMERA_FIELDS = C_GOALS + 2


@njit(cache=True)
def blob_points(blobs, cameras, mirrors, out):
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
            _put(o, BALL_X, ox + d * math.cos(b), d * math.sin(b))
        # The goal routines return at once for a goal not in view; checking here as well
        # halves the cost of a frame without goals (measured: LLVM hoists some of their
        # side-effect-free trigonometry above that return).
        if is_omni:
            both_seen = not (blobs[k, SLOT_OWN, SEEN] < 0.5 or blobs[k, SLOT_TARGET, SEEN] < 0.5)
            if (wants_target or wants_own) and both_seen:
                x, y, h = _mirror_pose(blobs[k, SLOT_TARGET], blobs[k, SLOT_OWN], ppr, cz, mirrors[k])
                if x == x:
                    _goals_from_pose(x, y, h, o)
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
                _put(o, ROBOT_X, d * math.cos(b), d * math.sin(b))
            else:
                rows = robot[Y1] - vh
                d = f * cz / (rows * math.cos(b)) if rows > 0.5 else 6.0
                _put(o, ROBOT_X, offset + d * math.cos(b), d * math.sin(b))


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
def observed_points(flat, cameras, mirrors, blobs, out):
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
def observed_points5(o0, o1, o2, o3, o4, cameras, mirrors, blobs, out):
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


@functools.lru_cache(maxsize=8)
def _mirror_table(mirror: OmniCamera, camera_height: float) -> np.ndarray:
    """:func:`mirror_table`, made once per process for each mirror and height (read-only)."""
    table = mirror_table(mirror, camera_height)
    table.flags.writeable = False
    return table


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


class BlobEyes(Eyes):
    """Points (and views) of a whole team from its robots' ``blobs`` observations, in one compiled call.

    ``omni[k]`` / ``camera_height[k]`` describe robot k's camera. The cameras are the
    vision room's defaults (:data:`robocup97.vision.camera.ATTACKER_CAMERA`,
    :data:`~robocup97.vision.camera.GOALIE_CAMERA`). ``goals[k]``: the goals robot k's
    brain reads (columns ``TARGET``/``OWN`` of its points row; default both), the others
    are reported unseen.
    """

    def __init__(
        self,
        omni: Sequence[bool],
        camera_height: Sequence[float],
        perspective: PerspectiveCamera = ATTACKER_CAMERA,
        mirror: OmniCamera = GOALIE_CAMERA,
        goals: Sequence[Collection[int]] | None = None,
    ) -> None:
        self.omni = np.array(omni, dtype=np.bool_)
        self.cam_z = np.array(camera_height, dtype=np.float64)
        goals = [(TARGET, OWN)] * len(self.omni) if goals is None else goals
        self._cameras = camera_rows(self.omni, self.cam_z, perspective, mirror, goals)
        blank_table = np.full((len(MIRROR_U), len(MIRROR_Y)), np.nan)
        self._mirrors = np.stack(
            [
                _mirror_table(mirror, float(z)) if o and len(g) else blank_table
                for o, z, g in zip(self.omni, self.cam_z, goals)
            ]
            or [blank_table]
        )
        self._blobs = np.zeros((len(self.omni), N_SLOTS, BLOB_SIZE))
        self._out = np.zeros((len(self.omni), POINTS))
        self._five = len(self.omni) == 5
        # Compile (or load from numba's cache) now, not inside the first timed act().
        blank = np.zeros(N_SLOTS * BLOB_SIZE, dtype=np.float32)
        self.points([np.zeros(len(self.omni) * N_SLOTS * BLOB_SIZE, dtype=np.float32)])
        if len(self.omni) == 5:
            self.points([blank] * 5)

    def points(self, observations: Sequence[np.ndarray]) -> np.ndarray:
        """The robots' points rows (see :data:`robocup97_teams._skills.BALL_X`), in one
        compiled call; the array is the eyes' own, rewritten by the next call."""
        if self._five and len(observations) == 5:
            ok = observed_points5(*observations, self._cameras, self._mirrors, self._blobs, self._out)
        else:
            flat = observations[0] if len(observations) == 1 else np.concatenate(observations)
            ok = observed_points(flat, self._cameras, self._mirrors, self._blobs, self._out)
        if not ok:
            raise ValueError(
                f"BlobEyes: expected {len(self.omni)} blobs observations of {N_SLOTS * BLOB_SIZE} floats"
            )
        return self._out
