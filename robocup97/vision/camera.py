"""Robot cameras: their settings and their pixel geometry (the renderer is :mod:`robocup97.vision.renderer`).

Two cameras, both rendered from a :class:`~robocup97.world.snapshot.Snapshot` (never from
the display):

* :class:`PerspectiveCamera`, the attackers' forward-facing wide-lens SONY CCD (paper,
  section 2.1). A pinhole camera whose downward look is an *off-centre sensor*: the
  optical axis stays horizontal and the image is shifted down by ``f * tan(pitch)``.
  Such a camera (a shift lens) keeps vertical edges vertical, so every image column is
  one vertical plane through the lens, which is what makes both the renderer and the
  geometric fast path cheap. For the settings used here it frames the same field of
  view as a camera tilted down by ``pitch``.
* :class:`OmniCamera`, the goalie's omnidirectional mirror (section 2.1, ref. [10]): an
  equiangular mirror, whose image radius grows linearly with the elevation of the ray,
  from ``elevation_min`` at the centre to ``elevation_max`` at the rim. Up in the image is
  the robot's heading, left is its left.

Both are described to the renderer the same way, as *ray tables*: every pixel belongs
to one vertical plane through the lens (a horizontal *bearing* relative to the heading)
and has one *slope* (height gained per metre of horizontal travel). The renderer casts
one 2-D ray per bearing against walls, goal mouths, robots and the ball, then shades
each pixel along its slope (:func:`render_rays`), a plane at a time: the hall, wall and
carpet runs of the plane are found by bisection, and only the pixels whose slope can
meet a robot or the ball are shaded one by one (with the same arithmetic, so the images
are those of shading every pixel).

Scene conventions (see ``docs/vision.md``): the goal is drawn as its 1.5 x 0.5 m mouth,
an opaque coloured plane in the goal line, seen only from the field side (the inside of
the goal box is the goal colour in reality, and all of it lies behind the mouth); robots
are black boxes of their footprint, as tall as their camera (the camera sits on top);
the field lines are not drawn (the colour tracker ignores white); above the walls is the
hall, a neutral grey.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from robocup97.field import Colour

#: RGB of the hall above the walls (L: a neutral grey that no colour threshold accepts).
HALL_RGB: tuple[int, int, int] = (128, 128, 128)
#: RGB outside the omnidirectional mirror's disc (the camera housing).
HOUSING_RGB: tuple[int, int, int] = (128, 128, 128)

#: "Beyond anything in the hall" for distances along a ray (m).
FAR = 1e9
#: Angle (radians) by which the edges of a narrow view are widened before skipping objects beside it.
VIEW_MARGIN = 1e-3

#: Colour indices used by the renderer and the scene tables.
(
    CARPET_ID,
    WALL_ID,
    BALL_ID,
    BLUE_GOAL_ID,
    YELLOW_GOAL_ID,
    ROBOT_ID,
    HALL_ID,
    HOUSING_ID,
) = range(8)
#: Palette indexed by the colour ids above.
PALETTE: np.ndarray = np.array(
    [
        Colour.CARPET.value,
        Colour.WALL.value,
        Colour.BALL.value,
        Colour.BLUE_GOAL.value,
        Colour.YELLOW_GOAL.value,
        Colour.ROBOT.value,
        HALL_RGB,
        HOUSING_RGB,
    ],
    dtype=np.float64,
)


@dataclass(frozen=True)
class PerspectiveCamera:
    """The attacker's forward wide-lens camera (FACTS 12: wide lens, field of view L).

    ``width`` x ``height`` pixels; ``hfov_deg`` the horizontal field of view (L: the
    paper says only "wide lens", 90-120 degrees is typical); ``pitch_deg`` how far the
    image centre looks below the horizon (L: chosen so a ball touching the plate is in
    view); ``forward_offset`` how far ahead of the robot's centre the lens sits (L).
    At 96 x 72 a ball is at least two pixels wide up to about 4 m away.
    """

    width: int = 96
    height: int = 72
    hfov_deg: float = 100.0
    pitch_deg: float = 25.0
    forward_offset: float = 0.10

    def __post_init__(self) -> None:
        if self.width < 8 or self.height < 8:
            raise ValueError(
                f"PerspectiveCamera: width and height must be >= 8, got {self.width}x{self.height}"
            )
        if not 20.0 <= self.hfov_deg <= 160.0:
            raise ValueError(f"PerspectiveCamera.hfov_deg must be in [20, 160], got {self.hfov_deg!r}")
        if not -30.0 <= self.pitch_deg <= 60.0:
            raise ValueError(f"PerspectiveCamera.pitch_deg must be in [-30, 60], got {self.pitch_deg!r}")

    @property
    def focal(self) -> float:
        """Focal length in pixels."""
        return (self.width / 2.0) / math.tan(math.radians(self.hfov_deg) / 2.0)

    @property
    def centre_u(self) -> float:
        """Image column of the optical axis (continuous pixel coordinates, 0 = left edge)."""
        return self.width / 2.0

    @property
    def horizon_v(self) -> float:
        """Image row of the horizon (continuous; 0 = top edge)."""
        return self.height / 2.0 - self.focal * math.tan(math.radians(self.pitch_deg))

    @cached_property
    def rays(self) -> RayTable:
        """The per-pixel ray table of this camera."""
        f, u0, vh = self.focal, self.centre_u, self.horizon_v
        cols = np.arange(self.width) + 0.5
        rows = np.arange(self.height) + 0.5
        # Column u looks along bearing atan((u0 - u) / f) (left positive); row v at slope
        # (vh - v) * cos(bearing) / f, since v = vh - f * slope / cos(bearing).
        bearing = np.arctan((u0 - cols) / f)
        slope = (vh - rows)[:, None] * np.cos(bearing)[None, :] / f
        column = np.broadcast_to(np.arange(self.width, dtype=np.int32)[None, :], (self.height, self.width))
        return RayTable(
            bearing,
            np.ascontiguousarray(column).ravel(),
            slope.ravel(),
            self.height,
            self.width,
        )


@dataclass(frozen=True)
class OmniCamera:
    """The goalie's omnidirectional mirror camera (FACTS 13), an equiangular mirror (L).

    The image is ``size`` x ``size``; the mirror disc fills it. The centre sees
    ``elevation_min_deg`` below the horizon, the rim ``elevation_max_deg`` above it (L:
    chosen so the goalie sees a ball at its side and the far goal's crossbar).
    ``bearings`` is the angular resolution the renderer casts rays at.
    """

    size: int = 96
    elevation_min_deg: float = -60.0
    elevation_max_deg: float = 12.0
    bearings: int = 360
    forward_offset: float = 0.0

    def __post_init__(self) -> None:
        if self.size < 16:
            raise ValueError(f"OmniCamera.size must be >= 16, got {self.size!r}")
        if not -89.0 <= self.elevation_min_deg < self.elevation_max_deg <= 60.0:
            raise ValueError(
                "OmniCamera: need -89 <= elevation_min_deg < elevation_max_deg <= 60, got "
                f"{self.elevation_min_deg!r}, {self.elevation_max_deg!r}"
            )

    @property
    def radius(self) -> float:
        """Radius of the mirror disc in pixels."""
        return self.size / 2.0

    @property
    def elevation_min(self) -> float:
        return math.radians(self.elevation_min_deg)

    @property
    def elevation_max(self) -> float:
        return math.radians(self.elevation_max_deg)

    @property
    def pixels_per_radian(self) -> float:
        """Image radius gained per radian of elevation (the mirror is equiangular)."""
        return self.radius / (self.elevation_max - self.elevation_min)

    @cached_property
    def rays(self) -> RayTable:
        c, n = self.radius, self.bearings
        xs = np.arange(self.size) + 0.5
        dx = xs[None, :] - c
        dy = xs[:, None] - c
        rho = np.hypot(dx, dy)
        # Up is forward and left is left: bearing (CCW from the heading) of pixel (x, y).
        bearing = np.arctan2(-dx, -dy)
        elevation = self.elevation_min + rho / self.pixels_per_radian
        slope = np.tan(np.clip(elevation, -1.55, 1.55))
        bins = np.round(bearing / (2 * math.pi) * n).astype(np.int64) % n
        bins[rho >= c] = -1  # outside the mirror: the housing
        bin_bearing = np.arange(n) * (2 * math.pi / n)
        bin_bearing = np.where(bin_bearing > math.pi, bin_bearing - 2 * math.pi, bin_bearing)
        return RayTable(bin_bearing, bins.astype(np.int32).ravel(), slope.ravel(), self.size, self.size)


@dataclass(frozen=True, eq=False)
class RayTable:
    """Per-pixel rays of a camera: ``column[p]`` indexes ``bearing`` (-1: no ray), ``slope[p]``.

    ``bearing`` holds the relative bearing (radians, in (-pi, pi]) of each ray plane;
    ``order`` sorts it (``sorted_bearing = bearing[order]``) so the renderer can find the
    planes an object subtends by binary search.
    """

    bearing: np.ndarray
    column: np.ndarray
    slope: np.ndarray
    height: int
    width: int

    @cached_property
    def floor_t(self) -> np.ndarray:
        """Horizontal distance to the floor per metre of lens height (-1 / slope; huge if looking up)."""
        with np.errstate(divide="ignore"):
            return np.where(self.slope < 0.0, -1.0 / np.minimum(self.slope, -1e-300), FAR)

    @cached_property
    def order(self) -> np.ndarray:
        return np.argsort(self.bearing, kind="stable")

    @cached_property
    def planes(self) -> tuple[np.ndarray, ...]:
        """The pixels of every ray plane, for drawing a plane at a time.

        ``(start, slope, floor_t, row, col, housing_row, housing_col)``: entries
        ``start[k]:start[k + 1]`` of ``slope``, ``floor_t`` (as the attributes), ``row`` and
        ``col`` (image position) are the pixels of plane ``k``, by falling slope (from
        looking highest to looking lowest; ties in pixel order), laid out so the renderer
        reads them in order; ``housing_*`` are the pixels with no ray. Along a plane every
        surface test of the renderer is monotone in the slope, so a plane with only walls
        and floor in it is three runs (hall, wall, carpet), found by bisection.
        """
        col = self.column
        inside = np.flatnonzero(col >= 0)
        # Primary key the plane, then falling slope, then the pixel index.
        pixels = inside[np.lexsort((inside, -self.slope[inside], col[inside]))]
        start = np.searchsorted(col[pixels], np.arange(len(self.bearing) + 1))
        housing = np.flatnonzero(col < 0)
        return (
            start.astype(np.int64),
            np.ascontiguousarray(self.slope[pixels]),
            np.ascontiguousarray(self.floor_t[pixels]),
            (pixels // self.width).astype(np.uint32),
            (pixels % self.width).astype(np.uint32),
            (housing // self.width).astype(np.uint32),
            (housing % self.width).astype(np.uint32),
        )

    @property
    def view(self) -> tuple[bool, float, float]:
        """(narrow, lowest, highest bearing): a view narrower than half a turn lets the
        renderer skip, without any trigonometry, objects wholly beside it."""
        lo, hi = float(self.bearing.min()), float(self.bearing.max())
        return bool(hi - lo < math.pi - 4 * VIEW_MARGIN), lo, hi

    def kernel_args(self) -> tuple:
        """The table as the tuple :func:`robocup97.vision.renderer.render_stack` takes."""
        order = self.order
        return (
            self.bearing,
            order,
            np.ascontiguousarray(self.bearing[order]),
            np.cos(self.bearing),
            np.sin(self.bearing),
            *self.planes,
            *self.view,
        )


#: The default cameras (the learning engineer's training world reads these too).
ATTACKER_CAMERA = PerspectiveCamera()
GOALIE_CAMERA = OmniCamera()
