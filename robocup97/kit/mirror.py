"""The omnidirectional mirror's hand calibration, and a goalie's whole pose from both goals.

A goalie's mirror sees all round, so both goals are in view together: their blobs give
its distance from its goal line, its heading and, read off a calibration table, its
position along the line (:func:`mirror_pose`). Closer to its goal line than
:func:`ranged_from` the mirror cannot range the goal at all. The shipped goalies'
calibration tables are written down (:data:`TABLES`), as a 1997 team's were: building a
team then runs no camera pass, so it compiles no vision kernel (the first run compiles
the teams' kernels and vision's apart, :mod:`robocup97.tournament.warmup`).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Iterable
from pathlib import Path

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.field import GOALIE, WORLD, Side
from robocup97.kit.geometry import Pose
from robocup97.kit.sightings import OWN, TARGET, put_point
from robocup97.vision.camera import OmniCamera
from robocup97.vision.geometry import BEARING, SEEN, SLOT_OWN, SPAN
from robocup97.vision.sight import Sight
from robocup97.world.snapshot import Snapshot

# Its kernels inline the kit's other kernels and freeze field constants.
jitcache.guard(__file__)

_NAN = math.nan
_GOAL_H = WORLD.field.goal_height
_GOAL_W = WORLD.field.goal_width
_HALF_LENGTH = WORLD.field.half_length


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


def ranged_from(mirror: OmniCamera, camera_height: float) -> float:
    """The nearest distance (m) from its goal line at which a mirror ``camera_height`` up still
    ranges its own goal: both ends of the mouth's nearest strip (the carpet and the crossbar,
    ``goal_height`` up) lie inside the mirror's elevation range.

    Nearer, the crossbar is above the mirror's rim or the foot below its centre, the span
    the distance is read from is clipped, and :func:`mirror_pose` reads about this distance
    however deep the goalie stands (the build machine's mirror: 0.26 m, and 0.252 m read
    from anywhere between the goal line and 0.23 m).
    """
    return max(_in_view_from(_GOAL_H - camera_height, mirror), _in_view_from(-camera_height, mirror))


def _in_view_from(rise: float, mirror: OmniCamera) -> float:
    """The nearest horizontal distance at which a point ``rise`` m above the mirror is in view."""
    if rise == 0.0:
        return 0.0
    limit = mirror.elevation_max if rise > 0.0 else mirror.elevation_min
    # Its elevation atan(rise / d) falls towards 0 with d: in view from where it reaches the limit.
    return rise / math.tan(limit) if (limit > 0.0) == (rise > 0.0) else math.inf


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
    camera model the match uses does it, once per mirror and camera height. With it the
    goalie's position along the line is off by 0.007 m in median over 150 random poses
    (``tests/teams/test_eyes.py``, which allows 0.1 m), against 0.23 m read as the centre.
    """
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


#: The calibration tables written down (:func:`write_tables`): one per mirror and camera
#: height of a shipped goalie, keyed as :func:`_table_key` says.
TABLES = Path(__file__).resolve().parents[1] / "data" / "mirror_tables.npz"


def _table_key(mirror: OmniCamera, camera_height: float) -> str:
    return f"{mirror!r} at {float(camera_height)!r} m"


@functools.lru_cache(maxsize=1)
def _written_tables() -> dict[str, np.ndarray]:
    if not TABLES.is_file():
        return {}
    with np.load(TABLES) as data:
        return dict(zip(data["keys"].tolist(), data["tables"], strict=True))


def write_tables(cameras: Iterable[tuple[OmniCamera, float]], path: Path = TABLES) -> None:
    """Measure :func:`mirror_table` for each ``(mirror, camera height)`` and write them
    down in ``path`` (the shipped goalies': ``tests/kit/test_mirror.py`` says how)."""
    pairs = list(dict.fromkeys((mirror, float(z)) for mirror, z in cameras))
    keys = np.array([_table_key(m, z) for m, z in pairs])
    np.savez(path, keys=keys, tables=np.stack([mirror_table(m, z) for m, z in pairs]))


@functools.lru_cache(maxsize=8)
def calibrated_mirror(mirror: OmniCamera, camera_height: float) -> np.ndarray:
    """:func:`mirror_table`, read from :data:`TABLES` when it is written down there, else
    measured; once per process for each mirror and height (read-only)."""
    written = _written_tables().get(_table_key(mirror, camera_height))
    table = (
        written.copy() if written is not None and written.shape == (len(MIRROR_U), len(MIRROR_Y)) else None
    )
    if table is None:
        table = mirror_table(mirror, camera_height)
    table.flags.writeable = False
    return table


@njit(cache=True)
def along_line(u: float, phi: float, table: np.ndarray) -> float:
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
def mirror_pose(target: np.ndarray, own: np.ndarray, ppr: float, cz: float, table: np.ndarray) -> Pose:
    """The goalie's pose (x, y, heading) in its attacking frame from its mirror's goal blobs.

    Its distance ``u`` from its goal line comes from the own goal's largest radial extent
    (the nearest strip of the mouth, a 0.5 m tall plane); its heading from the bearing of
    the far goal, whose centre is 8 m away and so small in the mirror that its blob centre
    is its centre; its position along the line from the own goal's bearing, read off the
    mirror's calibration ``table`` (:func:`mirror_table`). A few fixed-point rounds settle
    the three together. Nearer its goal line than :func:`ranged_from` the span is clipped and
    ``u`` reads that distance. Returns ``(nan, nan, nan)`` without both goals, or off the table.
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
        y = along_line(u, h + own[BEARING], table)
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
def goals_from_pose(x: float, y: float, h: float, out: np.ndarray) -> None:
    """Both goals' centres and posts in the robot frame of a robot at pose (x, y, h)."""
    half = 0.5 * _GOAL_W
    for col, gx in ((TARGET, _HALF_LENGTH), (OWN, -_HALF_LENGTH)):
        fx, fy = _to_robot(x, y, h, gx, 0.0)
        put_point(out, col, fx, fy)
        fx, fy = _to_robot(x, y, h, gx, half)
        put_point(out, col + 2, fx, fy)
        fx, fy = _to_robot(x, y, h, gx, -half)
        put_point(out, col + 4, fx, fy)
        out[col + 6] = 1.0
