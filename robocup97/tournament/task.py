"""One match of a tournament: the task a worker is given, its seed, and the record it sends back.

A :class:`MatchTask` is plain data (picklable for worker processes and Dask); a worker
plays it with :func:`play_task` and returns a *record*, a JSON-able dict that
:func:`robocup97.tournament.results.tables` turns into table rows and the results folder keeps
(:mod:`robocup97.tournament.store`).
"""

from __future__ import annotations

import time
import traceback
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from robocup97.errors import describe
from robocup97.match import isolate, play_match
from robocup97.match.isolate import Death, marker
from robocup97.teams import TeamLoadError
from robocup97.tournament.results import RECORD_FORMAT, SIDES
from robocup97.tournament.schedule import MatchSettings


class LogNotWritten(OSError):
    """A match was played but its log could not be written (raised by :func:`play_task`)."""


@dataclass(frozen=True)
class MatchTask:
    """Everything a worker needs to play one match (picklable; no live objects)."""

    fixture: int
    replay: int
    seed: int
    #: The team references the worker loads (a relative team file made absolute).
    home: str
    away: str
    settings: MatchSettings
    date: str | None = None
    stage: str = ""
    #: Where to write the match log (None: keep none).
    log_path: str | None = None
    #: The references as written in the schedule, for the tables (empty: as ``home``/``away``).
    home_spec: str = ""
    away_spec: str = ""
    #: The teams' own names, as found when the schedule was checked (for a match that ends
    #: before the teams are built; empty: unknown).
    home_name: str = ""
    away_name: str = ""


def match_seed(root_seed: int, fixture: int, replay: int) -> int:
    """The seed of one match: 63 bits drawn from ``SeedSequence(root_seed, spawn_key=(fixture, replay))``."""
    state = np.random.SeedSequence(root_seed, spawn_key=(fixture, replay)).generate_state(1, dtype=np.uint64)
    return int(state[0] >> np.uint64(1))  # fits a signed 64-bit column


def play_match_default(task: MatchTask, **options: Any) -> Any:
    """Play ``task`` with the match room's :func:`robocup97.match.play_match` (``options``: more of
    its keywords, e.g. ``overage_s``; ``functools.partial`` of this is a picklable ``play``)."""
    s = task.settings
    return play_match(
        task.home,
        task.away,
        seed=task.seed,
        rules=s.rules(),
        noise=s.noise,
        vision_path=s.vision,
        record=task.log_path is not None,
        **options,
    )


def play_task(task: MatchTask, play: Callable[[MatchTask], Any] | None = None) -> dict[str, Any]:
    """Play one match and return its record (a JSON-able dict, see :mod:`robocup97.tournament.results`).

    A fault the match room does not turn into a team status (for example a team that
    cannot even be built) still gives a record: both teams ERROR, the match forfeited
    by both, 0-0, with the traceback kept. The tournament goes on.
    """
    start, cpu_start = time.perf_counter(), time.process_time()
    try:
        result = (play or play_match_default)(task)
    except marker().team_faults as exc:
        record = _record(task, None, time.perf_counter() - start, traceback.format_exc())
        side = _side_of(task, exc)
        if side is not None:  # one team could not be built: it alone forfeits
            record |= {f"{side}_status": "ERROR", f"{_other(side)}_status": "OK", "forfeit": side}
    else:
        if task.log_path is not None and getattr(result, "log", None) is not None:
            try:
                result.log.save(task.log_path)  # atomic: a killed run never leaves half a log
            except OSError as exc:  # a full disk: the run stops (the match is played again on resume)
                raise LogNotWritten(f"could not write {task.log_path} ({describe(exc)})") from None
        record = _record(
            task, result, getattr(result, "wall_time", None) or time.perf_counter() - start, None
        )
    # CPU time of this process (all its threads): on a busy machine, what the match cost
    # regardless of how long it waited for a core.
    record["cpu_time"] = time.process_time() - cpu_start
    return record


def play_task_supervised(task: MatchTask, play: Callable[[MatchTask], Any] | None = None) -> dict[str, Any]:
    """:func:`play_task` in this thread's supervised match process (:mod:`robocup97.match.isolate`).

    A team that kills or hangs the match process forfeits (:func:`death_record`); a death
    that no team is to blame for raises :class:`~robocup97.match.isolate.ChildDied`.
    """
    start = time.perf_counter()
    try:
        return isolate.call(play_task, task, play)
    except isolate.ChildDied as exc:
        if exc.death.side is None:
            raise
        return death_record(task, exc.death, time.perf_counter() - start)


def death_record(task: MatchTask, death: Death, wall_time: float) -> dict[str, Any]:
    """The record of a match whose process a team killed (it crashed) or hung (it was killed):
    that team forfeits, ``TIMEOUT`` for a hang and ``ERROR`` for a crash; the opponent is ``OK``."""
    side = death.side
    assert side in SIDES, death
    names = death.names or (
        task.home_name or task.home_spec or task.home,
        task.away_name or task.away_spec or task.away,
    )
    name = names[SIDES.index(side)]
    if death.hung:
        status = "TIMEOUT"
        text = (
            f"{side} team {name!r}: its {death.doing} did not return for {death.silent_s:.1f} s (past its "
            f"time limit) and could not be interrupted, so its match process was killed at step {death.step}"
        )
    else:
        status = "ERROR"
        cause = (
            "os._exit or a fatal error in native code"
            if (death.returncode or 0) >= 0
            else "a crash or a kill"
        )
        text = (
            f"{side} team {name!r} crashed: the match process {death.how()} ({cause}) during its "
            f"{death.doing} at step {death.step}"
        )
    record = _record(task, None, wall_time, text)
    return record | {
        "home_name": names[0],
        "away_name": names[1],
        "home_goals": death.score[0],
        "away_goals": death.score[1],
        "home_status": status if side == "home" else "OK",
        "away_status": status if side == "away" else "OK",
        "forfeit": side,
        "steps": death.step,
    }


def _side_of(task: MatchTask, exc: BaseException) -> str | None:
    """The side whose team reference a :class:`~robocup97.teams.TeamLoadError` names, if one."""
    if not isinstance(exc, TeamLoadError) or task.home == task.away:
        return None
    return "home" if exc.reference == task.home else "away" if exc.reference == task.away else None


def _other(side: str) -> str:
    return SIDES[1 - SIDES.index(side)]


def _value(x: Any) -> Any:
    """An enum's value (EventKind, Status are str enums: ``str()`` would give ``EventKind.GOAL``)."""
    return getattr(x, "value", x)


def _event_dict(e: Any) -> dict[str, Any]:
    return {
        "step": int(e.step),
        "time": float(e.time),
        "kind": str(_value(e.kind)),
        "team": None if e.team is None else str(_value(e.team)),
        "robot": e.robot,
        "own_goal": bool(e.own_goal),
        "last_touch": e.last_touch,
        "last_touch_own_goal": bool(e.last_touch_own_goal),
    }


def _robot_dict(stats: Mapping[str, Any]) -> dict[str, Any]:
    return {
        "robot": str(stats["agent"]),
        "role": str(_value(stats["role"])),
        "distance": float(stats["distance"]),
        "touches": int(stats["touches"]),
        "shots": int(stats["shots"]),
        "frames_corrupted": int(stats.get("frames_corrupted", 0)),
    }


def _record(task: MatchTask, result: Any, wall_time: float, crash: str | None) -> dict[str, Any]:
    """The JSON-able record of one match from a :class:`robocup97.match.MatchResult` (None: a crash)."""
    base = {
        "format": RECORD_FORMAT,
        "fixture": task.fixture,
        "replay": task.replay,
        "seed": task.seed,
        "home": task.home_spec or task.home,
        "away": task.away_spec or task.away,
        "date": task.date,
        "stage": task.stage,
        "wall_time": float(wall_time),
    }
    if result is None:
        return base | {
            # No team object was built to ask: the names found when the schedule was checked,
            # else the references.
            "home_name": task.home_name or base["home"],
            "away_name": task.away_name or base["away"],
            "home_marks": [],
            "away_marks": [],
            "home_goals": 0,
            "away_goals": 0,
            "home_own_goals": 0,
            "away_own_goals": 0,
            "home_own_goals_last_touch": 0,
            "away_own_goals_last_touch": 0,
            "home_status": "ERROR",
            "away_status": "ERROR",
            "forfeit": "both",
            "error": crash,
            "home_dropout": 0.0,
            "away_dropout": 0.0,
            "steps": 0,
            "events": [],
            "robots": [],
        }
    events = [_event_dict(e) for e in result.events]
    robots = [_robot_dict(r) for r in result.robots]
    steps = int(result.steps)
    own, own_last_touch = (
        {s: sum(1 for e in events if e["kind"] == "goal" and e["team"] == s and e[key]) for s in SIDES}
        for key in ("own_goal", "last_touch_own_goal")
    )
    dropout = {
        s: float(np.mean([b["frames_corrupted"] for b in robots if b["robot"].startswith(f"{s}_")] or [0]))
        / max(steps, 1)
        for s in SIDES
    }
    marks = {s: [str(m) for m in getattr(result, f"{s}_marks", ())] for s in SIDES}
    for s in SIDES:
        if getattr(result, f"{s}_uses_truth", False) and "truth" not in marks[s]:
            marks[s].append("truth")
    return base | {
        "home_name": str(result.home),
        "away_name": str(result.away),
        "home_marks": marks["home"],
        "away_marks": marks["away"],
        "home_goals": int(result.home_goals),
        "away_goals": int(result.away_goals),
        "home_own_goals": own["home"],
        "away_own_goals": own["away"],
        "home_own_goals_last_touch": own_last_touch["home"],
        "away_own_goals_last_touch": own_last_touch["away"],
        "home_status": str(_value(result.home_status)),
        "away_status": str(_value(result.away_status)),
        "forfeit": result.forfeit or "none",
        "error": None if result.error is None else str(result.error),
        "home_dropout": dropout["home"],
        "away_dropout": dropout["away"],
        "steps": steps,
        "events": events,
        "robots": robots,
    }
