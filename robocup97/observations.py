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
from robocup97.world.snapshot import HEADING, OMEGA, VX, VY, X, Y, Snapshot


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

    def reset(self, snapshot: Snapshot, rng: np.random.Generator) -> None:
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


@register
class TruthObservation(ObservationMode):
    """Privileged global state as a float32 vector (see :data:`TRUTH_LAYOUT`)."""

    name = "truth"

    def __init__(self, context: ObservationContext, robots: Sequence[int]) -> None:
        super().__init__(context, robots)
        low, high = self._bounds()
        self._space = spaces.Box(low, high, dtype=np.float32)
        self._low, self._high = low, high
        team = np.asarray(context.team)
        n = len(team)
        # For each observing robot: its teammates' and its opponents' world indices.
        self._mates = np.array([[j for j in range(n) if team[j] == team[i] and j != i] for i in robots])
        self._rivals = np.array([[j for j in range(n) if team[j] != team[i]] for i in robots])
        self._index = np.array(robots, dtype=np.int64)

    @staticmethod
    def _bounds() -> tuple[np.ndarray, np.ndarray]:
        p, v, w = _POSITION_BOUND, _SPEED_BOUND, _TURN_BOUND
        high = np.array(
            [p, p, 1, 1, v, v, w] + [p, p, v, v] + [p, p, 1, 1] * 9 + [1], dtype=np.float32
        )
        low = -high
        low[-1] = 0.0
        return low, high

    def space(self, robot: int) -> spaces.Space:
        return self._space

    def observe(self, snapshot: Snapshot) -> tuple[list[Any], list[dict[str, Any]]]:
        robots, ball = snapshot.robots, snapshot.ball
        # Attacking frame: a team that attacks the blue goal (-x) sees the field turned.
        sign = np.array([snapshot.attacks[t].sign for t in snapshot.team], dtype=np.float64)
        pose = robots[:, [X, Y]] * sign[:, None]
        # Turning the field by pi negates both axes; heading turns by pi too.
        cos, sin = np.cos(robots[:, HEADING]) * sign, np.sin(robots[:, HEADING]) * sign
        vel = robots[:, [VX, VY]] * sign[:, None]
        i = self._index
        s = sign[i]
        out = np.empty((len(i), TRUTH_SIZE))
        out[:, 0:2] = pose[i]
        out[:, 2] = cos[i]
        out[:, 3] = sin[i]
        out[:, 4:6] = vel[i]
        out[:, 6] = robots[i, OMEGA]
        out[:, 7:9] = ball[None, 0:2] * s[:, None]
        out[:, 9:11] = ball[None, 2:4] * s[:, None]
        others = np.concatenate([self._mates, self._rivals], axis=1)  # (k, 9)
        # Positions and headings of the others, in the *observer's* frame sign.
        ox = robots[others, X] * s[:, None]
        oy = robots[others, Y] * s[:, None]
        oc = np.cos(robots[others, HEADING]) * s[:, None]
        osn = np.sin(robots[others, HEADING]) * s[:, None]
        out[:, 11:47] = np.stack([ox, oy, oc, osn], axis=2).reshape(len(i), 36)
        out[:, 47] = snapshot_half_fraction(snapshot)
        np.clip(out, self._low, self._high, out=out)
        obs = out.astype(np.float32)
        return list(obs), [{} for _ in i]


def snapshot_half_fraction(snapshot: Snapshot) -> float:
    """Fraction of the current half already played, from the snapshot's clock fields."""
    return float(min(max(snapshot.half_fraction, 0.0), 1.0))
