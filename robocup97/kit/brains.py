"""Brains: five robots' controllers as rows of one record array, decided in one compiled call.

A team's ``act`` runs 18,000 times a match for five robots; per-robot Python (objects,
calls, boxed floats) costs several times the arithmetic, so :class:`BrainTeam` keeps each
robot's settings and memory in a record of a numpy structured array and runs all five
decisions in one numba-compiled *kernel* a step. A :class:`Brain` is one robot's part:
the record fields it needs, the decision it is (``kind``), and how it starts a match.

The compiled code does the same IEEE operations in the same order as plain Python would,
with the same C library for the trigonometry (numba's ``math.hypot`` is the C library's,
which can differ from CPython's in the last bit).
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from typing import Any, ClassVar

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.field import RobotSpec
from robocup97.kit.eyes import eyes_for
from robocup97.kit.localise import advance_holonomic, fix_pose
from robocup97.kit.sightings import OWN, POINTS, TARGET, Record
from robocup97.teams import Team

# Its kernels inline the kit's other kernels and freeze field constants.
jitcache.guard(__file__)


def check_setting(owner: str, name: str, value: float, lo: float, hi: float) -> float:
    """A strength setting within [lo, hi], or a ValueError naming the team and the setting."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not lo <= value <= hi:
        raise ValueError(f"{owner}: {name} must be a number in [{lo}, {hi}], got {value!r}")
    return float(value)


def kickoff_in(info: Mapping[str, Any]) -> bool:
    """True if this step's events include a kick-off (robots were re-placed)."""
    return any(getattr(e, "kind", None) == "kickoff" for e in info.get("events", ()))


#: Record fields every brain has: which brain it is, whether it holds a decided action,
#: the kick-off flag :meth:`BrainTeam.act` raises, whether it keeps a pose by odometry,
#: and that pose (in the attacking frame) with the body numbers dead reckoning needs.
BRAIN_FIELDS: tuple[tuple[str, Any], ...] = (
    ("kind", np.int64),
    ("has_last", np.bool_),
    ("kickoff", np.bool_),
    ("odometry", np.bool_),
    ("has_pose", np.bool_),
    ("x", np.float64),
    ("y", np.float64),
    ("heading", np.float64),
    ("max_speed", np.float64),
    ("track", np.float64),
    ("max_turn", np.float64),
)


class Brain:
    """One robot's controller inside a scripted team: its settings, in Python, and its
    record (a row of the team's brain rows), which the team's compiled kernel reads.

    Subclasses name the record fields they need (:attr:`fields`: settings and memory),
    say which compiled decision they are (:attr:`kind`, dispatched on by the team's
    kernel) and write their settings and fresh memory in :meth:`reset`. A brain with a
    :attr:`body` keeps a pose by odometry (:func:`fix_pose`, :func:`advance_pws`).
    """

    kind: ClassVar[int] = -1
    fields: ClassVar[tuple[tuple[str, Any], ...]] = ()
    #: The goals (points columns) the brain reads, odometry included: the eyes work out
    #: only these (a wide-lens goal's mouth is most of their cost) and report others unseen.
    goals: ClassVar[tuple[int, ...]] = (TARGET, OWN)
    #: The robot body, for a brain that dead-reckons its pose; None for one that does not.
    body: RobotSpec | None = None

    def reset(self, row: np.void, rng: np.random.Generator) -> None:
        """Start a match: settings and fresh memory into ``row`` (zeroed before)."""
        row["kind"] = self.kind
        if self.body is not None:
            row["odometry"] = True
            row["max_speed"], row["track"] = self.body.max_speed, self.body.track
            row["max_turn"] = self.body.max_turn_rate


def brain_dtype(brains: Sequence[Brain]) -> np.dtype:
    """The record type of a team's brain rows: :data:`BRAIN_FIELDS` and every brain's fields."""
    fields: dict[str, Any] = {}
    for name, kind, *shape in BRAIN_FIELDS + tuple(f for b in brains for f in b.fields):
        if fields.setdefault(name, (kind, *shape)) != (kind, *shape):
            raise ValueError(f"brain record field {name!r} declared with two types")
    return _record_type(tuple((name, *spec) for name, spec in fields.items()))


@functools.cache
def _record_type(fields: tuple[tuple[Any, ...], ...]) -> np.dtype:
    # One dtype object per layout, shared by every team built in the process: numba's
    # dispatcher finds a record array's compiled type by its dtype, and a dtype that is
    # only equal (a new team's) costs a field-by-field comparison at every call (measured:
    # 6.1 us a call of the goalie's kernel against 1.1 us for the identical object).
    return np.dtype(list(fields), align=True)


class BrainTeam(Team):
    """A team of five :class:`Brain` s run by one compiled call a step (:attr:`kernel`).

    ``think_every`` (a strength setting, >= 1): a robot decides on every
    ``think_every``-th frame and holds its action in between, like a slower on-board
    computer.

    Subclasses give :meth:`make_brains` and :attr:`kernel`, a compiled function (set as
    ``kernel = staticmethod(_think)``) ``kernel(points, rows, think, actions)`` which for
    each robot ``k``

    1. on ``rows[k].kickoff`` (raised by :meth:`act` when the robot's info reports one)
       forgets where things were (at least the pose: ``has_pose = False``),
    2. when ``think`` (or before its first decision) takes an odometry fix, decides
       from ``points[k]`` and writes the action to ``actions[k]`` (``has_last = True``),
    3. dead-reckons the action held,

    and returns ``(refill, sent)``: True when a brain needs :meth:`refill` (more random
    draws), and the five actions as Python will send them (:func:`pws_actions`,
    :func:`holonomic_actions`: boxing a tuple costs less than converting the array).
    """

    #: The observation mode every robot of the team uses (``"blobs"``; ``"truth"`` to develop).
    observation = "blobs"
    #: True for holonomic robots (actions are 3-tuples), False for PWS (primitive ids).
    holonomic: ClassVar[bool] = False
    kernel: ClassVar[Any] = None

    def __init__(self, think_every: int = 1) -> None:
        if not isinstance(think_every, int) or think_every < 1:
            raise ValueError(f"{type(self).__name__}: think_every must be an int >= 1, got {think_every!r}")
        self.think_every = think_every
        self.brains: list[Brain] = self.make_brains()
        n = len(self.brains)
        self.eyes = eyes_for(self.observation, self.lineup().robots, [b.goals for b in self.brains])
        self.rows = np.zeros(n, dtype=brain_dtype(self.brains))
        self._actions = np.zeros((n, 3)) if self.holonomic else np.zeros(n, dtype=np.int64)
        #: The points of a frame the team does not think on: nothing seen.
        self._blind = np.full((n, POINTS), np.nan)
        # Compile (or load from numba's cache) now, not inside the first timed act().
        self.reset(0)
        self.kernel(self._blind, self.rows, True, self._actions)
        self.reset(0)

    def make_brains(self) -> list[Brain]:
        raise NotImplementedError

    def reset(self, seed: int) -> None:
        self._frame = 0
        self.rows[:] = np.zeros(1, dtype=self.rows.dtype)
        self._actions[:] = 0
        for k, (brain, rng) in enumerate(
            zip(self.brains, np.random.default_rng(seed).spawn(len(self.brains)), strict=True)
        ):
            brain.reset(self.rows[k], rng)

    def refill(self) -> None:
        """Top up what the brains consume (only brains that draw random numbers need it)."""

    def act(self, observations: Sequence[Any], infos: Sequence[Mapping[str, Any]]) -> list[Any]:
        think = self._frame % self.think_every == 0
        self._frame += 1
        for k, info in enumerate(infos):
            if info.get("events") and kickoff_in(info):
                self.rows["kickoff"][k] = True
        points = self.eyes.points(observations) if think else self._blind
        refill, sent = self.kernel(points, self.rows, think, self._actions)
        if refill:
            self.refill()
        return list(sent)


@njit(cache=True)
def holonomic_turn_begins(r: Record, p: np.ndarray, think: bool) -> bool:
    """The shared start of a holonomic odometry robot's step: a kick-off re-placed it (its
    pose is unknown again); True when it decides this frame (after fixing its pose on
    what it sees). End the step with :func:`holonomic_turn_ends`."""
    if r.kickoff:
        r.kickoff = False
        r.has_pose = False
    if think or not r.has_last:
        if r.odometry:
            fix_pose(r, p)
        r.has_last = True
        return True
    return False


@njit(cache=True)
def holonomic_turn_ends(r: Record, action: np.ndarray) -> None:
    """Dead-reckon the command ``action`` (forward, leftward, turn) the robot sends this frame."""
    if r.odometry:
        advance_holonomic(r, action[0], action[1], action[2])
