"""Play one match: two teams + a seed -> a :class:`MatchResult`, with faulty teams turned into a status.

This module is the contract the tournament runner builds on (:func:`play_match`,
:class:`MatchResult`, :class:`MatchLog`, :class:`Status`).

Statuses and the forfeit rule
-----------------------------
Each side ends a match with a :class:`Status`:

* ``OK``: the team played to the end (or until the other side faulted).
* ``ERROR``: its ``reset`` or ``act`` raised; the traceback is kept in
  :attr:`MatchResult.error`.
* ``INVALID``: it returned something that is not five valid actions (an action
  outside the robot's space, NaN, a wrong type, a missing or unknown robot); the
  message names the robot (the env's agent name, e.g. ``"away_3"``) and the value.
* ``TIMEOUT``: it was too slow (see *time budget*).

**Forfeit rule.** Play stops at the step where a team faults; that team forfeits and
loses the match whatever the score. :attr:`MatchResult.home_goals` and ``away_goals``
stay the goals actually scored until then (the events agree with them), and
:attr:`MatchResult.forfeit` names the side that forfeited (``"home"``, ``"away"``, or
``"both"`` when both fault in the same step, which is a loss for both and a win for
neither). :attr:`MatchResult.winner` applies the rule. Both teams are asked for
actions every step before either fault is judged, so neither side's fault hides the
other's.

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
``setitimer`` (a run in another thread, e.g. a Dask worker thread, only measures: a
hang there cannot be interrupted from Python).

Recording
---------
With ``record=True`` the result carries a :class:`MatchLog`: the match configuration,
seed, package versions, every step's actions as compact numpy arrays and the env's
``state_hash()`` after ``reset`` and after every step, so the match can be
re-simulated without the teams (:meth:`MatchLog.make_env`, :meth:`MatchLog.actions`)
and checked hash by hash.
"""

from __future__ import annotations

import contextlib
import dataclasses
import enum
import importlib.metadata
import json
import math
import operator
import signal
import sys
import threading
import time
import traceback
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from robocup97.errors import ActionError
from robocup97.field import Drive, RobotSpec
from robocup97.lineup import TEAM_SIZE, Lineup
from robocup97.teams import Team, load_team, uses_truth

if TYPE_CHECKING:
    from robocup97.referee import Event, MatchRules

SIDES = ("home", "away")
#: Default per-step wall-clock budget of one team's ``act`` (s): one video frame.
DEFAULT_STEP_BUDGET_S = 1.0 / 30.0
#: Default per-match overage bank (s) for steps that go over the budget.
DEFAULT_OVERAGE_S = 10.0
#: How often the hang watchdog looks (s).
_WATCHDOG_PERIOD_S = 0.1
#: Steps between two ``progress`` calls (ten seconds of match time).
PROGRESS_EVERY = 300
#: Packages whose versions a log records (a replay on other versions may diverge).
LOGGED_PACKAGES = (
    "robocup97",
    "numpy",
    "pymunk",
    "pettingzoo",
    "gymnasium",
    "opencv-python-headless",
    "numba",
)
#: Format version of :class:`MatchLog` files.
LOG_FORMAT = 1


class Status(enum.StrEnum):
    """How a team ended its match (see the module docstring)."""

    OK = "OK"
    ERROR = "ERROR"
    INVALID = "INVALID"
    TIMEOUT = "TIMEOUT"


# --- line-ups and rules as JSON ------------------------------------------------------------


def lineup_to_dict(lineup: Lineup) -> dict[str, Any]:
    """A JSON-able description of a line-up (enums as their values)."""
    robots = []
    for spec in lineup.robots:
        robots.append({f.name: (v.value if isinstance(v, enum.Enum) else v) for f, v in _fields(spec)})
    return {"name": lineup.name, "robots": robots, "observations": list(lineup.observations)}


def _fields(obj: Any) -> list[tuple[dataclasses.Field, Any]]:
    return [(f, getattr(obj, f.name)) for f in dataclasses.fields(obj)]


def lineup_from_dict(data: Mapping[str, Any]) -> Lineup:
    """The line-up :func:`lineup_to_dict` described."""
    defaults = RobotSpec()
    robots = []
    for entry in data["robots"]:
        kwargs = {}
        for f, default in _fields(defaults):
            value = entry[f.name]
            kwargs[f.name] = type(default)(value) if isinstance(default, enum.Enum) else value
        robots.append(RobotSpec(**kwargs))
    return Lineup(data["name"], tuple(robots), tuple(data["observations"]))


def rules_to_dict(rules: MatchRules) -> dict[str, Any]:
    return {f.name: (v.value if isinstance(v, enum.Enum) else v) for f, v in _fields(rules)}


def rules_from_dict(data: Mapping[str, Any]) -> MatchRules:
    from robocup97.referee import MatchRules

    defaults = MatchRules()
    kwargs = {}
    for f, default in _fields(defaults):
        if f.name in data:
            value = data[f.name]
            kwargs[f.name] = type(default)(value) if isinstance(default, enum.Enum) else value
    return MatchRules(**kwargs)


def package_versions() -> dict[str, str]:
    """Installed versions of :data:`LOGGED_PACKAGES` (``"absent"`` when not installed)."""
    out = {}
    for name in LOGGED_PACKAGES:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = "absent"
    return out


# --- the log -------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class MatchLog:
    """Everything needed to re-simulate a match without its teams, and check it.

    ``config`` is JSON-able: ``home``/``away`` (line-ups, see :func:`lineup_to_dict`),
    ``home_team``/``away_team`` (names), ``rules``, ``noise``, ``observation_options``.
    Actions: ``pws_actions[k, j]`` is the primitive of agent ``pws_agents[j]`` at step
    ``k`` (int8); ``holonomic_actions[k, j]`` the (3,) float64 command of
    ``holonomic_agents[j]``. ``hashes[0]`` is ``env.state_hash()`` after reset and
    ``hashes[k + 1]`` after step ``k``; ``len(hashes) == steps + 1``.
    """

    config: dict[str, Any]
    seed: int
    versions: dict[str, str]
    pws_agents: tuple[str, ...]
    holonomic_agents: tuple[str, ...]
    pws_actions: np.ndarray
    holonomic_actions: np.ndarray
    hashes: tuple[str, ...]

    @property
    def steps(self) -> int:
        return int(self.pws_actions.shape[0])

    def actions(self, step: int) -> dict[str, Any]:
        """The env action dict of step ``step`` (0-based)."""
        out: dict[str, Any] = {
            a: int(v) for a, v in zip(self.pws_agents, self.pws_actions[step].tolist(), strict=True)
        }
        for j, agent in enumerate(self.holonomic_agents):
            out[agent] = self.holonomic_actions[step, j].copy()
        return out

    def env_kwargs(self) -> dict[str, Any]:
        """Keyword arguments of :func:`robocup97.parallel_env` that rebuild this match's env."""
        c = self.config
        return {
            "home": lineup_from_dict(c["home"]),
            "away": lineup_from_dict(c["away"]),
            "rules": rules_from_dict(c["rules"]),
            "noise": c["noise"],
            "observation_options": dict(c["observation_options"]),
        }

    def make_env(self, **overrides: Any) -> Any:
        """A fresh env of this match (not yet reset: call ``reset(seed=log.seed)``)."""
        from robocup97 import parallel_env

        return parallel_env(**{**self.env_kwargs(), **overrides})

    def save(self, path: str | Path) -> Path:
        """Write the log as one ``.npz`` file (no pickles)."""
        path = Path(path)
        header = {
            "format": LOG_FORMAT,
            "config": self.config,
            "seed": self.seed,
            "versions": self.versions,
            "pws_agents": list(self.pws_agents),
            "holonomic_agents": list(self.holonomic_agents),
        }
        with path.open("wb") as fh:
            np.savez_compressed(
                fh,
                header=np.array(json.dumps(header)),
                pws_actions=self.pws_actions,
                holonomic_actions=self.holonomic_actions,
                hashes=_pack_hashes(self.hashes),
            )
        return path

    @classmethod
    def load(cls, path: str | Path) -> MatchLog:
        """Read a log written by :meth:`save`; a clear error if it is not one."""
        path = Path(path)
        try:
            with np.load(path, allow_pickle=False) as data:
                header = json.loads(str(data["header"]))
                pws, holo, hashes = data["pws_actions"], data["holonomic_actions"], data["hashes"]
        except (OSError, KeyError, ValueError) as exc:
            raise ValueError(f"{str(path)!r} is not a robocup97 match log: {exc}") from exc
        if header.get("format") != LOG_FORMAT:
            raise ValueError(f"{str(path)!r}: log format {header.get('format')!r}; expected {LOG_FORMAT}")
        return cls(
            config=header["config"],
            seed=int(header["seed"]),
            versions=header["versions"],
            pws_agents=tuple(header["pws_agents"]),
            holonomic_agents=tuple(header["holonomic_agents"]),
            pws_actions=pws,
            holonomic_actions=holo,
            hashes=_unpack_hashes(hashes),
        )


def _pack_hashes(hashes: Sequence[str]) -> np.ndarray:
    """Hex digests as a (n, bytes) uint8 array (half the size of the text, and it cannot
    compress); anything that is not equal-length hex is kept as text."""
    try:
        raw = [bytes.fromhex(h) for h in hashes]
    except ValueError:
        return np.array(hashes, dtype=np.str_)
    if not raw or len({len(r) for r in raw}) != 1:
        return np.array(hashes, dtype=np.str_)
    return np.frombuffer(b"".join(raw), dtype=np.uint8).reshape(len(raw), -1)


def _unpack_hashes(stored: np.ndarray) -> tuple[str, ...]:
    if stored.dtype == np.uint8 and stored.ndim == 2:
        return tuple(row.tobytes().hex() for row in stored)
    return tuple(str(h) for h in stored.tolist())


class _Recorder:
    """Collects actions and hashes step by step into preallocated arrays."""

    def __init__(self, agents: Sequence[str], specs: Sequence[RobotSpec], max_steps: int) -> None:
        self.pws = tuple(a for a, s in zip(agents, specs, strict=True) if s.drive is Drive.PWS)
        self.holo = tuple(a for a, s in zip(agents, specs, strict=True) if s.drive is not Drive.PWS)
        self.pws_actions = np.zeros((max_steps, len(self.pws)), dtype=np.int8)
        self.holo_actions = np.zeros((max_steps, len(self.holo), 3), dtype=np.float64)
        self.hashes: list[str] = []
        self.steps = 0

    def add(self, actions: Mapping[str, Any], state_hash: str) -> None:
        k = self.steps
        if k >= len(self.pws_actions):  # a rules object whose match_steps undercounts: grow
            self.pws_actions = np.concatenate([self.pws_actions, np.zeros_like(self.pws_actions)])
            self.holo_actions = np.concatenate([self.holo_actions, np.zeros_like(self.holo_actions)])
        for j, agent in enumerate(self.pws):
            self.pws_actions[k, j] = int(actions[agent])
        for j, agent in enumerate(self.holo):
            self.holo_actions[k, j] = np.asarray(actions[agent], dtype=np.float64)
        self.hashes.append(state_hash)
        self.steps += 1

    def log(self, config: dict[str, Any], seed: int) -> MatchLog:
        n = self.steps
        return MatchLog(
            config=config,
            seed=seed,
            versions=package_versions(),
            pws_agents=self.pws,
            holonomic_agents=self.holo,
            pws_actions=self.pws_actions[:n].copy(),
            holonomic_actions=self.holo_actions[:n].copy(),
            hashes=tuple(self.hashes),
        )


# --- the result ----------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class MatchResult:
    """The outcome of one match.

    ``robots`` holds one dict per robot (home 0-4 then away 0-4) with keys ``agent``,
    ``team`` (name), ``side`` (``"home"``/``"away"``), ``number`` (0-4), ``role``,
    ``drive``, ``vision`` (link), ``observation`` (mode), ``distance`` (m driven),
    ``touches``, ``shots``, ``frames_corrupted`` (camera frames the link
    corrupted, the kick-off frame included) and ``dropout`` (that count over ``steps``).
    ``home_act_seconds``/``away_act_seconds`` are the wall-clock seconds spent in the
    team's ``act``; ``wall_time`` is the whole call.
    """

    home: str
    away: str
    seed: int
    home_goals: int
    away_goals: int
    home_status: Status
    away_status: Status
    forfeit: str | None
    error: str | None
    events: list[Event]
    robots: list[dict[str, Any]]
    steps: int
    wall_time: float
    home_uses_truth: bool
    away_uses_truth: bool
    home_marks: tuple[str, ...] = ()
    away_marks: tuple[str, ...] = ()
    home_act_seconds: float = 0.0
    away_act_seconds: float = 0.0
    noise: str = "clean"
    vision_path: str = "geometric"
    match_seconds: float = 0.0
    log: MatchLog | None = None

    @property
    def winner(self) -> str | None:
        """``"home"``, ``"away"`` or ``None`` (a draw, or both forfeited), after the forfeit rule."""
        if self.forfeit == "both":
            return None
        if self.forfeit in SIDES:
            return SIDES[1 - SIDES.index(self.forfeit)]
        if self.home_goals == self.away_goals:
            return None
        return "home" if self.home_goals > self.away_goals else "away"

    @property
    def uses_truth(self) -> dict[str, bool]:
        return {"home": self.home_uses_truth, "away": self.away_uses_truth}

    def status(self, side: str) -> Status:
        return self.home_status if side == "home" else self.away_status

    def summary(self) -> str:
        """One line: ``"Trackies 1-0 RMIT Raiders"`` plus statuses and forfeit when not OK."""
        text = f"{self.home} {self.home_goals}-{self.away_goals} {self.away}"
        if self.forfeit:
            text += f" (forfeit: {self.forfeit}; {self.home_status.value}/{self.away_status.value})"
        return text


# --- guarding a team ---------------------------------------------------------------------


class _TeamHang(BaseException):
    """Raised inside a hanging ``act`` by the watchdog. A BaseException, so a team's own
    ``except Exception`` cannot swallow it."""


@dataclass
class _Guard:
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

    def fault(self, status: Status, message: str) -> None:
        if self.status is Status.OK:
            self.status, self.error = status, message

    @property
    def hang_limit_s(self) -> float:
        return self.step_budget_s + self.overage_s

    def reset(self, seed: int) -> None:
        try:
            self.team.reset(seed)
        except Exception:
            self.fault(
                Status.ERROR, f"{self.side} team {self.team.name!r} reset() raised:\n{traceback.format_exc()}"
            )

    def act(self, observations: tuple[Any, ...], infos: tuple[Any, ...]) -> dict[str, Any] | None:
        """The team's actions as an env dict, or None after recording a fault."""
        start = time.perf_counter()
        self.running_since = start
        failure = None
        try:
            # Nested so that the watchdog's interrupt, wherever it lands before
            # running_since is cleared, is caught by the outer handler.
            try:
                out = self.team.act(observations, infos)
            except Exception:
                failure = traceback.format_exc()
            finally:
                self.running_since = None
        except _TeamHang:
            self.act_seconds += time.perf_counter() - start
            self.fault(
                Status.TIMEOUT,
                f"{self.side} team {self.team.name!r}: act() ran {self.hang_limit_s:.2f} s without returning "
                f"(step budget {self.step_budget_s:.4f} s + overage bank {self.overage_s:.2f} s): "
                "interrupted",
            )
            return None
        elapsed = time.perf_counter() - start
        self.act_seconds += elapsed
        if failure is not None:
            self.fault(Status.ERROR, f"{self.side} team {self.team.name!r} act() raised:\n{failure}")
            return None
        if elapsed > self.step_budget_s:
            self.overage_s -= elapsed - self.step_budget_s
            if self.overage_s < 0:
                self.fault(
                    Status.TIMEOUT,
                    f"{self.side} team {self.team.name!r}: act() took {elapsed:.3f} s at this step, over the "
                    f"{self.step_budget_s:.4f} s budget, and the per-match overage bank is spent",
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


class _Watchdog:
    """Interrupts an ``act`` that has run past its side's hang limit (SIGALRM, main thread only)."""

    def __init__(self, guards: Sequence[_Guard]) -> None:
        self.guards = guards
        self.active = False
        self._previous: Any = None

    def __enter__(self) -> _Watchdog:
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
                raise _TeamHang

    def __exit__(self, *exc: object) -> None:
        if self.active:
            signal.setitimer(signal.ITIMER_REAL, 0.0, 0.0)
            signal.signal(signal.SIGALRM, self._previous)
            self.active = False


# --- playing -------------------------------------------------------------------------------


def _team_seed(seed: int, side_index: int) -> int:
    """Each team's reset seed, derived from the match seed (never from hash() or a global RNG)."""
    return int(np.random.SeedSequence(seed, spawn_key=(side_index,)).generate_state(1)[0])


def _check_seed(seed: Any) -> int:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"play_match: seed must be an int >= 0, got {seed!r}")
    return int(seed)


def play_match(
    home: Team | str,
    away: Team | str,
    *,
    seed: int,
    rules: MatchRules | None = None,
    noise: str = "robocup97",
    vision_path: str = "geometric",
    record: bool = False,
    step_budget_s: float = DEFAULT_STEP_BUDGET_S,
    overage_s: float = DEFAULT_OVERAGE_S,
    progress: Callable[[int, int], None] | None = None,
    observation_options: Mapping[str, Any] | None = None,
) -> MatchResult:
    """Play one seeded match between two teams and report it; a faulty team forfeits.

    ``home``/``away``: :class:`Team` objects or references for
    :func:`robocup97.teams.load_team` (a bad reference raises
    :class:`robocup97.teams.TeamLoadError` before anything is played). Teams loaded
    here are closed here; a team object passed in is reset but left open for its owner.
    ``seed``: int >= 0; the env is reset with it and each team's ``reset`` seed is
    derived from it. ``rules``: :class:`robocup97.referee.MatchRules` (default: a full
    ten-minute match). ``noise``: transmission-noise profile of the vision link
    (``"robocup97"`` or ``"clean"``); ``vision_path``: ``"geometric"`` or ``"pixels"``
    for the ``state``/``blobs`` modes. ``step_budget_s``/``overage_s``: the time budget
    (module docstring). ``progress(step, total)`` is called every
    :data:`PROGRESS_EVERY` steps and at the end. ``observation_options`` are extra
    options for the observation modes (``vision_path`` is added to them).
    """
    from robocup97.referee import MatchRules

    seed = _check_seed(seed)
    rules = MatchRules() if rules is None else rules
    if not isinstance(rules, MatchRules):
        raise ValueError(f"play_match: rules must be a robocup97.MatchRules, got {rules!r}")
    for name, value in (("noise", noise), ("vision_path", vision_path)):
        if not isinstance(value, str):
            raise ValueError(f"play_match: {name} must be a name (str), got {value!r}")
    if progress is not None and not callable(progress):
        raise ValueError(f"play_match: progress must be callable(step, total) or None, got {progress!r}")
    if not (step_budget_s > 0 and math.isfinite(step_budget_s)):
        raise ValueError(f"play_match: step_budget_s must be a finite number > 0, got {step_budget_s!r}")
    if not overage_s >= 0:
        raise ValueError(f"play_match: overage_s must be >= 0, got {overage_s!r}")
    started = time.perf_counter()
    owned = [isinstance(t, str) for t in (home, away)]
    teams = [load_team(home)]
    try:
        teams.append(load_team(away))
    except Exception:
        _close(teams, owned)
        raise
    if teams[0] is teams[1]:
        raise ValueError(
            "play_match: home and away must be two team objects (each keeps its own match state)"
        )
    try:
        return _play(
            teams,
            seed,
            rules,
            noise,
            vision_path,
            record,
            step_budget_s,
            overage_s,
            progress,
            observation_options,
            started,
        )
    finally:
        _close(teams, owned)


def _close(teams: list[Team], owned: list[bool]) -> None:
    """Close the teams this module loaded (a caller's own team objects stay open)."""
    for team, own in zip(teams, owned, strict=False):
        if own:
            # A team that fails to clean up has still played its match.
            with contextlib.suppress(Exception):
                team.close()


def _play(
    teams: list[Team],
    seed: int,
    rules: MatchRules,
    noise: str,
    vision_path: str,
    record: bool,
    step_budget_s: float,
    overage_s: float,
    progress: Callable[[int, int], None] | None,
    observation_options: Mapping[str, Any] | None,
    started: float,
) -> MatchResult:
    from robocup97 import parallel_env

    lineups = [t.lineup() for t in teams]
    options = {**(observation_options or {}), "vision_path": vision_path}
    env = parallel_env(  # rich infos: teams read the events (kick-offs) and the score
        home=lineups[0],
        away=lineups[1],
        rules=rules,
        noise=noise,
        observation_options=options,
        info_mode="rich",
    )
    guards = [_Guard(side, team, step_budget_s, overage_s) for side, team in zip(SIDES, teams, strict=True)]
    for guard in guards:
        guard.agents = tuple(f"{guard.side}_{k}" for k in range(TEAM_SIZE))
    all_agents = guards[0].agents + guards[1].agents
    specs = lineups[0].robots + lineups[1].robots
    total = int(rules.match_steps)
    recorder = _Recorder(all_agents, specs, total) if record else None
    steps = 0
    try:
        observations, infos = env.reset(seed=seed)
        if recorder is not None:
            recorder.hashes.append(env.state_hash())
        for side_index, guard in enumerate(guards):
            guard.reset(_team_seed(seed, side_index))
        # Each side's five entries of the env's dicts, as a tuple, in one C call.
        views = [operator.itemgetter(*guard.agents) for guard in guards]
        with _Watchdog(guards):
            ok = Status.OK
            while env.agents and guards[0].status is ok and guards[1].status is ok:
                actions: dict[str, Any] = {}
                for guard, view in zip(guards, views):
                    got = guard.act(view(observations), view(infos))
                    if got is not None:
                        actions.update(got)
                if guards[0].status is not ok or guards[1].status is not ok:
                    break
                try:
                    observations, _, _, _, infos = env.step(actions)
                except ActionError as exc:
                    side = exc.agent.split("_", 1)[0] if isinstance(exc.agent, str) else ""
                    guard = guards[SIDES.index(side)] if side in SIDES else guards[0]
                    guard.fault(Status.INVALID, f"{guard.side} team {guard.team.name!r}: {exc}")
                    break
                steps += 1
                if recorder is not None:
                    recorder.add(actions, env.state_hash())
                if progress is not None and steps % PROGRESS_EVERY == 0:
                    progress(steps, total)
        if progress is not None:
            progress(steps, total)
        score = env.score
        stats = env.robot_stats()
        corrupted = stats["frames_corrupted"]
        events = list(env.events)
    finally:
        env.close()

    faulted = [g.side for g in guards if g.status is not Status.OK]
    forfeit = "both" if len(faulted) == 2 else (faulted[0] if faulted else None)
    errors = [g.error for g in guards if g.error]
    robots = []
    for j, agent in enumerate(all_agents):
        side_index, number = divmod(j, TEAM_SIZE)
        spec, mode = specs[j], lineups[side_index].observations[number]
        robots.append(
            {
                "agent": agent,
                "team": teams[side_index].name,
                "side": SIDES[side_index],
                "number": number,
                "role": spec.role.value,
                "drive": spec.drive.value,
                "vision": spec.vision.value,
                "observation": mode,
                "distance": float(stats["distance"][j]),
                "touches": int(stats["touches"][j]),
                "shots": int(stats["shots"][j]),
                "frames_corrupted": int(corrupted[j]),
                "dropout": float(corrupted[j] / steps) if steps else 0.0,
            }
        )
    log = None
    if recorder is not None:
        config = {
            "home": lineup_to_dict(lineups[0]),
            "away": lineup_to_dict(lineups[1]),
            "home_team": teams[0].name,
            "away_team": teams[1].name,
            "rules": rules_to_dict(rules),
            "noise": noise,
            "observation_options": options,
        }
        log = recorder.log(config, seed)
    return MatchResult(
        home=teams[0].name,
        away=teams[1].name,
        seed=seed,
        home_goals=int(score["home"]),
        away_goals=int(score["away"]),
        home_status=guards[0].status,
        away_status=guards[1].status,
        forfeit=forfeit,
        error="\n".join(errors) if errors else None,
        events=events,
        robots=robots,
        steps=steps,
        wall_time=time.perf_counter() - started,
        home_uses_truth=uses_truth(lineups[0]),
        away_uses_truth=uses_truth(lineups[1]),
        home_marks=tuple(teams[0].marks),
        away_marks=tuple(teams[1].marks),
        home_act_seconds=guards[0].act_seconds,
        away_act_seconds=guards[1].act_seconds,
        noise=noise,
        vision_path=vision_path,
        match_seconds=float(rules.match_seconds),
        log=log,
    )


# --- command line ----------------------------------------------------------------------------


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m robocup97.match HOME AWAY [--seed N] [--seconds S] ...``: play one match."""
    import argparse

    from robocup97.referee import MatchRules
    from robocup97.teams import TeamLoadError, available_teams

    parser = argparse.ArgumentParser(
        prog="python -m robocup97.match", description="Play one robocup97 match."
    )
    parser.add_argument(
        "home", nargs="?", help="team reference: short name, module:attr or path/file.py:attr"
    )
    parser.add_argument("away", nargs="?", help="team reference")
    parser.add_argument("--seed", type=int, default=0, help="match seed, an int >= 0 (default: %(default)s)")
    parser.add_argument("--seconds", type=float, default=600.0, help="playing time (default: %(default)s)")
    parser.add_argument("--noise", default="robocup97", help="link noise profile (default: %(default)s)")
    parser.add_argument("--vision", default="geometric", help="vision path: geometric or pixels")
    parser.add_argument("--record", metavar="LOG.npz", help="write the match log for robocup97.replay")
    parser.add_argument("--list", action="store_true", help="list the team short names and exit")
    args = parser.parse_args(argv)
    if args.list:
        print("\n".join(available_teams()))
        return 0
    if not (args.home and args.away):
        parser.error("give HOME and AWAY team references (or --list)")
    try:
        result = play_match(
            args.home,
            args.away,
            seed=args.seed,
            rules=MatchRules(match_seconds=args.seconds),
            noise=args.noise,
            vision_path=args.vision,
            record=args.record is not None,
        )
    except (TeamLoadError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(result.summary())
    for side in SIDES:
        marks = getattr(result, f"{side}_marks") + (("truth",) if result.uses_truth[side] else ())
        note = f" [{', '.join(marks)}]" if marks else ""
        print(f"  {side}: {getattr(result, side)} {result.status(side).value}{note}")
    for event in result.events:
        if event.kind == "goal":
            own = " (own goal)" if event.own_goal else ""
            print(f"  {event.time:6.1f} s  goal for {event.team} by {event.robot}{own}")
    if result.error:
        print(result.error, file=sys.stderr)
    if args.record:
        result.log.save(args.record)
        print(f"log written to {args.record}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
