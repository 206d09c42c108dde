"""Observation modes: how a robot's observation is made from a world snapshot.

A mode is chosen per robot (a team says which its robots want). The env groups the
robots by mode, builds one instance of each mode in use, and calls it once per step
for all of its robots, so a mode can work on every robot in one vectorised pass.

Built-in modes:

* ``truth``: privileged global state (for debugging and baselines; results mark a team
  that uses it). Implemented here.
* ``state``, ``blobs``, ``pixels``: what the robot's own camera and colour tracker give,
  in :mod:`robocup97.vision.observe`.

A new mode subclasses :class:`ObservationMode` and calls :func:`register`.
"""

from __future__ import annotations

import importlib
from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces

from robocup97.field import WORLD, RobotSpec, World
from robocup97.world.snapshot import HEADING, OMEGA, VX, Snapshot, X, Y


@dataclass(frozen=True)
class ObservationContext:
    """What a mode may know when it is built: the world, every robot's body and team.

    ``noise`` names the transmission-noise profile (see :mod:`robocup97.vision.noise`);
    ``options`` carries mode-specific settings passed to the env as
    ``observation_options``.
    """

    specs: tuple[RobotSpec, ...]
    team: np.ndarray
    world: World = WORLD
    noise: str = "clean"
    options: Mapping[str, Any] = field(default_factory=dict)


class ObservationMode(ABC):
    """Makes the observations of a fixed group of robots, one call per step."""

    name: ClassVar[str]

    def __init__(self, context: ObservationContext, robots: Sequence[int]) -> None:
        self.context = context
        self.robots = tuple(robots)

    @abstractmethod
    def space(self, robot: int) -> spaces.Space:
        """The observation space of ``robot`` (a world robot index in :attr:`robots`)."""

    def reset(self, snapshot: Snapshot, rng: np.random.Generator) -> None:  # noqa: B027 - optional hook
        """Forget per-match memory (trackers, noise channels). Draw only from ``rng``."""

    @abstractmethod
    def observe(self, snapshot: Snapshot) -> tuple[list[Any], list[dict[str, Any]]]:
        """Observations and info entries of :attr:`robots`, in that order."""

    def views(self) -> list[tuple[int, np.ndarray]]:
        """Optional (robot, RGB image) pairs of the last frames, for ``render()``."""
        return []


_REGISTRY: dict[str, type[ObservationMode]] = {}
#: Modes that live in other modules, imported the first time they are asked for.
_LAZY: dict[str, str] = {
    "state": "robocup97.vision.observe",
    "blobs": "robocup97.vision.observe",
    "pixels": "robocup97.vision.observe",
}


def register(mode: type[ObservationMode]) -> type[ObservationMode]:
    """Register an observation mode class under its ``name`` (usable as a decorator)."""
    _REGISTRY[mode.name] = mode
    return mode


def mode_class(name: str) -> type[ObservationMode]:
    """The mode class called ``name``; a clear error lists the known modes."""
    if name not in _REGISTRY and name in _LAZY:
        importlib.import_module(_LAZY[name])
    try:
        return _REGISTRY[name]
    except KeyError:
        known = ", ".join(sorted(set(_REGISTRY) | set(_LAZY)))
        raise ValueError(f"unknown observation mode {name!r}; expected one of: {known}") from None


def available_modes() -> tuple[str, ...]:
    return tuple(sorted(set(_REGISTRY) | set(_LAZY)))


# --- truth -------------------------------------------------------------------------------

#: Layout of a ``truth`` observation, all in the robot's *attacking frame*: +x points at
#: the goal its team attacks, so a policy works the same from either end.
TRUTH_LAYOUT: tuple[tuple[str, int], ...] = (
    ("self: x, y, cos(heading), sin(heading), vx, vy, omega", 7),
    ("ball: x, y, vx, vy", 4),
    ("teammates by number: x, y, cos, sin", 16),
    ("opponents by number: x, y, cos, sin", 20),
    ("fraction of the half played", 1),
)
TRUTH_SIZE = sum(n for _, n in TRUTH_LAYOUT)
#: Bounds of the truth vector: positions (m), velocities (m/s, rad/s), unit vectors.
_POSITION_BOUND, _SPEED_BOUND, _TURN_BOUND = 6.0, 10.0, 20.0


#: Per-robot quantities of the world table a truth vector is gathered from.
_ROBOT_FIELDS = 7  # x, y, cos, sin, vx, vy, omega
_SIGNED = np.array([1, 1, 1, 1, 1, 1, 0], dtype=bool)  # omega is the same in a turned frame


@register
class TruthObservation(ObservationMode):
    """Privileged global state as a float32 vector (see :data:`TRUTH_LAYOUT`).

    Each step builds one world table per attacking direction (the field as seen by a
    team attacking +x and by one attacking -x), then gathers every observer's vector
    from it with a single precomputed index: no per-robot Python work.
    """

    name = "truth"

    def __init__(self, context: ObservationContext, robots: Sequence[int]) -> None:
        super().__init__(context, robots)
        self._low, self._high = self._bounds()
        self._space = spaces.Box(self._low, self._high, dtype=np.float32)
        team = np.asarray(context.team)
        n = len(team)
        self._n = n
        width = n * _ROBOT_FIELDS + 5  # robots, ball (4), half fraction
        self._width = width
        # Table row 0: attacking +x (identity); row 1: attacking -x (field turned by pi).
        signed = np.concatenate([np.tile(_SIGNED, n), [True] * 4, [False]])
        self._frame = np.ones((2, width))
        self._frame[1, signed] = -1.0
        gather = []
        for i in robots:
            own = [i * _ROBOT_FIELDS + f for f in range(_ROBOT_FIELDS)]
            ball = [n * _ROBOT_FIELDS + f for f in range(4)]
            mates = [j for j in range(n) if team[j] == team[i] and j != i]
            rivals = [j for j in range(n) if team[j] != team[i]]
            others = [j * _ROBOT_FIELDS + f for j in mates + rivals for f in range(4)]
            gather.append(own + ball + others + [width - 1])
        self._gather = np.array(gather, dtype=np.intp)
        self._robots = np.array(robots, dtype=np.intp)
        self._table = np.empty(width)
        self._gather_for: tuple | None = None
        self._no_info: list[dict[str, Any]] = [{} for _ in robots]

    @staticmethod
    def _bounds() -> tuple[np.ndarray, np.ndarray]:
        p, v, w = _POSITION_BOUND, _SPEED_BOUND, _TURN_BOUND
        high = np.array([p, p, 1, 1, v, v, w] + [p, p, v, v] + [p, p, 1, 1] * 9 + [1], dtype=np.float32)
        low = -high
        low[-1] = 0.0
        return low, high

    def space(self, robot: int) -> spaces.Space:
        return self._space

    def observe(self, snapshot: Snapshot) -> tuple[list[Any], list[dict[str, Any]]]:
        robots, n = snapshot.robots, self._n
        table = self._table
        per_robot = table[: n * _ROBOT_FIELDS].reshape(n, _ROBOT_FIELDS)
        per_robot[:, 0:2] = robots[:, X : Y + 1]
        per_robot[:, 2] = np.cos(robots[:, HEADING])
        per_robot[:, 3] = np.sin(robots[:, HEADING])
        per_robot[:, 4:7] = robots[:, VX : OMEGA + 1]
        table[n * _ROBOT_FIELDS : -1] = snapshot.ball
        table[-1] = min(max(snapshot.half_fraction, 0.0), 1.0)
        frames = self._frame * table  # (2, width): both attacking directions at once
        out = frames.take(self._flat_gather(snapshot))
        np.clip(out, self._low, self._high, out=out)
        return list(out.astype(np.float32)), self._no_info

    def _flat_gather(self, snapshot: Snapshot) -> np.ndarray:
        """Indices into the flattened (2, width) tables: an observer whose team attacks
        the blue goal (-x) reads row 1. Cached per side assignment (it changes only at
        half-time)."""
        if snapshot.attacks != self._gather_for:
            flipped = np.array([side.sign < 0 for side in snapshot.attacks], dtype=np.intp)
            rows = flipped[snapshot.team[self._robots]]
            self._gather_cache = rows[:, None] * self._width + self._gather
            self._gather_for = snapshot.attacks
        return self._gather_cache
