"""Where a first run's wait goes: numba's compile time per room and per kernel.

A child process with an empty numba cache of its own (``NUMBA_CACHE_DIR`` a new temporary
folder, so the user's cache is neither read nor touched) runs the tournament's warm-up
(:func:`robocup97.tournament.warmup.warm_up`: a 2 s match of each Table 1 pairing, which
compiles what the main job compiles) while recording numba's ``numba:compile`` events.
Every kernel's compile is timed from its start and end events; a kernel compiled inside
another's compile (a callee, typed and lowered on its caller's behalf) is counted once, in
its own row: a row's *exclusive* time leaves its callees' compiles out. Printed: the
child's CPU time, and the exclusive seconds per area (a room of the package, or another
package), per room (module) and for the slowest kernels, as shares of the sum (event
times are wall time inside one single-threaded process).

``--halves`` checks the warm-up's split instead: with a new empty cache, the parent's part
(reading the line-ups, which imports the team modules), then vision's half and the teams'
half in two processes at once, each under the recorder, then a real 2 s match of each
pairing in a fresh process. Printed: each half's CPU and wall time and its compiles, the
cached kernels both halves compiled (two writers of one cache index: must be none) and
what the fresh matches still compiled (must be nothing).

Issue target (with ``python -m robocup97.bench coldstart``): a first run within 2x a warm one.
"""

from __future__ import annotations

import collections
import json
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

#: What a child runs under numba's compile-event recorder (``part``: the whole warm-up in
#: one process, or one part of the split, see the module docstring); prints JSON.
_CHILD = """
import json, sys, time
from numba.core import event
from robocup97.bench.compile import kernel_name, warm_up_part
start, wall = time.process_time(), time.perf_counter()
with event.install_recorder("numba:compile") as recorder:
    warm_up_part(sys.argv[1])
cpu, wall = time.process_time() - start, time.perf_counter() - wall
def cached(data):  # numba's own overloads compile with a NullCache: nothing written
    return type(data["dispatcher"]._cache).__name__ != "NullCache"
events = [(t, e.is_start, kernel_name(e.data), e.is_start and cached(e.data)) for t, e in recorder.buffer]
json.dump({"cpu": cpu, "wall": wall, "events": events}, sys.stdout)
"""
#: The parts of ``--halves``, in the warm-up's words.
HALVES = ("vision", "teams")


def warm_up_part(part: str) -> None:
    """Run one part of Table 1's warm-up here: ``"all"`` (the whole of it, in this process),
    ``"lineups"`` (the parent's), ``"vision"`` or ``"teams"`` (a half), or ``"matches"`` (a
    real match of each pairing at the warm-up's length)."""
    import dataclasses

    from robocup97.match import play_match
    from robocup97.tournament import warmup
    from robocup97.tournament.schedule import load

    if part == "all":
        warmup.warm_up("robocup97", announce=lambda line: None, processes=1)
        return
    plan = load("robocup97", team_check=warmup._any_team)
    settings = dataclasses.replace(plan.settings, match_seconds=warmup.WARM_UP_SECONDS)
    pairings = list(dict.fromkeys((f.home, f.away) for f in plan.fixtures))
    lineups = warmup._unbuilt_lineups(ref for pairing in pairings for ref in pairing)
    if part == "vision":
        warmup.vision_half([(lineups[h], lineups[a]) for h, a in pairings], settings)
    elif part == "teams":
        warmup.teams_half(list(lineups), settings)
    elif part == "matches":
        for home, away in pairings:
            play_match(home, away, seed=warmup.WARM_UP_SEED, rules=settings.rules(), noise=settings.noise,
                       vision_path=settings.vision)  # fmt: skip
    elif part != "lineups":
        raise ValueError(f"warm_up_part: part must be all, lineups, vision, teams or matches, got {part!r}")


def kernel_name(data: Any) -> str:
    """``module.qualname`` of the kernel a ``numba:compile`` event's data names."""
    try:
        func = data["dispatcher"].py_func
        return f"{func.__module__}.{func.__qualname__}"
    except (KeyError, TypeError, AttributeError):
        return "?"


@dataclass
class Breakdown:
    """Compile seconds per kernel: exclusive (callees' compiles left out) and compiles counted."""

    exclusive: dict[str, float]
    compiles: dict[str, int]

    def per_room(self) -> dict[str, float]:
        """Exclusive seconds per module (the kernel's name without its last part)."""
        return self._grouped(lambda name: name.rsplit(".", 1)[0] if "." in name else name)

    def per_area(self) -> dict[str, float]:
        """Exclusive seconds per area: a room of the package (``robocup97.vision``, its
        geometry included) or another top-level package (the teams, numba's own)."""

        def area(name: str) -> str:
            parts = name.split(".")
            return ".".join(parts[:2]) if parts[0] == "robocup97" and len(parts) > 2 else parts[0]

        return self._grouped(area)

    def _grouped(self, key: Callable[[str], str]) -> dict[str, float]:
        groups: collections.Counter[str] = collections.Counter()
        for name, seconds in self.exclusive.items():
            groups[key(name)] += seconds
        return dict(groups)


def breakdown(events: Iterable[tuple[float, bool, str]]) -> Breakdown:
    """Exclusive compile time per kernel from ``(time, is_start, kernel)`` events, nested
    as numba emits them (a callee's start and end fall between its caller's)."""
    stack: list[list[Any]] = []  # [kernel, start time, seconds spent in callees]
    exclusive: collections.Counter[str] = collections.Counter()
    compiles: collections.Counter[str] = collections.Counter()
    for when, is_start, name in events:
        if is_start:
            stack.append([name, when, 0.0])
            continue
        if not stack or stack[-1][0] != name:
            raise ValueError(f"compile events out of order: {name!r} ends but was not the last to start")
        _, began, inner = stack.pop()
        spent = when - began
        exclusive[name] += spent - inner
        compiles[name] += 1
        if stack:
            stack[-1][2] += spent
    if stack:
        raise ValueError(f"compile events incomplete: {stack[-1][0]!r} never ends")
    return Breakdown(dict(exclusive), dict(compiles))


def _start(part: str, cache: str) -> subprocess.Popen:
    env = {**os.environ, "NUMBA_CACHE_DIR": cache}
    pipe = subprocess.PIPE
    return subprocess.Popen(
        [sys.executable, "-c", _CHILD, part], env=env, stdout=pipe, stderr=pipe, text=True
    )


def _finish(child: subprocess.Popen) -> dict[str, Any]:
    out, err = child.communicate()
    if child.returncode != 0:
        raise RuntimeError(f"the compile run failed ({child.returncode}):\n{err}")
    return json.loads(out)


def _breakdown_of(out: dict[str, Any]) -> Breakdown:
    return breakdown((t, s, n) for t, s, n, _ in out["events"])


def record() -> tuple[float, Breakdown]:
    """The child's CPU seconds and the breakdown of its compiles (see the module docstring)."""
    with tempfile.TemporaryDirectory(prefix="robocup97-compile-") as cache:
        out = _finish(_start("all", cache))
    return out["cpu"], _breakdown_of(out)


def record_halves() -> dict[str, dict[str, Any]]:
    """``--halves`` (module docstring): each part's output, the halves' with the names of the
    cached kernels they compiled (``"cached"``)."""
    with tempfile.TemporaryDirectory(prefix="robocup97-compile-") as cache:
        parts = {"lineups": _finish(_start("lineups", cache))}
        started = time.perf_counter()
        children = {half: _start(half, cache) for half in HALVES}
        parts.update((half, _finish(child)) for half, child in children.items())
        parts["both"] = {"wall": time.perf_counter() - started}
        parts["matches"] = _finish(_start("matches", cache))
    for out in parts.values():
        out["cached"] = {name for _, is_start, name, cached in out.get("events", ()) if is_start and cached}
    return parts


def _show(title: str, seconds: dict[str, float], total: float, top: int) -> None:
    print(f"  {title}")
    for name, s in sorted(seconds.items(), key=lambda kv: -kv[1])[:top]:
        print(f"    {s:6.2f} s  {100.0 * s / total:5.1f} %  {name}")


def run_halves() -> None:
    load = os.getloadavg()[0]
    parts = record_halves()
    print(f"the warm-up's split, Table 1, from an empty cache (load average before {load:.2f})")
    for part in ("lineups", *HALVES, "matches"):
        out = parts[part]
        print(
            f"  {part:8s} CPU {out['cpu']:6.1f} s  wall {out['wall']:6.1f} s  "
            f"{sum(1 for e in out['events'] if e[1])} compiles of {len(out['cached'])} cached kernels"
        )
    print(f"  both halves at once: wall {parts['both']['wall']:.1f} s")
    shared = sorted(parts["vision"]["cached"] & parts["teams"]["cached"])
    print(f"  cached kernels both halves compiled: {len(shared)} {shared if shared else ''}")
    print(f"  load average after {os.getloadavg()[0]:.2f}")


def run(quick: bool = False) -> None:
    load = os.getloadavg()[0]
    cpu, b = record()
    total = sum(b.exclusive.values())
    print(f"warm-up of Table 1 from an empty cache (load average before {load:.2f}): CPU {cpu:.1f} s")
    count = sum(b.compiles.values())
    print(f"  {count} compiles of {len(b.compiles)} kernels, {total:.1f} s of compile events")
    _show("per area (exclusive)", b.per_area(), total, 8)
    _show("per room (exclusive)", b.per_room(), total, 8 if quick else 20)
    _show("slowest kernels (exclusive)", b.exclusive, total, 8 if quick else 20)


if __name__ == "__main__":
    if "--halves" in sys.argv[1:]:
        run_halves()
    else:
        run(quick="--quick" in sys.argv[1:])
