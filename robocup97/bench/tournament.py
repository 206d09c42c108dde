"""Tournament speed: one Table 1 replay on one core, and replays on one vs two worker processes.

Figures, all measured in one run of this module:

* **Table 1 on one core**: ``run("robocup97")`` in this process (five matches of the
  schedule's length, the fast ``geometric`` vision path), median of repeats, with the
  runner's own overhead (wall time not spent inside ``play_match``).
* **Throughput**: ``--replays R`` of Table 1 on 1 worker (in-process) and on 2 worker
  processes, in matches per second, and their ratio (the issue's target: >= 1.9 on
  2 cores; spawning the two workers is included in their time).
  ``--throughput R`` plays only this figure.
* **Isolation**: Table 1 played in this process (``isolate=False``) and in a supervised
  match process (the default), alternately, median of repeats: the whole replay (the
  match process's start and warm-up included) and the median match, and their ratios.

Issue targets: Table 1 (five 10-minute matches) under 15 s on one core; 2 workers >= 1.9x
the throughput of one. ``quick`` shortens the matches (30 s) and the replays (4).
``python -m robocup97.bench.tournament --match-seconds S --replays R`` sets them by hand.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

from robocup97.field import MATCH_SECONDS
from robocup97.tournament import run as run_tournament


def _table1(match_seconds: float, repeats: int) -> None:
    walls, cpus, overheads, per_match = [], [], [], []
    for k in range(repeats):
        start, cpu_start = time.perf_counter(), time.process_time()
        res = run_tournament("robocup97", seed=k, match_seconds=match_seconds, isolate=False)
        wall = time.perf_counter() - start
        played = float(res.matches["wall_time"].sum())
        walls.append(wall)
        # CPU time of this process: what the replay costs one core, whatever else the host runs.
        cpus.append(time.process_time() - cpu_start)
        overheads.append(wall - played)
        per_match.append(played / len(res.matches))
    wall = statistics.median(walls)
    print(
        f"Table 1 replay, 5 x {match_seconds:g} s matches, 1 core: median {wall:.2f} s over {repeats} run(s) "
        f"(runs: {', '.join(f'{w:.2f}' for w in walls)}; CPU {', '.join(f'{c:.2f}' for c in cpus)} s); "
        f"per match {statistics.median(per_match):.2f} s; "
        f"runner overhead {statistics.median(overheads):.2f} s"
    )
    if match_seconds != MATCH_SECONDS:
        scale = MATCH_SECONDS / match_seconds
        print(f"  (scaled to 600 s matches: about {wall * scale:.0f} s; target < 15 s)")
    else:
        print(f"  target < 15 s: {'met' if wall < 15 else 'NOT met'}")


def _throughput(match_seconds: float, replays: int) -> None:
    rates = {}
    for workers in (1, 2):
        start = time.perf_counter()
        res = run_tournament(
            "robocup97",
            replays=replays,
            seed=100,
            workers=workers,
            match_seconds=match_seconds,
            isolate=workers > 1,
        )
        wall = time.perf_counter() - start
        rates[workers] = len(res.matches) / wall
        per_match = float(res.matches["wall_time"].median())
        cpu_per_match = float(res.matches["cpu_time"].median())
        # Share of the workers' time spent inside matches: what the runner (spawning, pickling,
        # writing records) leaves for play. A slower median match than with 1 worker means the
        # cores were not free (other processes on the machine), not runner overhead.
        busy = float(res.matches["wall_time"].sum()) / (workers * wall)
        load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
        print(
            f"--replays {replays} ({len(res.matches)} matches of {match_seconds:g} s), {workers} worker(s): "
            f"{wall:.1f} s, {rates[workers]:.3f} matches/s; median match {per_match:.2f} s "
            f"({cpu_per_match:.2f} CPU s); "
            f"workers busy in matches {100 * busy:.0f}%; load average after {load:.2f}"
        )
    ratio = rates[2] / rates[1]
    print(f"  2 workers / 1 worker throughput: {ratio:.2f}x (target >= 1.9x; cores here: {os.cpu_count()})")


def _isolation(match_seconds: float, repeats: int) -> None:
    walls: dict[bool, list[float]] = {False: [], True: []}
    matches: dict[bool, list[float]] = {False: [], True: []}
    cpus: dict[bool, list[float]] = {False: [], True: []}
    for k in range(repeats):
        for isolate in (False, True):  # alternately, so that the machine's load hits both alike
            start = time.perf_counter()
            res = run_tournament("robocup97", seed=k, match_seconds=match_seconds, isolate=isolate)
            walls[isolate].append(time.perf_counter() - start)
            matches[isolate].extend(res.matches["wall_time"])
            cpus[isolate].extend(res.matches["cpu_time"])  # the process that played it, either way
    wall = {i: statistics.median(w) for i, w in walls.items()}
    match = {i: statistics.median(m) for i, m in matches.items()}
    cpu = {i: statistics.median(c) for i, c in cpus.items()}
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(
        f"Table 1, 5 x {match_seconds:g} s matches, {repeats} pair(s): "
        f"in this process median {wall[False]:.2f} s, "
        f"in a supervised match process {wall[True]:.2f} s (its start and warm-up included): "
        f"{wall[True] / wall[False]:.3f}x; median match {match[False]:.3f} s v {match[True]:.3f} s: "
        f"{match[True] / match[False]:.3f}x; its CPU {cpu[False]:.3f} s v {cpu[True]:.3f} s: "
        f"{cpu[True] / cpu[False]:.3f}x (load average after {load:.2f})"
    )


def run(quick: bool = False, *, match_seconds: float | None = None, replays: int | None = None) -> None:
    seconds = match_seconds or (30.0 if quick else MATCH_SECONDS)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"load average before: {load:.2f} on {os.cpu_count()} cores (a busy machine slows every figure)")
    _table1(seconds, 1 if quick else 5)
    _throughput(seconds, replays or (4 if quick else 20))
    _isolation(seconds, 1 if quick else 5)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m robocup97.bench.tournament", description=__doc__.splitlines()[0]
    )
    p.add_argument("--quick", action="store_true", help="30 s matches, 4 replays")
    p.add_argument("--match-seconds", type=float, help="match length (default: 600, or 30 with --quick)")
    p.add_argument(
        "--replays", type=int, help="replays for the throughput figure (default: 20, or 4 with --quick)"
    )
    p.add_argument(
        "--isolation",
        type=int,
        metavar="PAIRS",
        help="only the isolation figure, from PAIRS in-process / supervised Table 1 replays",
    )
    p.add_argument(
        "--throughput",
        type=int,
        metavar="REPLAYS",
        help="only the throughput figure: REPLAYS Table 1 replays on 1 worker, then on 2",
    )
    args = p.parse_args(argv)
    if args.throughput:
        load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
        print(f"load average before: {load:.2f} on {os.cpu_count()} cores")
        _throughput(args.match_seconds or MATCH_SECONDS, args.throughput)
        return 0
    if args.isolation:
        _isolation(args.match_seconds or MATCH_SECONDS, args.isolation)
        return 0
    run(args.quick, match_seconds=args.match_seconds, replays=args.replays)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
