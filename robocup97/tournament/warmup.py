"""A run's first start: compile numba's kernels once, in the parent, and say so.

numba compiles a kernel on its first call and keeps it in its on-disk cache
(:mod:`robocup97.jitcache` keeps that cache honest). On a fresh install every worker
process would compile the same kernels at once; :func:`warm_up` notices the empty cache
first, announces the wait with an estimate scaled from a probe compile timed now, and
plays one short match of each of the schedule's pairings here, so the workers load them.
"""

from __future__ import annotations

import importlib
import math
import sys
import time
from collections.abc import Callable

from numba import njit

from robocup97 import match
from robocup97.referee import MatchRules
from robocup97.tournament.schedule import Schedule, load

#: Kernels every match runs (env, physics, referee, the vision frame): when one of them has
#: no usable cache entry the kernels are compiled this run.
SENTINELS: tuple[tuple[str, str], ...] = (
    ("robocup97.env", "_pws_commands"),
    ("robocup97.world.physics", "_prepare_velocities"),
    ("robocup97.referee", "_drive_on"),
    ("robocup97.vision.sight", "_geometric_frame"),
)
#: Length (s) of the warm-up match of each pairing: enough steps to reach the kernels of
#: the teams' and the env's usual paths (kick-off, play, the link's noise).
WARM_UP_SECONDS = 2.0
#: A first run's compile time in units of the probe kernel's compile time measured just
#: before it (scaling a probe timed now lets the estimate follow the machine and its load).
#: From ``python -m robocup97.bench coldstart`` on the 2-core build machine: 440 (60 s
#: matches, load 12) and 579 (the main job, load 19-25) probe compiles.
COMPILE_PER_PROBE = 500.0


def needs_compiling() -> bool:
    """Whether any :data:`SENTINELS` kernel lacks a fresh entry in numba's on-disk cache."""
    for module, name in SENTINELS:
        kernel = getattr(importlib.import_module(module), name)
        try:
            # numba has no public query; its index is empty when missing or stale.
            if not kernel._cache._cache_file._load_index():
                return True
        except (AttributeError, OSError, EOFError, ValueError):
            return True  # an unknown numba or an unreadable cache: assume it compiles
    return False


def _probe_seconds() -> float:
    """Seconds this machine takes now to compile a small kernel (never cached)."""

    def probe(x, n):
        total = 0.0
        for k in range(n):
            total += math.sin(x * k) / (1.0 + k)
        return total

    start = time.perf_counter()
    njit(cache=False)(probe)(0.5, 3)
    return time.perf_counter() - start


def warm_up(
    schedule: object = "robocup97", vision: str | None = None, announce: Callable[[str], None] | None = None
) -> float:
    """Before a run's matches start: if the kernels are not compiled yet, say so in one line
    (with an estimate) and compile them here, once, by playing a short match of each of the
    ``schedule``'s fixtures (a :class:`~robocup97.tournament.schedule.Schedule` or what
    :func:`~robocup97.tournament.schedule.load` takes; ``vision`` overrides its path), so that worker
    processes then load them from the cache instead of each compiling the same kernels.
    Returns the seconds spent (0 when every kernel is cached). ``announce`` takes the line
    (default: stderr)."""
    if not needs_compiling():
        return 0.0
    start = time.perf_counter()
    estimate = COMPILE_PER_PROBE * _probe_seconds()
    say = announce or (lambda line: print(line, file=sys.stderr, flush=True))
    # Said before the schedule is loaded: loading builds its teams, which compiles their kernels
    # (on a clean clone most of the wait; announced after it, the line came too late to help).
    say(
        f"robocup97: compiling the numba kernels for their first run (about {estimate:.0f} s here; "
        "later runs load them from the cache)"
    )
    try:
        plan = schedule if isinstance(schedule, Schedule) else load(schedule)
    except Exception:  # the run itself reports a bad schedule, in its own words
        return time.perf_counter() - start
    rules = MatchRules(match_seconds=WARM_UP_SECONDS, halves=plan.settings.halves)
    path = vision or plan.settings.vision
    for home, away in dict.fromkeys((f.home, f.away) for f in plan.fixtures):
        try:
            match.play_match(home, away, seed=0, rules=rules, noise=plan.settings.noise, vision_path=path)
        except Exception:  # a team that cannot play is reported by the run itself
            continue
    return time.perf_counter() - start
