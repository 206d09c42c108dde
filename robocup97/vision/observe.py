"""The vision observation modes: ``state``, ``blobs`` and ``pixels`` (see :mod:`robocup97.observations`).

Each mode sees through the robot's own camera (wide lens for attackers, mirror for
goalies), over its video link with the env's ``noise`` profile:

* ``state``: ``MultiDiscrete([360, 12, 30, 12, 2])`` int64: the paper's shooting state id,
  then its ball and goal substates, the opponent substate and the occluded flag
  (numbering in :mod:`robocup97.vision.states`). The goal is the one the robot attacks.
* ``blobs``: ``Box`` float32 of ``6 * 13``: the tracker's blobs for the slots
  ``ball, target goal, own goal, robot 1..3`` (largest black regions first), each with
  the fields of :data:`robocup97.vision.geometry.BLOB_FIELDS`; image coordinates are
  divided by the image width (x) or height (y), area by the pixel count, bearing and
  elevation are radians.
* ``pixels``: the camera image after noise, ``Box(0, 255, (H, W, 3), uint8)``: 72 x 96
  for the perspective camera, 96 x 96 for the mirror.

``state`` and ``blobs`` take ``observation_options={"vision_path": "geometric" | "pixels"}``
(default ``"geometric"``, the fast path; ``"pixels"`` renders and tracks real images).
Every info entry carries ``frame_corrupted`` (bool), ``frame_kind`` (the frame's kind as
a number: 0 clean, 1 black_and_white, 2 snow, 3 repeat, see :data:`FRAME_KINDS`) and
``corrupted_frames`` (count since reset); with the env's ``info_mode="rich"`` also
``frame_noise``, the kind's name. ``space.labels`` names the elements of ``state`` and
``blobs`` observations and the axes of ``pixels`` ones.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from numba import njit

from robocup97.field import Role
from robocup97.observations import ObservationContext, ObservationMode, labelled, register
from robocup97.vision import geometry as g
from robocup97.vision import noise as nz
from robocup97.vision import states as st
from robocup97.vision.camera import ATTACKER_CAMERA, GOALIE_CAMERA
from robocup97.vision.noise import FRAME_KINDS
from robocup97.vision.sight import VISION_PATHS, Sight
from robocup97.world.snapshot import Snapshot

OPTION_KEYS = ("vision_path",)


def _vision_path(options: Any) -> str:
    path = options.get("vision_path", "geometric") if options else "geometric"
    if path not in VISION_PATHS:
        known = ", ".join(map(repr, VISION_PATHS))
        raise ValueError(f"observation_options['vision_path'] must be one of {known}, got {path!r}")
    return path


class _SharedSight:
    """One :class:`Sight` for every robot of an env that sees on the same vision path.

    The ``state`` and ``blobs`` modes of one env (say, one team on each) register their
    robots here, so each step is one compiled pass over all their cameras instead of
    one per mode. It is built at the first reset, reset once per env reset (from the
    first mode's generator) and stepped once per snapshot.
    """

    def __init__(self, context: ObservationContext, path: str, tracking_only: bool) -> None:
        nz.profile(context.noise)  # a bad profile name fails when the env is built
        self.context, self.path, self.tracking_only = context, path, tracking_only
        self.robots: list[int] = []
        self.states_only: set[int] = set()
        self.sight: Sight | None = None
        self._reset_for: Snapshot | None = None
        self._seen: Snapshot | None = None

    @classmethod
    def of(cls, context: ObservationContext, path: str, tracking_only: bool) -> _SharedSight:
        """The env's shared sight for ``path`` (made on first use)."""
        key = ("sight", path, tracking_only)
        if key not in context.shared:
            context.shared[key] = cls(context, path, tracking_only)
        return context.shared[key]

    def register(self, robots: Sequence[int], states_only: bool = False) -> None:
        """Add ``robots``; ``states_only``: their mode reads only the states, not the blobs."""
        self.robots = sorted(set(self.robots) | set(robots))
        if states_only:
            self.states_only |= set(robots)
        self.sight = None  # rebuilt at the next reset with every robot

    def rows(self, robots: Sequence[int]) -> np.ndarray:
        """Where ``robots`` are in the shared sight's arrays."""
        return np.array([self.robots.index(r) for r in robots], dtype=np.intp)

    def reset(self, snapshot: Snapshot, rng: np.random.Generator) -> None:
        if snapshot is self._reset_for:
            return
        if self.sight is None:
            c = self.context
            self.sight = Sight(
                c.specs, self.robots, c.world, c.noise, self.path, tracking_only=self.tracking_only,
                states_only=sorted(self.states_only),
            )  # fmt: skip
        self.sight.reset(rng)
        self._reset_for, self._seen = snapshot, None

    def see(self, snapshot: Snapshot) -> Sight:
        if self.sight is None:
            raise RuntimeError("vision mode observed before reset()")
        if snapshot is not self._seen:
            self.sight.step(snapshot)
            self._seen = snapshot
        return self.sight


def _info_entry(kind: int, corrupted: int, rich: bool) -> dict[str, Any]:
    entry = {"frame_corrupted": kind != 0, "frame_kind": kind, "corrupted_frames": corrupted}
    if rich:
        entry["frame_noise"] = FRAME_KINDS[kind]
    return entry


#: A camera frame's info keys with the values a robot without a camera (``truth``) gets.
_NO_FRAME = _info_entry(0, 0, rich=False)


class _VisionMode(ObservationMode):
    """Shared machinery: the robots' rows of the env's shared :class:`Sight`."""

    #: The mode reads only the states of its robots (not their blobs).
    states_only = False
    info_defaults = _NO_FRAME

    def __init__(self, context: ObservationContext, robots: Sequence[int], path: str | None = None) -> None:
        super().__init__(context, robots)
        # state and blobs only track their frames; pixels shows them.
        path_name = path or _vision_path(context.options)
        self.shared = _SharedSight.of(context, path_name, tracking_only=path is None)
        self.shared.register(self.robots, self.states_only)
        self._rows: np.ndarray | None = None

    @property
    def sight(self) -> Sight:
        return self.shared.sight

    def reset(self, snapshot: Snapshot, rng: np.random.Generator) -> None:
        self.shared.reset(snapshot, rng)
        self._rows = rows = self.shared.rows(self.robots)
        # A team's robots are usually consecutive rows: a slice is cheaper to take.
        consecutive = len(rows) > 0 and bool((np.diff(rows) == 1).all())
        self._take: slice | np.ndarray = slice(int(rows[0]), int(rows[-1]) + 1) if consecutive else rows
        self._rich = self.context.rich_infos
        self._entries = [_info_entry(0, 0, self._rich) for _ in self.robots]
        self._clean_kinds, self._all_clean = [0] * len(self.robots), True

    def _see(self, snapshot: Snapshot) -> Sight:
        return self.shared.see(snapshot)

    def _infos(self) -> list[dict[str, Any]]:
        # A robot's entry changes only in and just after a corrupted frame: the others are
        # handed on as they were (the env copies every entry into the agent's info).
        sight = self.shared.sight
        kinds = sight.kinds[self._take].tolist()
        if kinds == self._clean_kinds and self._all_clean:
            return self._entries  # the usual frame: every link clean now and before
        entries, counts = self._entries, sight.link.corrupted_frames
        for i, kind in enumerate(kinds):
            if kind or entries[i]["frame_corrupted"]:
                entries[i] = _info_entry(kind, int(counts[self._rows[i]]), self._rich)
        self._all_clean = kinds == self._clean_kinds
        return entries

    def views(self) -> list[tuple[int, np.ndarray]]:
        if self.sight is None or self.sight.snapshot is None:
            return []
        images = self.sight.images()
        return [(r, images[k]) for r, k in zip(self.robots, self._rows)]

    def corrupted_frames(self) -> dict[int, int]:
        """Corrupted frames per robot (world index) since the last reset."""
        counts = self.sight.corrupted_frames
        return {int(r): int(counts[k]) for r, k in zip(self.robots, self._rows)}


@register
class StateObservation(_VisionMode):
    """The paper's discrete states (see the module docstring)."""

    name = "state"
    states_only = True
    NVEC = (st.SHOOTING_STATES, st.BALL_STATES, st.GOAL_STATES, st.OPPONENT_STATES, 2)

    def __init__(self, context: ObservationContext, robots: Sequence[int]) -> None:
        super().__init__(context, robots)
        self._space = labelled(spaces.MultiDiscrete(np.array(self.NVEC, dtype=np.int64)), st.STATE_FIELDS)

    def space(self, robot: int) -> spaces.Space:
        return self._space

    def observe(self, snapshot: Snapshot) -> tuple[list[Any], list[dict[str, Any]]]:
        states = self._see(snapshot).states[self._take]
        if isinstance(self._take, slice):  # a view: observations must outlive the step
            states = states.copy()
        return list(states), self._infos()


#: Per-field (low, high) of a ``blobs`` observation after normalisation.
_BLOB_BOUNDS = {
    "seen": (0.0, 1.0), "cx": (0.0, 1.0), "cy": (0.0, 1.0), "x0": (0.0, 1.0), "y0": (0.0, 1.0),
    "x1": (0.0, 1.0), "y1": (0.0, 1.0), "area": (0.0, 1.0), "left_h": (0.0, 1.0), "right_h": (0.0, 1.0),
    "bearing": (-math.pi, math.pi), "elevation": (-math.pi / 2, math.pi / 2), "span": (0.0, 1.0),
}  # fmt: skip
BLOBS_SIZE = g.N_SLOTS * g.BLOB_SIZE
#: A name for each of the 78 numbers: ``<slot>.<field>``, slots ball, target_goal, own_goal,
#: robot_1..robot_3 (largest black region first), fields of ``geometry.BLOB_FIELDS``.
BLOBS_LABELS: tuple[str, ...] = tuple(
    f"{slot.replace(' ', '_')}.{f}" for slot in g.SLOTS for f in g.BLOB_FIELDS
)
#: The axes of a ``pixels`` observation.
PIXELS_LABELS: tuple[str, ...] = ("row (top to bottom)", "column (left to right)", "channel (R, G, B)")


@register
class BlobsObservation(_VisionMode):
    """The colour tracker's blobs as one float32 vector (see the module docstring)."""

    name = "blobs"

    def __init__(self, context: ObservationContext, robots: Sequence[int]) -> None:
        super().__init__(context, robots)
        low = np.array([_BLOB_BOUNDS[f][0] for f in g.BLOB_FIELDS] * g.N_SLOTS, dtype=np.float32)
        high = np.array([_BLOB_BOUNDS[f][1] for f in g.BLOB_FIELDS] * g.N_SLOTS, dtype=np.float32)
        self._space = labelled(spaces.Box(low, high, dtype=np.float32), BLOBS_LABELS)
        self._low, self._high = low, high
        # Divisors that normalise each field of each robot's camera.
        div = np.ones((len(self.robots), g.BLOB_SIZE))
        omni = np.array([context.specs[r].role is Role.GOALIE for r in self.robots])
        w = np.where(omni, GOALIE_CAMERA.size, ATTACKER_CAMERA.width).astype(np.float64)
        h = np.where(omni, GOALIE_CAMERA.size, ATTACKER_CAMERA.height).astype(np.float64)
        for i in (g.CX, g.X0, g.X1):
            div[:, i] = w
        for i in (g.CY, g.Y0, g.Y1, g.LEFT_H, g.RIGHT_H):
            div[:, i] = h
        div[:, g.AREA] = w * h
        div[:, g.SPAN] = np.maximum(w, h)
        shape = (len(self.robots), g.N_SLOTS, g.BLOB_SIZE)
        self._div = np.ascontiguousarray(np.broadcast_to(div[:, None, :], shape))

    def space(self, robot: int) -> spaces.Space:
        return self._space

    def observe(self, snapshot: Snapshot) -> tuple[list[Any], list[dict[str, Any]]]:
        sight = self._see(snapshot)
        out = np.empty((len(self.robots), BLOBS_SIZE), np.float32)  # fresh: callers may keep it
        _blob_vectors(sight.blobs, self._rows, self._div, self._low, self._high, out)
        return list(out), self._infos()


@register
class PixelsObservation(_VisionMode):
    """The camera image after noise (uint8 RGB); the pixel path always runs."""

    name = "pixels"

    def __init__(self, context: ObservationContext, robots: Sequence[int]) -> None:
        super().__init__(context, robots, path="pixels")
        shapes = {
            True: (GOALIE_CAMERA.size, GOALIE_CAMERA.size, 3),
            False: (ATTACKER_CAMERA.height, ATTACKER_CAMERA.width, 3),
        }
        self._spaces = {
            r: labelled(
                spaces.Box(0, 255, shape=shapes[context.specs[r].role is Role.GOALIE], dtype=np.uint8),
                PIXELS_LABELS,
            )
            for r in self.robots
        }

    def space(self, robot: int) -> spaces.Space:
        return self._spaces[robot]

    def observe(self, snapshot: Snapshot) -> tuple[list[Any], list[dict[str, Any]]]:
        images = self._see(snapshot).images()
        return [images[k] for k in self._rows], self._infos()


@njit(cache=True)
def _blob_vectors(blobs, rows, div, low, high, out):
    """Each observer's blobs (``rows`` of the shared sight) normalised, clipped, flattened into ``out``."""
    for i in range(rows.shape[0]):
        k = rows[i]
        c = 0
        for slot in range(blobs.shape[1]):
            for f in range(blobs.shape[2]):
                v = blobs[k, slot, f] / div[i, slot, f]
                out[i, c] = min(max(v, low[c]), high[c])
                c += 1
