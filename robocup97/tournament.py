"""The tournament runner: a schedule -> seeded matches (here, in local processes or on Dask) -> tables.

``python -m robocup97.tournament`` with no arguments replays the Trackies' RoboCup-97
matches (``tournaments/robocup97.toml``, the paper's Table 1) once and prints the
simulated scores beside the 1997 ones. ``--help`` lists the options.

From Python::

    from robocup97.tournament import run
    res = run("robocup97", replays=20, seed=1, workers=2)
    res.matches, res.events, res.robots     # pandas DataFrames, see robocup97.results
    print(res.summary())

Determinism: the match of fixture ``f`` in replay ``r`` is seeded from
``numpy.random.SeedSequence(root_seed, spawn_key=(f, r))`` and nothing else, so the
tables are the same whichever worker played which match, in whatever order (only the
``wall_time`` and ``cpu_time`` columns differ between runs).
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import datetime as dt
import importlib.metadata
import math
import multiprocessing
import platform
import sys
import time
import traceback
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from tqdm import tqdm

from robocup97 import results as res_mod
from robocup97 import schedule as sched_mod
from robocup97.results import SIDES, ResultsFolder
from robocup97.schedule import Fixture, MatchSettings, Schedule

#: The schedule run when none is named.
DEFAULT_SCHEDULE = "robocup97"
#: Distributions whose versions go into the manifest.
VERSIONED = (
    "robocup97",
    "numpy",
    "pymunk",
    "pettingzoo",
    "gymnasium",
    "pandas",
    "pyarrow",
    "opencv-python-headless",
    "numba",
    "dask",
    "distributed",
    "tqdm",
)
#: Manifest entries that must match for a run to resume into an existing results folder.
IDENTITY_KEYS = ("schedule_text", "root_seed", "settings", "logs")
#: Bootstrap resamples of each summary interval.
BOOTSTRAP_RESAMPLES = 2000
#: spawn_key component of the summary's bootstrap generator (apart from any match seed's replay index).
SUMMARY_STREAM = 2**32


# --- one match ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class MatchTask:
    """Everything a worker needs to play one match (picklable; no live objects)."""

    fixture: int
    replay: int
    seed: int
    home: str
    away: str
    settings: MatchSettings
    date: str | None = None
    stage: str = ""
    #: Where to write the match log (None: keep none).
    log_path: str | None = None


def match_seed(root_seed: int, fixture: int, replay: int) -> int:
    """The seed of one match: 63 bits drawn from ``SeedSequence(root_seed, spawn_key=(fixture, replay))``."""
    state = np.random.SeedSequence(root_seed, spawn_key=(fixture, replay)).generate_state(1, dtype=np.uint64)
    return int(state[0] >> np.uint64(1))  # fits a signed 64-bit column


def play_match_default(task: MatchTask) -> Any:
    """Play ``task`` with the match room's :func:`robocup97.match.play_match`."""
    from robocup97.match import play_match
    from robocup97.referee import MatchRules

    s = task.settings
    return play_match(
        task.home,
        task.away,
        seed=task.seed,
        rules=MatchRules(match_seconds=s.match_seconds, halves=s.halves),
        noise=s.noise,
        vision_path=s.vision,
        record=task.log_path is not None,
    )


def play_task(task: MatchTask, play: Callable[[MatchTask], Any] | None = None) -> dict[str, Any]:
    """Play one match and return its record (a JSON-able dict, see :mod:`robocup97.results`).

    A fault the match room does not turn into a team status (for example a team that
    cannot even be built) still gives a record: both teams ERROR, the match forfeited
    by both, 0-0, with the traceback kept. The tournament goes on.
    """
    start, cpu_start = time.perf_counter(), time.process_time()
    try:
        result = (play or play_match_default)(task)
    except Exception:
        record = _record(task, None, time.perf_counter() - start, traceback.format_exc())
    else:
        if task.log_path is not None and getattr(result, "log", None) is not None:
            # Atomic, like every results file: a killed run never leaves half a log.
            res_mod.atomic_write(task.log_path, result.log.save)
        record = _record(
            task, result, getattr(result, "wall_time", None) or time.perf_counter() - start, None
        )
    # CPU time of this process (all its threads): on a busy machine, what the match cost
    # regardless of how long it waited for a core.
    record["cpu_time"] = time.process_time() - cpu_start
    return record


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
        "fixture": task.fixture,
        "replay": task.replay,
        "seed": task.seed,
        "home": task.home,
        "away": task.away,
        "date": task.date,
        "stage": task.stage,
        "wall_time": float(wall_time),
    }
    if result is None:
        return base | {
            "home_goals": 0,
            "away_goals": 0,
            "home_own_goals": 0,
            "away_own_goals": 0,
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
    own = {
        s: sum(1 for e in events if e["kind"] == "goal" and e["team"] == s and e["own_goal"]) for s in SIDES
    }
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


# --- the run ---------------------------------------------------------------------------------------


@dataclass
class TournamentResult:
    """A finished run: the schedule, the three tables and the views printed by the CLI."""

    schedule: Schedule
    root_seed: int
    replays: int
    matches: pd.DataFrame
    events: pd.DataFrame
    robots: pd.DataFrame
    out: Path | None = None
    #: Matches played by this call (the rest came from the results folder).
    played: int = 0
    elapsed: float = 0.0
    extra: dict[str, Any] = field(default_factory=dict)

    def table1(self, replay: int = 0) -> pd.DataFrame:
        """One replay of the schedule in the shape of the paper's Table 1 (home team first)."""
        return table1(self, replay)

    def summary(self) -> pd.DataFrame:
        """Per fixture over all replays: W/D/L %, goals for/against with 95% intervals, own goals, 1997."""
        return summary(self)

    def standings(self) -> pd.DataFrame:
        """The league table over every match played: points, goals, forfeits per team."""
        return standings(self)


def _manifest(
    schedule: Schedule,
    root_seed: int,
    replays: int,
    tasks: Sequence[MatchTask],
    logs: bool,
    command: Sequence[str] | None,
) -> dict[str, Any]:
    versions = {"python": platform.python_version()}
    for dist in VERSIONED:
        try:
            versions[dist] = importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            versions[dist] = None
    return {
        "format": 1,
        "schedule": {"name": schedule.name, "source": schedule.source},
        "schedule_text": schedule.text,
        "root_seed": root_seed,
        "settings": asdict(schedule.settings),
        "logs": logs,
        "replays": replays,
        "matches": [
            {"fixture": t.fixture, "replay": t.replay, "seed": t.seed, "home": t.home, "away": t.away}
            for t in tasks
        ],
        "versions": versions,
        "command": list(command) if command is not None else list(sys.argv),
        "written": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
    }


def _check_count(name: str, value: Any, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def run(
    schedule: Schedule | str | Path = DEFAULT_SCHEDULE,
    *,
    replays: int = 1,
    seed: int = 0,
    workers: int = 1,
    scheduler: Any = None,
    out: str | Path | None = None,
    vision: str | None = None,
    noise: str | None = None,
    match_seconds: float | None = None,
    logs: bool = False,
    progress: bool | None = False,
    play: Callable[[MatchTask], Any] | None = None,
    command: Sequence[str] | None = None,
) -> TournamentResult:
    """Play every fixture of ``schedule`` ``replays`` times and return the tables.

    ``schedule``: a :class:`Schedule`, a path to a TOML file, or a shipped schedule's name.
    ``seed``: the root seed (int >= 0). ``workers``: local processes (1 plays in this
    process). ``scheduler``: a Dask distributed scheduler address (``"tcp://host:8786"``) or
    a ``distributed.Client``; the matches are mapped over its workers (which must have
    robocup97 installed). ``out``: a results folder (written atomically; an existing folder
    of the same run is resumed: only missing matches are played). ``vision``, ``noise``,
    ``match_seconds``: override the schedule's settings. ``logs``: keep each match's log
    under ``out/logs/`` for :mod:`robocup97.replay`. ``progress``: a progress bar on stderr
    (``None``: only when stderr is a terminal). ``play``: the function playing one
    :class:`MatchTask` (default :func:`play_match_default`; must be picklable for workers).
    """
    sched = schedule if isinstance(schedule, Schedule) else sched_mod.load(schedule)
    sched = sched.with_settings(vision=vision, noise=noise, match_seconds=match_seconds)
    replays = _check_count("replays", replays, 1)
    seed = _check_count("seed", seed, 0)
    workers = _check_count("workers", workers, 1)
    if logs and out is None:
        raise ValueError("logs=True needs an out folder to keep the logs in")

    folder = ResultsFolder(out) if out is not None else None
    tasks = [
        MatchTask(
            f.index,
            r,
            match_seed(seed, f.index, r),
            f.home,
            f.away,
            sched.settings,
            f.date.isoformat() if f.date else None,
            f.stage,
            str(folder.root / "logs" / f"f{f.index:04d}-r{r:05d}.npz") if (folder and logs) else None,
        )
        for r in range(replays)
        for f in sched.fixtures
    ]
    records: dict[tuple[int, int], dict[str, Any]] = {}
    if folder is not None:
        folder.open(_manifest(sched, seed, replays, tasks, logs, command), IDENTITY_KEYS)
        if logs:
            (folder.root / "logs").mkdir(exist_ok=True)
        wanted = {(t.fixture, t.replay) for t in tasks}
        for key in sorted(folder.done() & wanted):
            rec = folder.load_record(*key)
            if rec.get("seed") != match_seed(seed, *key):
                raise res_mod.ResultsFolderError(
                    f"{folder.record_path(*key)}: seed {rec.get('seed')!r} is not this run's "
                    f"{match_seed(seed, *key)}; the folder was changed by hand or by another run"
                )
            records[key] = rec
    pending = [t for t in tasks if (t.fixture, t.replay) not in records]

    start = time.perf_counter()
    bar = tqdm(
        total=len(tasks),
        initial=len(records),
        unit="match",
        desc=Path(sched.source.removeprefix("shipped:")).stem,  # "robocup97", "my_league"
        disable=(None if progress is None else not progress),
        dynamic_ncols=True,
    )
    try:
        for rec in _execute(pending, play, workers, scheduler):
            if folder is not None:
                folder.save_record(rec)
            records[(rec["fixture"], rec["replay"])] = rec
            bar.update(1)
    finally:
        bar.close()
    elapsed = time.perf_counter() - start

    frames = res_mod.tables(
        records.values(), teams=sched.teams(), stages=tuple(dict.fromkeys(f.stage for f in sched.fixtures))
    )
    if folder is not None:
        folder.write_tables(frames)
    return TournamentResult(
        sched,
        seed,
        replays,
        frames["matches"],
        frames["events"],
        frames["robots"],
        folder.root if folder else None,
        len(pending),
        elapsed,
    )


def _execute(
    tasks: Sequence[MatchTask], play: Callable[[MatchTask], Any] | None, workers: int, scheduler: Any
) -> Iterable[dict[str, Any]]:
    """Records of ``tasks`` as they finish: in this process, in a process pool, or on Dask."""
    if not tasks:
        return
    if scheduler is not None:
        yield from _execute_dask(tasks, play, scheduler)
    elif workers == 1:
        for t in tasks:
            yield play_task(t, play)
    else:
        # spawn: a clean interpreter per worker (no inherited threads or locks from the parent).
        ctx = multiprocessing.get_context("spawn")
        with cf.ProcessPoolExecutor(max_workers=min(workers, len(tasks)), mp_context=ctx) as pool:
            futures = [pool.submit(play_task, t, play) for t in tasks]
            try:
                for fut in cf.as_completed(futures):
                    yield fut.result()
            finally:
                for fut in futures:
                    fut.cancel()


def _execute_dask(
    tasks: Sequence[MatchTask], play: Callable[[MatchTask], Any] | None, scheduler: Any
) -> Iterable[dict[str, Any]]:
    from distributed import Client, as_completed

    own = not isinstance(scheduler, Client)
    client = Client(scheduler, set_as_default=False) if own else scheduler
    try:
        futures = client.map(play_task, list(tasks), play=play, pure=False)
        try:
            for fut in as_completed(futures, loop=client.loop):
                yield fut.result()
        finally:
            client.cancel(futures)
    finally:
        if own:
            client.close()


# --- views -----------------------------------------------------------------------------------------


def _fixture(res: TournamentResult, index: int) -> Fixture:
    return res.schedule.fixtures[index]


def _date_text(d: dt.date | None) -> str:
    return f"{d.day} {d.strftime('%B')}" if d else ""


def scorers(events: pd.DataFrame, teams: tuple[str, str]) -> str:
    """Goal scorers of one match: ``12' Trackies 3`` per goal (minute, scorer's team, robot number).

    An own goal names the robot that put the ball into its own goal, marked ``(own goal)``.
    """
    parts = []
    for e in events[events["kind"] == "goal"].itertuples():
        robot = str(e.robot) if isinstance(e.robot, str) else "?"
        side, _, number = robot.partition("_")
        scorer_team = teams[SIDES.index(side)] if side in SIDES else "?"
        parts.append(f"{e.minute}' {scorer_team} {number}" + (" (own goal)" if e.own_goal else ""))
    return ", ".join(parts)


_RESULT_WORDS = {"W": "win", "D": "draw", "L": "loss"}


def table1(res: TournamentResult, replay: int = 0) -> pd.DataFrame:
    """The paper's Table 1 shape, home team first: date, stage, opponent, simulated and 1997 scores
    and results, the simulated goal scorers (own goals marked) and any forfeit.

    Columns with nothing to show (no dates, no 1997 results in the schedule) are left out.
    """
    m = res.matches[res.matches["replay"] == replay]
    rows = []
    for row in m.itertuples():
        f = _fixture(res, int(row.fixture))
        ev = res.events[(res.events["fixture"] == row.fixture) & (res.events["replay"] == replay)]
        names = (str(row.home_name), str(row.away_name))
        p = f.played_1997
        own_1997 = []
        if p and p.home_own_goals:
            own_1997.append(f"{p.home_own_goals} own goal{'s' * (p.home_own_goals > 1)} by {names[1]}")
        if p and p.away_own_goals:
            own_1997.append(f"{p.away_own_goals} own goal{'s' * (p.away_own_goals > 1)} by {names[0]}")
        rows.append(
            {
                "date": _date_text(f.date),
                "stage": f.stage,
                "team": names[0],
                "opponent": names[1],
                "simulated": f"{row.home_goals}-{row.away_goals}",
                "result": _RESULT_WORDS[row.result],
                "1997": p.score if p else "",
                "1997 result": _RESULT_WORDS[p.result] if p else "",
                "1997 own goals": ", ".join(own_1997),
                "simulated scorers": scorers(ev, names) or "-",
                "forfeit": ""
                if row.forfeit == "none"
                else f"{row.forfeit} ({row.home_status}/{row.away_status})",
            }
        )
    table = pd.DataFrame(rows)
    keep = [
        c for c in table.columns if c in ("team", "opponent", "simulated", "result") or (table[c] != "").any()
    ]
    if any(f.played_1997 for f in res.schedule.fixtures):
        keep = [c for c in table.columns if c in keep or c.startswith("1997")]
    return table[keep]


def _interval(values: np.ndarray, rng: np.random.Generator) -> tuple[float, float, float]:
    """Mean and its 95% percentile-bootstrap interval (NaN bounds for fewer than two values).

    A bootstrap, not a normal interval: goal counts are small, skewed integers, and a
    normal interval of a mean of 0s and 1s would reach below zero.
    """
    n = len(values)
    mean = float(values.mean()) if n else math.nan
    if n < 2:
        return mean, math.nan, math.nan
    means = values[rng.integers(0, n, size=(BOOTSTRAP_RESAMPLES, n))].mean(axis=1)
    lo, hi = np.quantile(means, [0.025, 0.975])
    return mean, float(lo), float(hi)


def summary(res: TournamentResult) -> pd.DataFrame:
    """Per fixture over the replays, from the home team's side, and where the 1997 result falls.

    Columns: ``win %``/``draw %``/``loss %`` (after the forfeit rule); ``goals for`` and
    ``goals against`` (means) with ``gf lo95``/``gf hi95``, ``ga lo95``/``ga hi95`` (95%
    percentile-bootstrap intervals of the mean, resampled with a generator seeded from the
    root seed and the fixture, so a summary is reproducible); ``own-goal share`` (own goals
    over all goals of the fixture); ``forfeits`` (matches with a forfeit); and, for a
    fixture with a 1997 result, ``1997`` (its score), ``p_1997_result`` (share of replays
    with the 1997 W/D/L), ``p_1997_score`` (with the 1997 score) and ``gd_1997_percentile``
    (mid-rank percentile of the 1997 goal difference among the simulated ones: 50 = typical
    of the simulation, near 0 or 100 = rare in it, one way or the other).
    """
    rows = []
    for f in res.schedule.fixtures:
        m = res.matches[res.matches["fixture"] == f.index]
        rng = np.random.default_rng(
            np.random.SeedSequence(res.root_seed, spawn_key=(f.index, SUMMARY_STREAM))
        )
        gf = m["home_goals"].to_numpy(dtype=float)
        ga = m["away_goals"].to_numpy(dtype=float)
        n = len(m)
        gf_mean, gf_lo, gf_hi = _interval(gf, rng)
        ga_mean, ga_lo, ga_hi = _interval(ga, rng)
        goals = gf.sum() + ga.sum()
        own = float(m["home_own_goals"].sum() + m["away_own_goals"].sum())
        names = (str(m["home_name"].iloc[0]), str(m["away_name"].iloc[0])) if n else (f.home, f.away)
        row = {
            "fixture": f.index,
            "date": _date_text(f.date),
            "stage": f.stage,
            "team": names[0],
            "opponent": names[1],
            "replays": n,
            "win %": 100.0 * float((m["result"] == "W").mean()) if n else math.nan,
            "draw %": 100.0 * float((m["result"] == "D").mean()) if n else math.nan,
            "loss %": 100.0 * float((m["result"] == "L").mean()) if n else math.nan,
            "goals for": gf_mean,
            "gf lo95": gf_lo,
            "gf hi95": gf_hi,
            "goals against": ga_mean,
            "ga lo95": ga_lo,
            "ga hi95": ga_hi,
            "own-goal share": own / goals if goals else math.nan,
            "forfeits": int((m["forfeit"] != "none").sum()),
            "1997": "",
            "p_1997_result": math.nan,
            "p_1997_score": math.nan,
            "gd_1997_percentile": math.nan,
        }
        p = f.played_1997
        if p is not None and n:
            gd = gf - ga
            actual = p.home_goals - p.away_goals
            row |= {
                "1997": p.score,
                "p_1997_result": float((m["result"] == p.result).mean()),
                "p_1997_score": float(((gf == p.home_goals) & (ga == p.away_goals)).mean()),
                "gd_1997_percentile": 100.0 * float(((gd < actual).sum() + 0.5 * (gd == actual).sum()) / n),
            }
        rows.append(row)
    return pd.DataFrame(rows)


#: League points for a win and a draw (the three-point rule; FIFA's since 1994).
POINTS_WIN, POINTS_DRAW = 3, 1


def standings(res: TournamentResult) -> pd.DataFrame:
    """One row per team over every match of every replay, best first.

    ``played``, ``won``/``drawn``/``lost`` (after the forfeit rule), ``goals_for``,
    ``goals_against``, ``goal_diff``, ``points`` (3 a win, 1 a draw), ``points_per_match``,
    ``forfeits`` (matches the team forfeited). Sorted by points, goal difference, goals for,
    then name.
    """
    m = res.matches
    sides = []
    for side, other, win in (("home", "away", "W"), ("away", "home", "L")):
        lose = "L" if win == "W" else "W"
        sides.append(
            pd.DataFrame(
                {
                    "team": m[f"{side}_name"].astype(str).to_numpy(),
                    # A match both sides forfeit is lost by both (match room's forfeit rule).
                    "won": ((m["result"] == win) & (m["forfeit"] != "both")).to_numpy(),
                    "drawn": (m["result"] == "D").to_numpy(),
                    "lost": ((m["result"] == lose) | (m["forfeit"] == "both")).to_numpy(),
                    "goals_for": m[f"{side}_goals"].astype(int).to_numpy(),
                    "goals_against": m[f"{other}_goals"].astype(int).to_numpy(),
                    "forfeits": m["forfeit"].isin([side, "both"]).to_numpy(),
                }
            )
        )
    rows = pd.concat(sides, ignore_index=True)
    table = rows.groupby("team", sort=False).agg(
        played=("won", "size"),
        won=("won", "sum"),
        drawn=("drawn", "sum"),
        lost=("lost", "sum"),
        goals_for=("goals_for", "sum"),
        goals_against=("goals_against", "sum"),
        forfeits=("forfeits", "sum"),
    )
    table = table.astype("int64")
    table["goal_diff"] = table["goals_for"] - table["goals_against"]
    table["points"] = POINTS_WIN * table["won"] + POINTS_DRAW * table["drawn"]
    table["points_per_match"] = table["points"] / table["played"]
    table = table.reset_index().sort_values(
        ["points", "goal_diff", "goals_for", "team"], ascending=[False, False, False, True], kind="stable"
    )
    columns = [
        "team",
        "played",
        "won",
        "drawn",
        "lost",
        "goals_for",
        "goals_against",
        "goal_diff",
        "points",
        "points_per_match",
        "forfeits",
    ]
    return table[columns].reset_index(drop=True)


def summary_view(summary_frame: pd.DataFrame) -> pd.DataFrame:
    """The summary for reading: intervals as ``0.40 [0.20, 0.65]``, percentages rounded."""
    s = summary_frame

    def ci(mean: str, lo: str, hi: str) -> pd.Series:
        return pd.Series(
            [
                f"{m:.2f}" + ("" if pd.isna(a) else f" [{a:.2f}, {b:.2f}]")
                for m, a, b in zip(s[mean], s[lo], s[hi], strict=True)
            ]
        )

    view = pd.DataFrame(
        {
            "date": s["date"],
            "stage": s["stage"],
            "opponent": s["opponent"],
            "n": s["replays"],
            "W/D/L %": [
                f"{w:.0f}/{d:.0f}/{lo:.0f}"
                for w, d, lo in zip(s["win %"], s["draw %"], s["loss %"], strict=True)
            ],
            "goals for [95%]": ci("goals for", "gf lo95", "gf hi95"),
            "against [95%]": ci("goals against", "ga lo95", "ga hi95"),
            "own goals %": [("" if pd.isna(v) else f"{100 * v:.0f}") for v in s["own-goal share"]],
            "forfeits": s["forfeits"],
            "1997": s["1997"],
            "P(1997 result) %": [("" if pd.isna(v) else f"{100 * v:.0f}") for v in s["p_1997_result"]],
            "P(1997 score) %": [("" if pd.isna(v) else f"{100 * v:.0f}") for v in s["p_1997_score"]],
            "1997 GD percentile": [("" if pd.isna(v) else f"{v:.0f}") for v in s["gd_1997_percentile"]],
        }
    )
    keep = [c for c in view.columns if not (view[c].astype(str) == "").all()]
    return view[keep]


def plot(res: TournamentResult, path: str | Path | None = None) -> Any:
    """A figure of the replays beside 1997 (matplotlib): per fixture, the home team's W/D/L
    shares and the goals for and against (means with 95% intervals, the 1997 score marked).

    Returns the matplotlib figure; with ``path`` it is also saved there (PNG).
    """
    import matplotlib

    if path is not None:
        matplotlib.use("Agg")  # a file needs no screen
    import matplotlib.pyplot as plt

    s = res.summary()
    labels = [
        f"{d}, {st}\n{o}" if d else f"{st}\n{o}"
        for d, st, o in zip(s["date"], s["stage"], s["opponent"], strict=True)
    ]
    y = np.arange(len(s))[::-1]
    fig, (ax_res, ax_goals) = plt.subplots(1, 2, figsize=(11, 1.1 * len(s) + 1.6), sharey=True)
    left = np.zeros(len(s))
    for column, colour, word in (
        ("win %", "#2e8b57", "win"),
        ("draw %", "#b0b0b0", "draw"),
        ("loss %", "#c0392b", "loss"),
    ):
        ax_res.barh(y, s[column], left=left, color=colour, label=word, height=0.6)
        left += s[column].to_numpy()
    for yk, score_1997 in zip(y, s["1997"], strict=True):
        if score_1997:
            word = _RESULT_WORDS[_result_of_score(score_1997)]
            ax_res.text(101, yk, f"1997: {score_1997} {word}", va="center", fontsize=9)
    ax_res.set_xlim(0, 135)
    ax_res.set_xlabel(f"share of {int(s['replays'].max())} replays (%), home team's result")
    ax_res.set_yticks(y, labels)
    ax_res.legend(loc="lower right", fontsize=8, ncols=3)
    for offset, (mean, lo, hi, colour, word) in zip(
        (0.12, -0.12),
        (
            ("goals for", "gf lo95", "gf hi95", "#1f77b4", "goals for"),
            ("goals against", "ga lo95", "ga hi95", "#ff7f0e", "goals against"),
        ),
        strict=True,
    ):
        err = np.vstack([s[mean] - s[lo], s[hi] - s[mean]]).clip(min=0)
        ax_goals.errorbar(
            s[mean], y + offset, xerr=np.nan_to_num(err), fmt="o", color=colour, label=f"{word} (95%)"
        )
    for yk, f in zip(y, res.schedule.fixtures, strict=True):
        if f.played_1997:
            ax_goals.plot([f.played_1997.home_goals], [yk + 0.12], marker="x", color="#1f77b4", ms=9)
            ax_goals.plot([f.played_1997.away_goals], [yk - 0.12], marker="x", color="#ff7f0e", ms=9)
    ax_goals.plot([], [], "kx", label="1997")
    ax_goals.set_xlabel("goals per match (mean of replays; x = 1997)")
    ax_goals.legend(loc="lower right", fontsize=8)
    ax_goals.grid(axis="x", alpha=0.3)
    settings = res.schedule.settings
    fig.suptitle(
        f"{res.schedule.name}: {int(s['replays'].max())} seeded replays, "
        f"{settings.match_seconds:g} s matches, noise {settings.noise!r}, vision {settings.vision!r}",
        fontsize=10,
    )
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=110)
        plt.close(fig)
    return fig


def _result_of_score(score: str) -> str:
    home, away = (int(g) for g in score.split("-"))
    return "W" if home > away else "L" if home < away else "D"


def format_frame(df: pd.DataFrame, fmt: str) -> str:
    """``text`` (aligned columns), ``markdown`` (a pipe table), ``csv`` or ``json`` (records)."""
    if fmt == "csv":
        return df.to_csv(index=False)
    if fmt == "json":
        return df.to_json(orient="records", indent=1)
    shown = df.copy()
    for col in shown.columns:
        if pd.api.types.is_float_dtype(shown[col]):
            shown[col] = shown[col].map(lambda v: "" if pd.isna(v) else f"{v:.2f}")
    if fmt == "markdown":
        cells = [
            [str(c) for c in shown.columns],
            *[[str(v) for v in r] for r in shown.itertuples(index=False)],
        ]
        head = "| " + " | ".join(cells[0]) + " |"
        rule = "|" + "|".join("---" for _ in cells[0]) + "|"
        body = ["| " + " | ".join(c.replace("|", "\\|") for c in r) + " |" for r in cells[1:]]
        return "\n".join([head, rule, *body])
    if fmt == "text":
        return shown.to_string(index=False)
    raise ValueError(f"unknown format {fmt!r}; expected one of text, markdown, csv, json")


FORMATS = ("text", "markdown", "csv", "json")
#: Forfeits the command lists one by one (the rest are counted).
MAX_FORFEIT_LINES = 10


# --- the command -------------------------------------------------------------------------------------


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m robocup97.tournament",
        description="Replay RoboCup-97 middle-size matches. With no arguments: the Trackies' five matches "
        "(the paper's Table 1) once, ten-minute 5-vs-5 matches, simulated scores beside the 1997 ones.",
        epilog=f"Shipped schedules: {', '.join(sched_mod.shipped())}. Results tables are described in "
        "robocup97.results; docs/tournament.md has a pandas example.",
    )
    p.add_argument(
        "schedule",
        nargs="?",
        default=DEFAULT_SCHEDULE,
        help="a schedule TOML file or the name of a shipped one (default: %(default)s)",
    )
    p.add_argument(
        "--replays",
        type=int,
        default=1,
        metavar="N",
        help="seeded replays of the whole schedule; N > 1 prints a per-fixture summary (default: 1)",
    )
    p.add_argument(
        "--seed", type=int, default=0, help="root seed (int >= 0) of every match seed (default: 0)"
    )
    p.add_argument("--workers", type=int, default=1, metavar="N", help="local worker processes (default: 1)")
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="a Dask distributed scheduler (e.g. tcp://10.0.0.5:8786) to map the matches over",
    )
    p.add_argument(
        "--out",
        metavar="DIR",
        help="results folder: CSV + Parquet tables, manifest.json; rerun with it to resume",
    )
    p.add_argument(
        "--logs",
        action="store_true",
        help="keep every match's log in DIR/logs (needs --out) for python -m robocup97.replay",
    )
    p.add_argument("--vision", choices=sched_mod.VISION_PATHS, help="override the schedule's vision path")
    p.add_argument("--noise", help="override the schedule's noise profile (e.g. clean, robocup97)")
    p.add_argument(
        "--match-seconds",
        type=float,
        metavar="S",
        help="override the match length in seconds of play (e.g. 30 for a quick look)",
    )
    p.add_argument("--plot", metavar="PNG", help="also save a results figure (W/D/L and goals beside 1997)")
    p.add_argument("--format", choices=FORMATS, default="text", help="output format (default: %(default)s)")
    p.add_argument(
        "--no-progress", action="store_true", help="no progress bar (it is off anyway when not a terminal)"
    )
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    argv_list = list(sys.argv if argv is None else ["python -m robocup97.tournament", *argv])
    try:
        res = run(
            args.schedule,
            replays=args.replays,
            seed=args.seed,
            workers=args.workers,
            scheduler=args.scheduler,
            out=args.out,
            vision=args.vision,
            noise=args.noise,
            match_seconds=args.match_seconds,
            logs=args.logs,
            progress=False if args.no_progress else None,
            command=argv_list,
        )
    except (ValueError, res_mod.ResultsFolderError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        again = " (run the same command again to finish the rest)" if args.out else ""
        print(
            f"interrupted; finished matches are kept in {args.out}{again}" if args.out else "interrupted",
            file=sys.stderr,
        )
        return 130
    s = res.schedule.settings
    if args.format == "text":
        print(
            f"{res.schedule.name}\n{len(res.schedule.fixtures)} fixtures x {res.replays} replay(s), "
            f"{s.match_seconds:g} s matches, noise {s.noise!r}, vision {s.vision!r}, "
            f"root seed {res.root_seed}\n"
        )
    if res.replays > 1:
        view = res.summary() if args.format in ("csv", "json") else summary_view(res.summary())
    else:
        view = res.table1()
    print(format_frame(view, args.format))
    if args.format in ("text", "markdown") and not any(f.played_1997 for f in res.schedule.fixtures):
        # A league (no 1997 results to compare with): its table is what one reads first.
        print(f"\nstandings ({len(res.matches)} matches, {POINTS_WIN} points a win, {POINTS_DRAW} a draw)\n")
        print(format_frame(res.standings(), args.format))
    if args.plot:
        plot(res, args.plot)
    forfeits = res.matches[res.matches["forfeit"] != "none"]
    if args.format == "text":
        for row in forfeits.head(MAX_FORFEIT_LINES).itertuples():
            last = (row.error or "").strip().splitlines()  # a traceback's last line says what failed
            print(
                f"forfeit: fixture {row.fixture} replay {row.replay} ({row.forfeit}): "
                f"{last[-1] if last else 'no message'}"
            )
        if len(forfeits) > MAX_FORFEIT_LINES:
            print(
                f"... and {len(forfeits) - MAX_FORFEIT_LINES} more forfeits (matches.error has every message)"
            )
        print(
            f"\n{res.played} match(es) played in {res.elapsed:.1f} s"
            + (f"; results in {res.out}" if res.out else "")
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
