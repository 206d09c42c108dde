"""``python -m robocup97.tournament``: run a schedule from the shell and print its tables.

With no arguments it replays the Trackies' RoboCup-97 matches (``tournaments/robocup97.toml``,
the paper's Table 1) once and prints the simulated scores beside the 1997 ones. ``--help``
lists the options.

Every failure is one line on stderr, ``error: ...`` naming the file or thing and what to
do, and an exit status (:data:`EXIT_STATUSES`).
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import threading
from collections.abc import Callable, Sequence
from typing import Any

from robocup97.atomic import can_create
from robocup97.errors import OneLineParser, describe
from robocup97.tournament import schedule as sched_mod
from robocup97.tournament.figure import plot
from robocup97.tournament.runner import (
    DEFAULT_SCHEDULE,
    SCHEDULER_TIMEOUT_S,
    RunStopped,
    SchedulerError,
    run,
)
from robocup97.tournament.task import MatchTask
from robocup97.tournament.views import FORMATS, POINTS_DRAW, POINTS_WIN, format_frame, summary_view
from robocup97.tournament.warmup import warm_up

#: Forfeits the command lists one by one (the rest are counted).
MAX_FORFEIT_LINES = 10
#: The command's exit statuses.
EXIT_STATUSES = {
    0: "the run is complete (its tables are printed, and saved with --out)",
    1: "an internal error (a bug: the traceback says where; please report it)",
    2: "bad input, nothing played or written: an option, the schedule, the results folder "
    "(another run's or version's, in use, damaged, not writable), an unreachable --scheduler",
    3: "the run stopped part-way (a worker process died, the disk filled, the cluster failed); "
    "the finished matches are saved: run the same command again to play the rest",
    130: "interrupted by Ctrl-C (SIGINT); the finished matches are saved: run it again to resume",
    143: "stopped by SIGTERM; the same as 130",
}


def _parser() -> argparse.ArgumentParser:
    p = OneLineParser(
        prog="python -m robocup97.tournament",
        description="Replay RoboCup-97 middle-size matches. With no arguments: the Trackies' five matches "
        "(the paper's Table 1) once, ten-minute 5-vs-5 matches, simulated scores beside the 1997 ones.",
        epilog=f"Shipped schedules: {', '.join(sched_mod.shipped())}. Results tables are described in "
        "robocup97.tournament.results; docs/tournament.md has a pandas example. Exit status: "
        + "; ".join(f"{code} {meaning}" for code, meaning in EXIT_STATUSES.items())
        + ".",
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
        "--warm-up-processes",
        type=int,
        choices=(1, 2),
        help="processes that compile the kernels of a first run at once (default: 2 on two cores or more)",
    )
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="a Dask distributed scheduler (e.g. tcp://10.0.0.5:8786) to map the matches over",
    )
    p.add_argument(
        "--scheduler-timeout",
        type=float,
        default=SCHEDULER_TIMEOUT_S,
        metavar="S",
        help="seconds to wait for the scheduler to answer (default: %(default)s)",
    )
    p.add_argument(
        "--out",
        metavar="DIR",
        help="results folder: CSV + Parquet tables, manifest.json; rerun with it to resume",
    )
    p.add_argument(
        "--logs",
        action="store_true",
        help="keep every match's log in DIR/logs (needs --out) for python -m robocup97.match.replay",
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
    p.add_argument(
        "--no-isolation",
        action="store_true",
        help="play in this process, not in supervised match processes (with --workers 1 only; for "
        "profilers and debuggers: a team that exits or hangs in native code then ends the run)",
    )
    return p


def main(argv: Sequence[str] | None = None, *, play: Callable[[MatchTask], Any] | None = None) -> int:
    """The command; ``play`` plays one match task (as :func:`run`'s ``play``; default the match room)."""
    args = _parser().parse_args(argv)
    argv_list = list(sys.argv if argv is None else ["python -m robocup97.tournament", *argv])
    if args.plot:  # absolute now: a team played in this process (--no-isolation) may change folder
        args.plot = os.path.abspath(args.plot)
    if args.plot and not can_create(args.plot):
        print(
            f"error: --plot {args.plot}: cannot write a file there (no such folder, or not writable)",
            file=sys.stderr,
        )
        return 2
    stopped_by = _StopSignals()
    try:
        with stopped_by:
            if play is None and args.scheduler is None:  # compile the kernels once, before any worker
                warm_up(args.schedule, vision=args.vision, processes=args.warm_up_processes)
            res = run(
                args.schedule,
                replays=args.replays,
                seed=args.seed,
                workers=args.workers,
                scheduler=args.scheduler,
                scheduler_timeout=args.scheduler_timeout,
                out=args.out,
                vision=args.vision,
                noise=args.noise,
                match_seconds=args.match_seconds,
                logs=args.logs,
                progress=False if args.no_progress else None,
                command=argv_list,
                play=play,
                isolate=not args.no_isolation,
            )
    except (ValueError, SchedulerError) as exc:  # ScheduleError, ResultsFolderError are ValueErrors
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except RunStopped as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        kept = (
            f"; finished matches are saved in {args.out}: run the same command again to resume"
            if args.out
            else ""
        )
        print(f"interrupted{stopped_by.name}{kept}", file=sys.stderr)
        return stopped_by.status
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
        try:
            plot(res, args.plot)
        except OSError as exc:
            print(f"error: --plot {args.plot}: {describe(exc)}; the results are complete", file=sys.stderr)
            return 3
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


class _StopSignals:
    """While active, SIGTERM stops the run as Ctrl-C does (KeyboardInterrupt: the workers are
    stopped and the folder left resumable), and records which signal it was."""

    def __init__(self) -> None:
        self.name, self.status = "", 130
        self._previous = None

    def _on_sigterm(self, signum: int, frame: object) -> None:
        self.name, self.status = " by SIGTERM", 128 + signal.SIGTERM
        raise KeyboardInterrupt

    def __enter__(self) -> _StopSignals:
        if threading.current_thread() is threading.main_thread():
            self._previous = signal.signal(signal.SIGTERM, self._on_sigterm)
        return self

    def __exit__(self, *exc: object) -> None:
        if self._previous is not None:
            signal.signal(signal.SIGTERM, self._previous)
