"""One step of sight for a group of robots: camera -> link noise -> tracker blobs -> states.

:class:`Sight` owns everything per robot that vision keeps between frames: the video
link's state, the last delivered frame (for repeats and for ``render()`` insets) and the
lost-left/right memory of the states. It runs one of two paths, with the same noise:

* ``"geometric"``: the blobs are computed analytically (:func:`geometry.all_blobs`);
* ``"pixels"``: every camera is rendered (:func:`renderer.render_stack`), corrupted, and
  tracked by the OpenCV colour tracker (:class:`tracker.ColourTracker`).

All robots of the group are handled in one pass per step: on the geometric path one
compiled call places the cameras, computes the blobs, applies lighting and the links'
noise and updates the states. Attackers carry the wide-lens perspective camera,
goalies the omnidirectional mirror.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.field import Colour, Role, Side, VisionLink, World
from robocup97.vision import geometry as g
from robocup97.vision import noise as nz
from robocup97.vision import states as st
from robocup97.vision.camera import ATTACKER_CAMERA, GOALIE_CAMERA, PALETTE, OmniCamera, PerspectiveCamera
from robocup97.vision.renderer import Scene, lighting_gain, render_stack, robot_table
from robocup97.vision.tracker import BALL_CLASS, BLUE_CLASS, YELLOW_CLASS, ColourTracker
from robocup97.world.snapshot import HEADING, Snapshot, X, Y

# The geometric frame inlines the kernels of geometry, states and noise.
jitcache.guard(__file__)

VISION_PATHS: tuple[str, ...] = ("geometric", "pixels")
#: Brightness steps at which the fast path decides whether the lit ball is still red.
_GAIN_STEPS = 1024
#: Numbers in a robot's state row (the compiled frame unpacks the states by it).
_STATE_COUNT = len(st.STATE_FIELDS)


class Sight:
    """Vision of robots ``robots`` (world indices) of a match; see the module docstring."""

    def __init__(
        self,
        specs: Sequence,
        robots: Sequence[int],
        world: World,
        noise: str | nz.NoiseProfile = "clean",
        path: str = "geometric",
        perspective: PerspectiveCamera = ATTACKER_CAMERA,
        mirror: OmniCamera = GOALIE_CAMERA,
        tracking_only: bool = False,
        states_only: Sequence[int] = (),
    ) -> None:
        if path not in VISION_PATHS:
            raise ValueError(f"vision_path must be one of {', '.join(VISION_PATHS)}, got {path!r}")
        self.path = path
        #: The frames are only tracked (``state``/``blobs`` modes): the pixel path may skip
        #: lighting the carpet and walls, which never changes a blob (see :meth:`render`).
        self.tracking_only = tracking_only
        #: Robots (world indices) whose blobs only the states read (``state`` mode): the
        #: geometric path leaves their own-goal slot empty, which no state reads.
        self.states_only = frozenset(int(r) for r in states_only)
        self.specs = tuple(specs)
        self.robots = np.array(robots, dtype=np.int64)
        self.world = world
        self.profile = nz.profile(noise)
        self.perspective, self.mirror = perspective, mirror
        self.tracker = ColourTracker(perspective=perspective, mirror=mirror)
        mine = [self.specs[i] for i in self.robots]
        self.omni = np.array([s.role is Role.GOALIE for s in mine], dtype=np.bool_)
        self.remote = np.array([s.vision is VisionLink.REMOTE for s in mine], dtype=np.bool_)
        self._offset = np.array(
            [mirror.forward_offset if o else perspective.forward_offset for o in self.omni]
        )
        self._height = np.array([s.camera_height for s in mine])
        self._table = robot_table(np.zeros((len(self.specs), 6)), self.specs)
        n = len(self.robots)
        # Stack layout: one band per robot, a separator row after each.
        self.rows = np.array([mirror.size if o else perspective.height for o in self.omni], dtype=np.int64)
        self.cols = np.array([mirror.size if o else perspective.width for o in self.omni], dtype=np.int64)
        self.row0 = np.concatenate([[0], np.cumsum(self.rows + 1)[:-1]]).astype(np.int64)
        width = int(self.cols.max()) if n else 1
        height = int((self.rows + 1).sum()) if n else 1
        self.stack = np.zeros((height, width, 3), np.uint8)
        self.prev_stack = np.zeros_like(self.stack)
        self._snow = np.zeros((height, width))
        self._p_tab = perspective.rays.kernel_args()
        self._o_tab = mirror.rays.kernel_args()
        self._o_rays = g.mirror_rays(mirror)
        self._scene = Scene.of(world).kernel_args()
        self._scales = (perspective.focal, mirror.pixels_per_radian)  # focal is computed (tan)
        self.blobs = np.zeros((n, g.N_SLOTS, g.BLOB_SIZE))
        self.prev_blobs = np.zeros_like(self.blobs)
        self.states = np.zeros((n, _STATE_COUNT), np.int64)
        self.memory = np.tile(np.array(st.FRESH_MEMORY, np.int64), (n, 1))
        self._cams = np.zeros((n, 7))
        self._cams[:, 6] = [int(r) not in self.states_only for r in self.robots]
        self._cams[:, 3] = self.robots
        self._cams[:, 4] = self.omni
        self._cams[:, 2] = self._height
        self._target_cls = np.zeros(n, np.int64)
        self._own_cls = np.zeros(n, np.int64)
        #: Whether each robot's target and own goal pass the thresholds under the lights.
        self._goals_lit = np.ones((n, 2), np.bool_)
        depth = self.profile.lighting.depth
        field = world.field
        link = self.profile.link
        # The scalars of the compiled geometric frame, in one array (one argument is
        # cheaper to hand over than tuples; see _geometric_frame).
        self._consts = np.array([
            world.ball.radius, field.goal_width / 2.0, field.goal_height, field.half_length, field.half_width,
            depth, link.snow_density, link.p_bad, link.p_good, perspective.focal, mirror.pixels_per_radian,
            perspective.focal, perspective.centre_u, perspective.horizon_v, float(perspective.width),
            float(perspective.height), mirror.radius, mirror.elevation_min, mirror.elevation_max,
            *st.mirror_refine(mirror.pixels_per_radian),
        ])  # fmt: skip
        self.kinds = np.zeros(n, np.int64)
        # Lighting on the fast path: a goal (fixed in place) and the ball (wherever it is)
        # are seen only if their lit colour still passes the tracker's thresholds.
        goal_gain = lighting_gain(field.half_length, 0.0, depth, field.half_length, field.half_width)
        self._goal_visible = {
            Side.BLUE: self.tracker.classify_rgb(np.array(Colour.BLUE_GOAL.value) * goal_gain) == BLUE_CLASS,
            Side.YELLOW: self.tracker.classify_rgb(np.array(Colour.YELLOW_GOAL.value) * goal_gain)
            == YELLOW_CLASS,
        }
        # Whether the lit ball passes the thresholds, per step of brightness (the renderer
        # lights the whole ball by the gain at its centre, so the tracker sees one colour).
        ball_rgb = np.array(Colour.BALL.value)
        self._ball_visible = np.array([
            self.tracker.classify_rgb(ball_rgb * (i / _GAIN_STEPS)) == BALL_CLASS
            for i in range(_GAIN_STEPS + 1)
        ])  # fmt: skip
        self._attacks: tuple[Side, Side] | None = None
        self._target_sides: list[Side] = []
        self.link: nz.LinkChannel | None = None
        self._snow_rng: np.random.Generator | None = None
        self.snapshot: Snapshot | None = None
        self._pack_frame()

    def _pack_frame(self) -> None:
        """Move the compiled frame's arrays into one buffer per dtype, in the order
        :func:`_geometric_frame` unpacks them; the attributes (and the link's state) become
        views of the buffers."""
        bearing, cos_b, sin_b, pix_bearing, pix_rho, start, slope, pixel = self._o_rays
        n, link = len(self.robots), self.link
        if link is not None:
            bad, corrupted, cuts = link.bad, link.corrupted_frames, link.cuts
        else:  # the link's state comes with the first reset
            bad, corrupted, cuts = np.zeros(n), np.zeros(n), np.zeros(3)
        head = [n, self.memory.shape[1], len(self._consts), len(bearing), len(pix_bearing), len(slope)]
        self._ints, views = _pack(
            [head, self.robots, self.kinds, corrupted, self.memory, self.states, start, pixel], np.int64
        )
        self.robots, self.kinds, self._corrupted, self.memory, self.states = views[1:6]
        floats = [self._consts, self._offset, self._table, self._cams, self.blobs, self.prev_blobs, cuts]
        self._floats, views = _pack([*floats, bearing, cos_b, sin_b, pix_bearing, pix_rho, slope], np.float64)
        self._consts, self._offset, self._table, self._cams = views[:4]
        self.blobs, self.prev_blobs, self._cuts = views[4:7]
        flags = [self.omni, self.remote, bad, self._goals_lit, self._ball_visible]
        self._flags, views = _pack(flags, np.bool_)
        self.omni, self.remote, self._bad, self._goals_lit, self._ball_visible = views
        if link is not None:
            link.bad, link.corrupted_frames, link.remote = self._bad, self._corrupted, self.remote

    def __setstate__(self, state: dict[str, Any]) -> None:
        # A copy (pickle, deepcopy) copies each view apart from its buffer: the copy's
        # values go into new buffers of its own.
        self.__dict__.update(state)
        self._pack_frame()

    @property
    def scales(self) -> tuple[float, float]:
        """Pixels per radian of the perspective and mirror cameras (for :func:`states.blob_size`)."""
        return self._scales

    def reset(self, rng: np.random.Generator) -> None:
        """Forget every frame and memory; the link and snow draw from children of ``rng``."""
        link_seq, snow_seq = np.random.SeedSequence(int(rng.integers(2**63))).spawn(2)
        # The links keep their state in the frame's buffers (see _pack_frame).
        self.link = nz.LinkChannel(
            self.profile.link,
            self.remote,
            np.random.default_rng(link_seq),
            store=(self._bad, self._corrupted),
        )
        self._cuts[:] = self.link.cuts
        self._snow_rng = np.random.default_rng(snow_seq)
        self.memory[:] = np.array(st.FRESH_MEMORY, np.int64)
        self.kinds[:] = 0
        self.blobs[:] = 0.0
        self.prev_blobs[:] = 0.0
        self.stack[:] = 0
        self.prev_stack[:] = 0
        self.snapshot = None
        self._attacks = None

    @property
    def corrupted_frames(self) -> np.ndarray:
        """Frames corrupted so far per robot (since the last reset)."""
        return (
            self.link.corrupted_frames.copy()
            if self.link is not None
            else np.zeros(len(self.robots), np.int64)
        )

    def step(self, snapshot: Snapshot) -> None:
        """See one frame: updates :attr:`blobs`, :attr:`states`, :attr:`kinds` (and :attr:`stack`)."""
        if self.link is None:
            raise RuntimeError("Sight.step called before reset(rng)")
        self.snapshot = snapshot
        if self.path == "pixels":
            self._prepare(snapshot)
            self.kinds[:] = self.link.step()
            self._see_pixels(snapshot)
            st.all_substates(self.blobs, self.omni, *self.scales, self.memory, self.states)
            self.prev_blobs[:] = self.blobs
        else:
            self._see_geometric(snapshot)

    # --- the stages ------------------------------------------------------------------------

    def _prepare(self, snapshot: Snapshot) -> None:
        _place_cameras(snapshot.robots, self.robots, self._offset, self._table, self._cams)
        self._aim(snapshot)

    def _aim(self, snapshot: Snapshot) -> None:
        """Which goal each robot attacks (changes only at kick-off and half-time)."""
        if snapshot.attacks == self._attacks:
            return
        self._attacks = snapshot.attacks
        sides = [snapshot.target_goal(int(robot)) for robot in self.robots]
        self._target_sides = sides
        self._cams[:, 5] = [side.sign * self.world.field.half_length for side in sides]
        self._target_cls[:] = [BLUE_CLASS if side is Side.BLUE else YELLOW_CLASS for side in sides]
        self._own_cls[:] = [YELLOW_CLASS if side is Side.BLUE else BLUE_CLASS for side in sides]
        self._goals_lit[:] = [(self._goal_visible[side], self._goal_visible[side.other]) for side in sides]

    def _see_geometric(self, snapshot: Snapshot) -> None:
        self._aim(snapshot)
        _geometric_frame(
            snapshot.robots, snapshot.ball, self.link.next_uniforms(), self._floats, self._ints, self._flags
        )

    def render(self, snapshot: Snapshot, light_background: bool = True) -> None:
        """Draw every robot's camera into :attr:`stack` (lit, before link noise).

        ``light_background=False`` leaves carpet and walls at full brightness: they are
        never a tracked colour, so the tracker's blobs are the same (tested) and the
        frame costs less; objects are always lit.
        """
        w = self.world
        bx, by = float(snapshot.ball[0]), float(snapshot.ball[1])
        render_stack(
            self.stack, self.row0, self.omni, self._p_tab, self._o_tab, self._cams, self._table, self._scene,
            bx, by, w.ball.radius, PALETTE, self.profile.lighting.depth, light_background,
        )  # fmt: skip

    def _corrupt_stack(self) -> None:
        snow = self._snow
        for k in np.flatnonzero(self.kinds == nz.SNOW):
            # Uniforms for the snowed-on bands only (a band is whole rows of the stack).
            r0, rows = self.row0[k], self.rows[k]
            self._snow_rng.random(out=snow[r0 : r0 + rows])
        nz.corrupt_stack(
            self.stack, self.prev_stack, self.row0, self.rows, self.cols, self.kinds, snow,
            self.profile.link.snow_density,
        )  # fmt: skip

    def _see_pixels(self, snapshot: Snapshot) -> None:
        self.render(snapshot, light_background=not self.tracking_only)
        self._corrupt_stack()
        self.tracker.track_stack(
            self.stack,
            self.row0,
            self.rows,
            self.cols,
            self.omni,
            self._target_cls,
            self._own_cls,
            self.blobs,
        )
        # The delivered frame becomes the one a repeat shows; the other buffer is drawn
        # over completely next step, so swapping them saves a copy.
        self.stack, self.prev_stack = self.prev_stack, self.stack

    def images(self) -> list[np.ndarray]:
        """The last delivered (post-noise) image of each robot (copies).

        On the geometric path nothing is drawn while playing (and a tracking-only pixel
        path draws the background unlit), so the current frame is rendered here (for
        ``render()``) and given the same link effect, with its own snow draw so that
        looking does not change the match.
        """
        if self.path == "pixels" and not self.tracking_only:
            frames = self.prev_stack  # the last delivered frame (see _see_pixels)
            return [frames[r : r + h, :c].copy() for r, h, c in zip(self.row0, self.rows, self.cols)]
        if self.snapshot is not None:
            self.render(self.snapshot)
            snow = np.random.default_rng(self.snapshot.step).random(self.stack.shape[:2])
            kinds = np.where(self.kinds == nz.REPEAT, nz.CLEAN_FRAME, self.kinds)
            nz.corrupt_stack(
                self.stack, self.prev_stack, self.row0, self.rows, self.cols, kinds, snow,
                self.profile.link.snow_density,
            )  # fmt: skip
        return [self.stack[r : r + h, :c].copy() for r, h, c in zip(self.row0, self.rows, self.cols)]


def _pack(parts: Sequence, dtype: type) -> tuple[np.ndarray, list[np.ndarray]]:
    """One buffer of ``dtype`` holding ``parts`` one after another, and each part's view of it."""
    buffer = np.concatenate([np.asarray(p, dtype).ravel() for p in parts])
    views, at = [], 0
    for p in parts:
        size = int(np.size(p))
        views.append(buffer[at : at + size].reshape(np.shape(p)))
        at += size
    return buffer, views


@njit(cache=True)
def _take(buffer, at, size):
    """``buffer[at:at + size]`` and the position after it."""
    return buffer[at : at + size], at + size


@njit(cache=True)
def _geometric_frame(robots, ball, uniforms, floats, ints, flags):
    """One frame of the geometric path for every observer, in place: cameras, blobs,
    lighting, the links' noise, then the states.

    Everything but the snapshot's ``robots`` and ``ball`` and the links' ``uniforms`` is in
    three buffers, one per dtype, laid out by ``Sight._pack_frame`` (numba's dispatch
    checks every array argument, about 65 ns each, and there were 28 of them):
    ``ints`` = (observers n, memory width, consts, ray planes, mirror pixels, plane pixels),
    observers, kinds, corrupted-frame counts, memory, states, the ray planes' starts and
    pixels; ``floats`` = consts (see ``Sight._consts``), lens offsets, robot table, cams,
    blobs, previous blobs, the link's kind cuts, the ray table's six float arrays;
    ``flags`` = mirror, remote, link bad, goals lit, ball lit per gain step.
    """
    n, width, n_consts, n_planes, n_pix, n_plane_pix = ints[0], ints[1], ints[2], ints[3], ints[4], ints[5]
    n_bodies = robots.shape[0]
    observers, at = _take(ints, 6, n)
    kinds, at = _take(ints, at, n)
    corrupted, at = _take(ints, at, n)
    memory, at = _take(ints, at, n * width)
    states, at = _take(ints, at, n * _STATE_COUNT)
    start, at = _take(ints, at, n_planes + 1)
    pixel, at = _take(ints, at, n_plane_pix)
    consts, at = _take(floats, 0, n_consts)
    offset, at = _take(floats, at, n)
    table, at = _take(floats, at, n_bodies * 6)
    cams, at = _take(floats, at, n * 7)
    blobs, at = _take(floats, at, n * g.N_SLOTS * g.BLOB_SIZE)
    prev_blobs, at = _take(floats, at, n * g.N_SLOTS * g.BLOB_SIZE)
    cuts, at = _take(floats, at, 3)
    bearing, at = _take(floats, at, n_planes)
    cos_b, at = _take(floats, at, n_planes)
    sin_b, at = _take(floats, at, n_planes)
    pix_bearing, at = _take(floats, at, n_pix)
    pix_rho, at = _take(floats, at, n_pix)
    slope, at = _take(floats, at, n_plane_pix)
    omni, at = _take(flags, 0, n)
    remote, at = _take(flags, at, n)
    bad, at = _take(flags, at, n)
    goals_lit, at = _take(flags, at, 2 * n)
    ball_lit = flags[at:]
    _frame(
        robots, ball, uniforms, observers, offset, table.reshape((n_bodies, 6)), cams.reshape((n, 7)), consts,
        (bearing, cos_b, sin_b, pix_bearing, pix_rho, start, slope, pixel), bad, remote, cuts, corrupted,
        ball_lit, goals_lit.reshape((n, 2)), omni, kinds, blobs.reshape((n, g.N_SLOTS, g.BLOB_SIZE)),
        prev_blobs.reshape((n, g.N_SLOTS, g.BLOB_SIZE)), memory.reshape((n, width)),
        states.reshape((n, _STATE_COUNT)),
    )  # fmt: skip


@njit(cache=True)
def _frame(
    robots, ball, uniforms, observers, offset, table, cams, consts, rays, bad, remote, cuts, corrupted,
    ball_lit, goals_lit, omni, kinds, blobs, prev_blobs, memory, states,
):  # fmt: skip
    """The frame itself, on the unpacked arrays (see :func:`_geometric_frame`)."""
    ball_r, goal_half_w, goal_h, half_length, half_width, depth = consts[0:6]
    density, p_bad, p_good, persp_scale, omni_scale = consts[6:11]
    persp = (consts[11], consts[12], consts[13], consts[14], consts[15])
    mirror = (consts[16], consts[17], consts[18])
    refine = (consts[19], consts[20], consts[21], consts[22])
    _place_cameras(robots, observers, offset, table, cams)
    bx, by = ball[0], ball[1]
    g.all_blobs(
        cams, table, bx, by, ball_r, goal_half_w, goal_h, half_length, persp, mirror, rays, refine, blobs
    )
    if depth > 0.0:
        # The renderer lights the whole ball by the gain at its centre (one colour); goals
        # stand where the light is fixed, so whether they pass is known per robot.
        gain = lighting_gain(bx, by, depth, half_length, half_width)
        ball_seen = ball_lit[min(int(gain * _GAIN_STEPS), _GAIN_STEPS)]
        for k in range(blobs.shape[0]):
            if not ball_seen:
                blobs[k, g.SLOT_BALL, :] = 0.0
            if not goals_lit[k, 0]:
                blobs[k, g.SLOT_TARGET, :] = 0.0
            if not goals_lit[k, 1]:
                blobs[k, g.SLOT_OWN, :] = 0.0
    nz.step_links(uniforms, bad, remote, p_bad, p_good, cuts, kinds, corrupted)
    nz.corrupt_blobs(blobs, prev_blobs, kinds, density)
    st.all_substates(blobs, omni, persp_scale, omni_scale, memory, states)
    # Element by element: numba's whole-array slice assignment costs microseconds here.
    for k in range(blobs.shape[0]):
        for slot in range(blobs.shape[1]):
            for f in range(blobs.shape[2]):
                prev_blobs[k, slot, f] = blobs[k, slot, f]


@njit(cache=True)
def _place_cameras(robots, observers, offset, table, cams):
    """Copy every body's pose into the kernels' robot table and put each observer's lens
    ``offset`` ahead of its centre (one compiled pass instead of six numpy calls a step)."""
    for j in range(robots.shape[0]):
        table[j, 0], table[j, 1], table[j, 2] = robots[j, X], robots[j, Y], robots[j, HEADING]
    for k in range(observers.shape[0]):
        i = observers[k]
        h = robots[i, HEADING]
        cams[k, 0] = robots[i, X] + offset[k] * math.cos(h)
        cams[k, 1] = robots[i, Y] + offset[k] * math.sin(h)
