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
import math
from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces
from numba import njit

from robocup97.field import WORLD, RobotSpec, World
from robocup97.world.snapshot import Snapshot


@dataclass(frozen=True)
class ObservationContext:
    """What a mode may know when it is built: the world, every robot's body and team.

    ``noise`` names the transmission-noise profile (see :mod:`robocup97.vision.noise`);
    ``options`` carries mode-specific settings passed to the env as
    ``observation_options``. ``rich_infos``: the env's ``info_mode`` is ``"rich"``, so a
    mode may add non-numeric info entries (names). ``shared`` is the env's scratch space
    where modes keep machinery they share (the vision modes' one camera pass a step).
    """

    specs: tuple[RobotSpec, ...]
    team: np.ndarray
    world: World = WORLD
    noise: str = "clean"
    options: Mapping[str, Any] = field(default_factory=dict)
    rich_infos: bool = False
    shared: dict[Any, Any] = field(default_factory=dict, compare=False, repr=False)


class ObservationMode(ABC):
    """Makes the observations of a fixed group of robots, one call per step."""

    name: ClassVar[str]
    #: The numeric info keys the mode gives each of its robots, with the neutral value a
    #: robot of another mode gets (every agent's infos have the same keys).
    info_defaults: ClassVar[Mapping[str, Any]] = {}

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
        """Observations and info entries of :attr:`robots`, in that order (entries hold
        numbers only, plus names when ``context.rich_infos``)."""

    def views(self) -> list[tuple[int, np.ndarray]]:
        """Optional (robot, RGB image) pairs of the last frames, for ``render()``."""
        return []

    def corrupted_frames(self) -> dict[int, int]:
        """Camera frames the video link corrupted per robot since reset (none without vision)."""
        return {}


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


def labelled(space: spaces.Space, labels: Sequence[str]) -> spaces.Space:
    """``space`` with ``space.labels``: a name for every element of its observations
    (flat vectors), or for each axis (images)."""
    space.labels = tuple(labels)
    return space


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
#: A name for each of the 48 numbers: ``teammate_j`` is the j-th of the other four robots
#: of the team in number order, ``opponent_k`` the other team's robot ``k``.
TRUTH_LABELS: tuple[str, ...] = (
    tuple(f"self.{f}" for f in ("x", "y", "cos", "sin", "vx", "vy", "omega"))
    + tuple(f"ball.{f}" for f in ("x", "y", "vx", "vy"))
    + tuple(f"teammate_{j}.{f}" for j in range(4) for f in ("x", "y", "cos", "sin"))
    + tuple(f"opponent_{k}.{f}" for k in range(5) for f in ("x", "y", "cos", "sin"))
    + ("half_fraction",)
)
#: Bounds of the truth vector: positions (m), velocities (m/s, rad/s), unit vectors.
_POSITION_BOUND, _SPEED_BOUND, _TURN_BOUND = 6.0, 10.0, 20.0


#: Per-robot quantities of the world table a truth vector is gathered from.
_ROBOT_FIELDS = 7  # x, y, cos, sin, vx, vy, omega


@register
class TruthObservation(ObservationMode):
    """Privileged global state as a float32 vector (see :data:`TRUTH_LAYOUT`).

    Each step one compiled pass builds the world table in both attacking directions
    (the field as a team attacking +x sees it, and turned by pi for a team attacking
    -x) and gathers every observer's vector from it through a precomputed index.
    """

    name = "truth"

    def __init__(self, context: ObservationContext, robots: Sequence[int]) -> None:
        super().__init__(context, robots)
        self._low, self._high = self._bounds()
        self._space = labelled(spaces.Box(self._low, self._high, dtype=np.float32), TRUTH_LABELS)
        team = np.asarray(context.team)
        n = len(team)
        width = n * _ROBOT_FIELDS + 5  # robots, ball (4), half fraction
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
        self._table = np.empty((2, width))
        self._flipped_for: tuple | None = None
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
        if snapshot.attacks != self._flipped_for:  # sides change only at half-time
            flipped = np.array([side.sign < 0 for side in snapshot.attacks], dtype=np.intp)
            self._flipped, self._flipped_for = flipped[snapshot.team[self._robots]], snapshot.attacks
        out = np.empty(self._gather.shape, dtype=np.float32)  # fresh: callers may keep it
        _truth_vectors(
            snapshot.robots, snapshot.ball, snapshot.half_fraction, self._flipped, self._gather,
            self._low, self._high, self._table, out,
        )  # fmt: skip
        return list(out), self._no_info


@njit(cache=True)
def _truth_vectors(robots, ball, half_fraction, flipped, gather, low, high, table, out):
    """Fill the (2, width) world table and gather, clip and store every observer's vector.

    Row 0 is the field as a team attacking +x sees it; row 1 is turned by pi (x, y,
    headings and velocities negated; turn rates unchanged).
    """
    n = robots.shape[0]
    for j in range(n):
        x, y, h, vx, vy, w = (
            robots[j, 0],
            robots[j, 1],
            robots[j, 2],
            robots[j, 3],
            robots[j, 4],
            robots[j, 5],
        )
        base = j * 7
        values = (x, y, math.cos(h), math.sin(h), vx, vy)
        for f in range(6):
            table[0, base + f] = values[f]
            table[1, base + f] = -values[f]
        table[0, base + 6] = w
        table[1, base + 6] = w
    for f in range(4):
        table[0, n * 7 + f] = ball[f]
        table[1, n * 7 + f] = -ball[f]
    fraction = min(max(half_fraction, 0.0), 1.0)
    table[0, n * 7 + 4] = fraction
    table[1, n * 7 + 4] = fraction
    for r in range(gather.shape[0]):
        row = flipped[r]
        for c in range(gather.shape[1]):
            out[r, c] = min(max(table[row, gather[r, c]], low[c]), high[c])
