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

Issue target (with ``python -m robocup97.bench coldstart``): a first run within 2x a warm one.
"""

from __future__ import annotations

import collections
import json
import os
import subprocess
import sys
import tempfile
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

#: What the child runs: the warm-up under numba's compile-event recorder; prints JSON.
_CHILD = """
import json, sys, time
from numba.core import event
from robocup97.bench.compile import kernel_name
start = time.process_time()
with event.install_recorder("numba:compile") as recorder:
    from robocup97.tournament.warmup import warm_up
    warm_up("robocup97", announce=lambda line: None)
cpu = time.process_time() - start
events = [(t, e.is_start, kernel_name(e.data)) for t, e in recorder.buffer]
json.dump({"cpu": cpu, "events": events}, sys.stdout)
"""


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


def record() -> tuple[float, Breakdown]:
    """The child's CPU seconds and the breakdown of its compiles (see the module docstring)."""
    with tempfile.TemporaryDirectory(prefix="robocup97-compile-") as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        done = subprocess.run([sys.executable, "-c", _CHILD], env=env, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"the compile run failed ({done.returncode}):\n{done.stderr}")
    out = json.loads(done.stdout)
    return out["cpu"], breakdown((t, s, n) for t, s, n in out["events"])


def _show(title: str, seconds: dict[str, float], total: float, top: int) -> None:
    print(f"  {title}")
    for name, s in sorted(seconds.items(), key=lambda kv: -kv[1])[:top]:
        print(f"    {s:6.2f} s  {100.0 * s / total:5.1f} %  {name}")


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
    run(quick="--quick" in sys.argv[1:])
