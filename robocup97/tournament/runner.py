"""The run: a schedule -> seeded match tasks -> played here, in local processes or on Dask -> tables.

:func:`run` builds one :class:`~robocup97.tournament.task.MatchTask` per fixture and
replay, takes the finished ones from the results folder (if any), plays the rest and
returns a :class:`TournamentResult` with the three tables of :mod:`robocup97.results`.

Determinism: the match of fixture ``f`` in replay ``r`` is seeded from
``numpy.random.SeedSequence(root_seed, spawn_key=(f, r))`` and nothing else, so the
tables are the same whichever worker played which match, in whatever order (only the
``wall_time`` and ``cpu_time`` columns differ between runs).
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from tqdm import tqdm

from robocup97 import results as res_mod
from robocup97 import schedule as sched_mod
from robocup97.schedule import Schedule
from robocup97.tournament import views
from robocup97.tournament.store import IDENTITY_KEYS, ResultsFolder, make_manifest
from robocup97.tournament.task import MatchTask, match_seed, play_task

#: The schedule run when none is named.
DEFAULT_SCHEDULE = "robocup97"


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
        return views.table1(self, replay)

    def summary(self) -> pd.DataFrame:
        """Per fixture over all replays: W/D/L %, goals for/against with 95% intervals, own goals, 1997."""
        return views.summary(self)

    def standings(self) -> pd.DataFrame:
        """The league table over every match played: points, goals, forfeits per team."""
        return views.standings(self)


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
        folder.open(make_manifest(sched, seed, replays, tasks, logs, command), IDENTITY_KEYS)
        if logs:
            (folder.root / "logs").mkdir(exist_ok=True)
        records = folder.finished(tasks)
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
