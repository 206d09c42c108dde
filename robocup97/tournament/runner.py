"""The run: a schedule -> seeded match tasks -> played here, in local processes or on Dask -> tables.

:func:`run` builds one :class:`~robocup97.tournament.task.MatchTask` per fixture and
replay, takes the finished ones from the results folder (if any), plays the rest and
returns a :class:`TournamentResult` with the three tables of :mod:`robocup97.tournament.results`.

Determinism: the match of fixture ``f`` in replay ``r`` is seeded from
``numpy.random.SeedSequence(root_seed, spawn_key=(f, r))`` and nothing else, so the
tables are the same whichever worker played which match, in whatever order (only the
``wall_time`` and ``cpu_time`` columns differ between runs).
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable, Iterable, Sequence
from multiprocessing.connection import wait
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from robocup97.errors import describe
from robocup97.match.isolate import POLL_S, ChildDied, MatchProcess, adopt, release
from robocup97.tournament import results as res_mod
from robocup97.tournament import schedule as sched_mod
from robocup97.tournament.cluster import NotPlayed, check_address, connect, execute_dask
from robocup97.tournament.cluster import SchedulerError as SchedulerError  # re-exported: run() raises it
from robocup97.tournament.schedule import Schedule
from robocup97.tournament.store import IDENTITY_KEYS, ResultsFolder, make_manifest
from robocup97.tournament.task import (
    LogNotWritten,
    MatchTask,
    death_record,
    match_seed,
    play_task,
)
from robocup97.tournament.views import TournamentResult

#: The schedule run when none is named.
DEFAULT_SCHEDULE = "robocup97"
#: Seconds to wait for a Dask scheduler to answer before giving up (Dask's own default is 30).
SCHEDULER_TIMEOUT_S = 10.0


class RunStopped(RuntimeError):
    """The run stopped before its end: a worker process died, a result could not be written
    (a full disk), or the Dask cluster failed. Every match finished before is kept in the
    results folder, so the same command run again plays only the rest."""

    def __init__(self, reason: str, saved: int = 0, total: int = 0, out: Path | None = None) -> None:
        self.reason, self.saved, self.total, self.out = reason, saved, total, out
        if out is None:
            kept = f"{saved} of {total} matches were played, and without --out none is kept"
        else:
            kept = (
                f"{saved} of {total} matches are saved in {out}: run the same command again to play the rest"
            )
        super().__init__(f"{reason}; {kept}")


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
    scheduler_timeout: float = SCHEDULER_TIMEOUT_S,
    out: str | Path | None = None,
    vision: str | None = None,
    noise: str | None = None,
    match_seconds: float | None = None,
    logs: bool = False,
    progress: bool | None = False,
    play: Callable[[MatchTask], Any] | None = None,
    command: Sequence[str] | None = None,
    isolate: bool = True,
) -> TournamentResult:
    """Play every fixture of ``schedule`` ``replays`` times and return the tables.

    ``schedule``: a :class:`Schedule`, a path to a TOML file, or a shipped schedule's name.
    ``seed``: the root seed (int >= 0). ``workers``: local processes (1 plays in this
    process). ``scheduler``: a Dask distributed scheduler address (``"tcp://host:8786"``) or
    a ``distributed.Client``; the matches are mapped over its workers (which must have
    robocup97 installed); ``scheduler_timeout``: seconds to wait for it to answer.
    ``out``: a results folder (written atomically; an existing folder of the same run is
    resumed: only missing matches are played; see :mod:`robocup97.tournament.store`).
    ``vision``, ``noise``, ``match_seconds``: override the schedule's settings. ``logs``:
    keep each match's log under ``out/logs/`` for :mod:`robocup97.match.replay`. ``progress``: a
    progress bar on stderr (``None``: only when stderr is a terminal). ``play``: the
    function playing one :class:`MatchTask` (default :func:`play_match_default`; must be
    picklable by reference: it runs in the match processes). ``isolate``: play every match in
    a supervised match process (default; :mod:`robocup97.match.isolate`), so that a team
    that exits, crashes or hangs loses its match only; ``False`` plays in this process
    (``workers=1`` only: for profiling and debuggers).

    Everything is checked before anything is written: bad arguments and schedules raise
    ``ValueError``, an unusable results folder
    :class:`~robocup97.tournament.store.ResultsFolderError`, an unreachable scheduler
    :class:`SchedulerError`. A run that stops part-way raises :class:`RunStopped` (and
    Ctrl-C ``KeyboardInterrupt``) with every finished match kept in ``out``.
    """
    if isinstance(schedule, Schedule):
        sched = schedule
    else:  # its teams are loaded to check them: in a match process, unless told to play here
        sched = sched_mod.load(schedule, team_check=sched_mod.default_team_check(supervised=isolate))
    sched = sched.with_settings(vision=vision, noise=noise, match_seconds=match_seconds)
    replays = _check_count("replays", replays, 1)
    seed = _check_count("seed", seed, 0)
    workers = _check_count("workers", workers, 1)
    if not isolate and (workers > 1 or scheduler is not None):
        raise ValueError("isolate=False plays in this process: it needs workers=1 and no scheduler")
    if logs and out is None:
        raise ValueError("logs=True needs an out folder to keep the logs in")
    if not (isinstance(scheduler_timeout, int | float) and scheduler_timeout > 0):
        raise ValueError(f"scheduler_timeout must be a number of seconds > 0, got {scheduler_timeout!r}")
    check_address(scheduler)

    # Absolute: a team playing in this process (isolate=False) may change the working folder.
    folder = ResultsFolder(Path(out).absolute()) if out is not None else None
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
            str(folder.root / ResultsFolder.LOGS / f"f{f.index:04d}-r{r:05d}.npz")
            if (folder and logs)
            else None,
            f.home_spec,
            f.away_spec,
            sched.team_names.get(f.home, ""),
            sched.team_names.get(f.away, ""),
        )
        for r in range(replays)
        for f in sched.fixtures
    ]
    records: dict[tuple[int, int], dict[str, Any]] = {}
    client = None
    try:
        if folder is not None:
            manifest = make_manifest(sched, seed, replays, tasks, logs, command)
            records = folder.check(manifest, IDENTITY_KEYS, tasks)
        pending = [t for t in tasks if (t.fixture, t.replay) not in records]
        if scheduler is not None and pending:
            client = connect(scheduler, scheduler_timeout)
        if folder is not None:
            folder.start(manifest, logs=logs)
        start = time.perf_counter()
        _play(
            pending,
            records,
            folder,
            len(tasks),
            play,
            workers,
            client,
            progress,
            sched,
            isolate,
            scheduler_timeout,
        )
        elapsed = time.perf_counter() - start

        frames = res_mod.tables(
            records.values(),
            teams=sched.specs(),
            stages=tuple(dict.fromkeys(f.stage for f in sched.fixtures)),
        )
        if folder is not None:
            try:
                folder.write_tables(frames)
            except OSError as exc:
                raise RunStopped(
                    f"the tables could not be written ({describe(exc)})",
                    len(records),
                    len(tasks),
                    folder.root,
                ) from exc
    finally:
        release()  # the match process that checked the teams, if no match took it over
        if client is not None and client is not scheduler:
            client.close()
        if folder is not None:
            folder.close()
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


def _play(
    pending: Sequence[MatchTask],
    records: dict[tuple[int, int], dict[str, Any]],
    folder: ResultsFolder | None,
    total: int,
    play: Callable[[MatchTask], Any] | None,
    workers: int,
    client: Any,
    progress: bool | None,
    sched: Schedule,
    isolate: bool,
    scheduler_timeout: float,
) -> None:
    """Play ``pending``, saving each record as it comes and adding it to ``records``."""
    bar = tqdm(
        total=total,
        initial=len(records),
        unit="match",
        desc=Path(sched.source.removeprefix("shipped:")).stem,  # "robocup97", "my_league"
        disable=(None if progress is None else not progress),
        dynamic_ncols=True,
    )
    out = folder.root if folder is not None else None
    try:
        for rec in _execute(pending, play, workers, client, isolate, scheduler_timeout):
            if folder is not None:
                try:
                    folder.save_record(rec)
                except OSError as exc:  # a full disk, a folder gone: stop, keeping what is saved
                    path = folder.record_path(rec["fixture"], rec["replay"])
                    raise RunStopped(
                        f"could not write {path} ({describe(exc)})", len(records), total, out
                    ) from exc
            records[(rec["fixture"], rec["replay"])] = rec
            bar.update(1)
    except NotPlayed as exc:
        raise RunStopped(str(exc), len(records), total, out) from exc.__cause__
    except LogNotWritten as exc:
        raise RunStopped(str(exc), len(records), total, out) from exc
    finally:
        bar.close()


def _execute(
    tasks: Sequence[MatchTask],
    play: Callable[[MatchTask], Any] | None,
    workers: int,
    client: Any,
    isolate: bool,
    scheduler_timeout: float,
) -> Iterable[dict[str, Any]]:
    """Records of ``tasks`` as they finish: on Dask, in supervised match processes, or in this one."""
    if not tasks:
        return
    if client is not None:
        yield from execute_dask(tasks, play, client, scheduler_timeout)
    elif isolate:
        yield from _execute_supervised(tasks, play, workers)
    else:
        for t in tasks:
            yield play_task(t, play)


def _execute_supervised(
    tasks: Sequence[MatchTask], play: Callable[[MatchTask], Any] | None, workers: int
) -> Iterable[dict[str, Any]]:
    """Play ``tasks`` in ``workers`` match processes watched from here (:mod:`robocup97.match.isolate`).

    A team that kills or hangs its match process forfeits that match and the process is
    replaced; a process that dies with no team to blame stops the run once the other
    processes' matches are in. Leaving (the run stops, Ctrl-C) kills every process.
    """
    queue = deque(tasks)
    procs = [adopt() if k == 0 else MatchProcess() for k in range(min(workers, len(tasks)))]
    running: dict[int, tuple[MatchTask, float]] = {}
    lost: list[tuple[MatchTask, ChildDied]] = []
    try:
        while queue or running:
            for k, proc in enumerate(procs):
                if k not in running and queue and not lost:
                    if not proc.alive:  # a team killed it, or it was killed for a team: replace it
                        proc.close()
                        procs[k] = proc = MatchProcess()
                    task = queue.popleft()
                    proc.submit(play_task, task, play)
                    running[k] = (task, time.perf_counter())
            wait([procs[k].conn for k in running], timeout=POLL_S)
            for k in list(running):
                out = procs[k].poll()
                if out is None:
                    continue
                task, started = running.pop(k)
                kind, value = out
                if kind == "ok":
                    yield value
                elif kind == "raised":
                    raise value
                elif value.side is not None:
                    yield death_record(task, value, time.perf_counter() - started)
                else:
                    lost.append((task, ChildDied(value)))
            if lost and not running:
                break
    finally:
        for proc in procs:
            proc.close()
    if lost:
        task, exc = lost[0]
        raise NotPlayed(
            f"a match process died while playing fixture {task.fixture} replay {task.replay}: "
            f"it {exc.death.how()} "
            "outside any team's code (a crash in the simulator or a native library, or killed from outside)"
        ) from exc
