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
Every info entry carries ``frame_corrupted`` (bool), ``frame_noise`` (the frame's kind:
clean, black_and_white, snow, repeat) and ``corrupted_frames`` (count since reset).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium import spaces

from robocup97.observations import ObservationContext, ObservationMode, register
from robocup97.vision import geometry as g
from robocup97.vision import states as st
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


class _VisionMode(ObservationMode):
    """Shared machinery: one :class:`Sight` for all robots of the mode."""

    def __init__(self, context: ObservationContext, robots: Sequence[int], path: str | None = None) -> None:
        super().__init__(context, robots)
        self.sight = Sight(
            context.specs, self.robots, context.world, context.noise, path or _vision_path(context.options),
            tracking_only=path is None,  # state and blobs only track their frames; pixels shows them
        )  # fmt: skip
        self._index = {r: k for k, r in enumerate(self.robots)}

    def reset(self, snapshot: Snapshot, rng: np.random.Generator) -> None:
        self.sight.reset(rng)

    def _infos(self) -> list[dict[str, Any]]:
        kinds = self.sight.kinds.tolist()
        counts = self.sight.corrupted_frames.tolist()
        return [
            {"frame_corrupted": kind != 0, "frame_noise": FRAME_KINDS[kind], "corrupted_frames": count}
            for kind, count in zip(kinds, counts)
        ]

    def views(self) -> list[tuple[int, np.ndarray]]:
        if self.sight.snapshot is None:
            return []
        return list(zip(self.robots, self.sight.images()))

    def corrupted_frames(self) -> dict[int, int]:
        """Corrupted frames per robot (world index) since the last reset."""
        return {int(r): int(c) for r, c in zip(self.robots, self.sight.corrupted_frames)}


@register
class StateObservation(_VisionMode):
    """The paper's discrete states (see the module docstring)."""

    name = "state"
    NVEC = (st.SHOOTING_STATES, st.BALL_STATES, st.GOAL_STATES, st.OPPONENT_STATES, 2)

    def __init__(self, context: ObservationContext, robots: Sequence[int]) -> None:
        super().__init__(context, robots)
        self._space = spaces.MultiDiscrete(np.array(self.NVEC, dtype=np.int64))

    def space(self, robot: int) -> spaces.Space:
        return self._space

    def observe(self, snapshot: Snapshot) -> tuple[list[Any], list[dict[str, Any]]]:
        self.sight.step(snapshot)
        return list(self.sight.states.copy()), self._infos()


#: Per-field (low, high) of a ``blobs`` observation after normalisation.
_BLOB_BOUNDS = {
    "seen": (0.0, 1.0), "cx": (0.0, 1.0), "cy": (0.0, 1.0), "x0": (0.0, 1.0), "y0": (0.0, 1.0),
    "x1": (0.0, 1.0), "y1": (0.0, 1.0), "area": (0.0, 1.0), "left_h": (0.0, 1.0), "right_h": (0.0, 1.0),
    "bearing": (-math.pi, math.pi), "elevation": (-math.pi / 2, math.pi / 2), "span": (0.0, 1.0),
}  # fmt: skip
BLOBS_SIZE = g.N_SLOTS * g.BLOB_SIZE


@register
class BlobsObservation(_VisionMode):
    """The colour tracker's blobs as one float32 vector (see the module docstring)."""

    name = "blobs"

    def __init__(self, context: ObservationContext, robots: Sequence[int]) -> None:
        super().__init__(context, robots)
        low = np.array([_BLOB_BOUNDS[f][0] for f in g.BLOB_FIELDS] * g.N_SLOTS, dtype=np.float32)
        high = np.array([_BLOB_BOUNDS[f][1] for f in g.BLOB_FIELDS] * g.N_SLOTS, dtype=np.float32)
        self._space = spaces.Box(low, high, dtype=np.float32)
        self._low, self._high = low, high
        s = self.sight
        # Divisors that normalise each field of each robot's camera.
        div = np.ones((len(self.robots), g.BLOB_SIZE))
        w = s.cols.astype(np.float64)
        h = s.rows.astype(np.float64)
        for i in (g.CX, g.X0, g.X1):
            div[:, i] = w
        for i in (g.CY, g.Y0, g.Y1, g.LEFT_H, g.RIGHT_H):
            div[:, i] = h
        div[:, g.AREA] = w * h
        div[:, g.SPAN] = np.maximum(w, h)
        self._div = div[:, None, :]

    def space(self, robot: int) -> spaces.Space:
        return self._space

    def observe(self, snapshot: Snapshot) -> tuple[list[Any], list[dict[str, Any]]]:
        self.sight.step(snapshot)
        flat = (self.sight.blobs / self._div).reshape(len(self.robots), BLOBS_SIZE)
        obs = np.clip(flat, self._low, self._high).astype(np.float32)
        return list(obs), self._infos()


@register
class PixelsObservation(_VisionMode):
    """The camera image after noise (uint8 RGB); the pixel path always runs."""

    name = "pixels"

    def __init__(self, context: ObservationContext, robots: Sequence[int]) -> None:
        super().__init__(context, robots, path="pixels")
        s = self.sight
        self._spaces = {
            r: spaces.Box(0, 255, shape=(int(s.rows[k]), int(s.cols[k]), 3), dtype=np.uint8)
            for k, r in enumerate(self.robots)
        }

    def space(self, robot: int) -> spaces.Space:
        return self._spaces[robot]

    def observe(self, snapshot: Snapshot) -> tuple[list[Any], list[dict[str, Any]]]:
        self.sight.step(snapshot)
        return self.sight.images(), self._infos()
