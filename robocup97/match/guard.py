"""A team's guard: the statuses a team can end a match with, its time budget and the hang watchdog.

The guard stands between the match loop and a team: it calls the team's ``reset`` and
``act``, times them, and turns anything wrong into a :class:`Status` and a message
instead of an exception. The match loop (:mod:`robocup97.match.play`) applies the
forfeit rule to the statuses.

Statuses
--------
* ``OK``: the team played to the end (or until the other side faulted).
* ``ERROR``: its ``reset`` or ``act`` raised; the traceback is kept.
* ``INVALID``: it returned something that is not five valid actions (an action
  outside the robot's space, NaN, a wrong type, a missing or unknown robot); the
  message names the robot (the env's agent name, e.g. ``"away_3"``) and the value.
* ``TIMEOUT``: it was too slow (see *time budget*).

Time budget
-----------
A team's ``act`` gets ``step_budget_s`` of wall-clock time per step (default one video
frame, 1/30 s: the 1997 robots were controlled at frame rate). Time above the budget is
drawn from a per-match overage bank of ``overage_s`` (default 10 s), as kaggle's
environments do, so a garbage-collection pause or a busy shared machine does not
forfeit a good team; when the bank is spent the team gets ``TIMEOUT``. Measuring costs
two ``perf_counter`` calls per team per step. A team that never returns (an endless
loop) is interrupted by a ``SIGALRM`` watchdog once it has used its step budget and
the whole bank, when the match runs in a process's main thread on a platform with
``setitimer``. A team that this cannot stop (a loop inside one C call, one that catches
the interrupt or turns the timer off, one that exits the process) is judged from
outside when the match runs in a match process (:mod:`robocup97.match.isolate`): the
guard marks each team call there, and the supervising parent kills a stalled process
and blames the marked team.
"""

from __future__ import annotations

import enum
import signal
import threading
import time
import traceback
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from robocup97.env import check_action
from robocup97.errors import ActionError
from robocup97.field import RobotSpec
from robocup97.lineup import TEAM_SIZE
from robocup97.match.isolate import DOING, NO_MARKER, SETUP_LIMIT_S, Marker
from robocup97.teams import Team

#: Default per-step wall-clock budget of one team's ``act`` (s): one video frame.
DEFAULT_STEP_BUDGET_S = 1.0 / 30.0
#: Default per-match overage bank (s) for steps that go over the budget.
DEFAULT_OVERAGE_S = 10.0
#: How often the hang watchdog looks (s).
_WATCHDOG_PERIOD_S = 0.1
_ACT = DOING.index("act()")


class Status(enum.StrEnum):
    """How a team ended its match (see the module docstring)."""

    OK = "OK"
    ERROR = "ERROR"
    INVALID = "INVALID"
    TIMEOUT = "TIMEOUT"


class TeamHang(BaseException):
    """Raised inside a hanging ``act`` by the watchdog. A BaseException, so a team's own
    ``except Exception`` cannot swallow it."""


@dataclass
class Guard:
    """One side's team, its time accounts and its fault, if any."""

    side: str
    team: Team
    step_budget_s: float
    overage_s: float
    status: Status = Status.OK
    error: str | None = None
    act_seconds: float = 0.0
    #: perf_counter at the start of the running act, or None (read by the watchdog).
    running_since: float | None = None
    agents: tuple[str, ...] = field(default_factory=tuple)
    #: Each robot's body, in the order of ``agents`` (its drive says what its action must be).
    specs: tuple[RobotSpec, ...] = field(default_factory=tuple)
    #: Where the team's calls are marked for a supervising parent (:mod:`robocup97.match.isolate`).
    marker: Marker = NO_MARKER
    #: Slow steps so far and the bank the match started with (for the TIMEOUT message).
    slow_steps: int = 0
    bank_s: float = -1.0

    def __post_init__(self) -> None:
        self.index = 0 if self.side == "home" else 1
        if self.bank_s < 0:
            self.bank_s = self.overage_s

    def fault(self, status: Status, message: str) -> None:
        if self.status is Status.OK:
            self.status, self.error = status, message

    def judge(self, actions: Mapping[str, Any]) -> None:
        """INVALID for the first of this team's actions that its robot cannot take.

        The env checks the same when it steps, but stops at the first bad action of either
        team; the match loop calls this for each team when a step cannot be played, so
        that both teams' faults of one step are found.
        """
        for agent, spec in zip(self.agents, self.specs):
            try:
                check_action(agent, spec, actions[agent])
            except ActionError as exc:
                self.fault(Status.INVALID, f"{self.side} team {self.team.name!r}: {exc}")
                return

    @property
    def hang_limit_s(self) -> float:
        return self.step_budget_s + self.overage_s

    def call(self, doing: str, fn: Any, *args: Any) -> Any:
        """``fn(*args)``, a team call other than ``act``, marked as ``doing``; ERROR if it raises."""
        self.marker.enter(self.index, DOING.index(doing), SETUP_LIMIT_S)
        try:
            return fn(*args)
        except self.marker.team_faults:
            trace = traceback.format_exc()
            self.fault(Status.ERROR, f"{self.side} team {self.team.name!r} {doing} raised:\n{trace}")
            return None
        finally:
            self.marker.leave()

    def reset(self, seed: int) -> None:
        self.call("reset()", self.team.reset, seed)

    def act(self, observations: tuple[Any, ...], infos: tuple[Any, ...]) -> dict[str, Any] | None:
        """The team's actions as an env dict, or None after recording a fault."""
        marker = self.marker
        marker.enter(self.index, _ACT, self.hang_limit_s)
        start = time.perf_counter()
        self.running_since = start
        failure = None
        try:
            # Nested so that the watchdog's interrupt, wherever it lands before
            # running_since is cleared, is caught by the outer handler.
            try:
                out = self.team.act(observations, infos)
            except marker.team_faults:
                failure = traceback.format_exc()
            finally:
                self.running_since = None
                marker.leave()
        except TeamHang:
            self.act_seconds += time.perf_counter() - start
            used = (
                f"the {self.overage_s:.2f} s left of its {self.bank_s:g} s overage bank; its "
                f"{self.slow_steps} earlier steps over budget used the rest"
                if self.slow_steps
                else f"its whole {self.bank_s:g} s overage bank"
            )
            self.fault(
                Status.TIMEOUT,
                f"{self.side} team {self.team.name!r}: the overage bank is spent: act() ran "
                f"{self.hang_limit_s:.2f} s without returning (step budget {self.step_budget_s:.4f} s + "
                f"{used}): interrupted",
            )
            return None
        elapsed = time.perf_counter() - start
        self.act_seconds += elapsed
        if failure is not None:
            self.fault(Status.ERROR, f"{self.side} team {self.team.name!r} act() raised:\n{failure}")
            return None
        if elapsed > self.step_budget_s:
            self.overage_s -= elapsed - self.step_budget_s
            self.slow_steps += 1
            if self.overage_s < 0:
                self.fault(
                    Status.TIMEOUT,
                    f"{self.side} team {self.team.name!r}: the overage bank is spent: act() took "
                    f"{elapsed:.3f} s at this step, over the {self.step_budget_s:.4f} s step budget, and its "
                    f"{self.slow_steps} steps over budget have used the whole {self.bank_s:g} s overage bank "
                    "of the match",
                )
                return None
        return self._as_env_actions(out)

    def _as_env_actions(self, out: Any) -> dict[str, Any] | None:
        """Map the team's five actions to the env's agent names; INVALID for a wrong shape."""
        agents = self.agents
        if (type(out) is list or type(out) is tuple) and len(out) == len(agents) <= TEAM_SIZE:
            # The usual answer, one action per robot in order: the general path below would
            # give the same dict, after two ABC checks and two intermediate dicts.
            return dict(zip(agents, out))
        if isinstance(out, Mapping):
            unknown = [k for k in out if not (isinstance(k, (int, np.integer)) and 0 <= int(k) < TEAM_SIZE)]
            if unknown:
                self.fault(
                    Status.INVALID,
                    f"{self.side} team {self.team.name!r}: act() returned actions for unknown robot "
                    f"{unknown[0]!r}; expected robot numbers 0-{TEAM_SIZE - 1}",
                )
                return None
            by_number = {int(k): v for k, v in out.items()}
        elif isinstance(out, (Sequence, np.ndarray)) and not isinstance(out, (str, bytes)):
            if len(out) > TEAM_SIZE:
                self.fault(
                    Status.INVALID,
                    f"{self.side} team {self.team.name!r}: act() returned {len(out)} actions; "
                    f"expected {TEAM_SIZE}",
                )
                return None
            by_number = dict(enumerate(out))
        else:
            self.fault(
                Status.INVALID,
                f"{self.side} team {self.team.name!r}: act() returned {out!r}; expected a sequence of "
                f"{TEAM_SIZE} actions or a mapping {{robot number: action}}",
            )
            return None
        for k, agent in enumerate(agents):
            if k not in by_number:
                self.fault(
                    Status.INVALID,
                    f"action for robot {agent!r} is missing: {self.side} team {self.team.name!r} "
                    f"gave actions for robots {sorted(by_number)}",
                )
                return None
        return {agent: by_number[k] for k, agent in enumerate(agents)}


class Watchdog:
    """Interrupts an ``act`` that has run past its side's hang limit (SIGALRM, main thread only)."""

    def __init__(self, guards: Sequence[Guard]) -> None:
        self.guards = guards
        self.active = False
        self._previous: Any = None

    def __enter__(self) -> Watchdog:
        if (
            hasattr(signal, "setitimer")
            and threading.current_thread() is threading.main_thread()
            and signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)
        ):
            self._previous = signal.signal(signal.SIGALRM, self._check)
            signal.setitimer(signal.ITIMER_REAL, _WATCHDOG_PERIOD_S, _WATCHDOG_PERIOD_S)
            self.active = True
        return self

    def _check(self, signum: int, frame: Any) -> None:
        now = time.perf_counter()
        for guard in self.guards:
            since = guard.running_since
            if since is not None and now - since > guard.hang_limit_s:
                guard.running_since = None
                raise TeamHang

    def __exit__(self, *exc: object) -> None:
        if self.active:
            signal.setitimer(signal.ITIMER_REAL, 0.0, 0.0)
            signal.signal(signal.SIGALRM, self._previous)
            self.active = False
