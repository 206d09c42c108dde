"""A run's first start: compile numba's kernels once, before the workers, and say so.

numba compiles a kernel on its first call and keeps it in its on-disk cache
(:mod:`robocup97.jitcache` keeps that cache honest). On a fresh install every worker
process would compile the same kernels at once; :func:`warm_up` notices the empty cache
first, announces the wait with an estimate scaled from a probe compile timed now, and
compiles what the schedule's matches will run, so that the workers load it. The work has
two independent halves, run at once in two match processes
(:class:`robocup97.match.isolate.MatchProcess`, as the tournament's workers are) when the
machine has two cores, one after the other here when it has one:

* **vision's half** (:func:`vision_half`): a short match of each pairing between
  stand-ins of the two line-ups that drive at random, through the real match loop: the
  env, physics, referee, cameras, link noise and states, everything but the teams' code;
* **the teams' half** (:func:`teams_half`): each team is built and its ``act`` fed the
  observations of its line-up's observation spaces (the dtypes, shapes and layouts a
  match hands it) with the infos of a match's keys, kick-offs where the halves start. No
  env steps, so none of the env's kernels.

The line-ups are read here first, without building the teams
(:func:`robocup97.teams.unbuilt_lineup`; importing a team module may compile a kernel it
runs at import, here, before the halves). The halves compile no kernel in common
(``python -m robocup97.bench.compile --halves`` checks it: building a shipped team runs no
camera pass, its goalie's mirror table is written down, :mod:`robocup97.kit.mirror`), so
each kernel of numba's cache has one writer. A pairing with a line-up that needs its team
built is played as a real short match here, after the halves. A half that fails or dies
is reported in one line and the run goes on: its kernels then compile in the matches.
"""

from __future__ import annotations

import contextlib
import dataclasses
import importlib
import math
import os
import sys
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from multiprocessing.connection import wait
from typing import Any

import numpy as np
from numba import njit

from robocup97.env import parallel_env
from robocup97.errors import describe
from robocup97.field import STEP_SECONDS
from robocup97.lineup import TEAM_SIZE, Lineup
from robocup97.match import isolate, play_match
from robocup97.observations import mode_class
from robocup97.referee import TEAM_NAMES, Event, EventKind
from robocup97.teams import PolicyTeam, TeamLoadError, load_team, unbuilt_lineup
from robocup97.tournament.schedule import MatchSettings, Schedule, load
from robocup97.vision.noise import FRAME_KINDS

#: Kernels every match runs (env, physics, referee, the vision frame) and the kit's eyes
#: every shipped team sees through: when one of them has no usable cache entry the kernels
#: are compiled this run. (An edit of the kit alone drops the kit's and the teams' caches and
#: none of the others': without the kit's sentinel the warm-up was skipped and every worker
#: compiled the teams' kernels at once.)
SENTINELS: tuple[tuple[str, str], ...] = (
    ("robocup97.env", "_pws_commands"),
    ("robocup97.world.physics", "_prepare_velocities"),
    ("robocup97.referee", "_drive_on"),
    ("robocup97.vision.sight", "_geometric_frame"),
    ("robocup97.kit.blobs", "observed_points5"),
)
#: Length (s) of the warm-up match of each pairing: enough steps to reach the kernels of
#: the teams' and the env's usual paths (kick-off, play, the link's noise).
WARM_UP_SECONDS = 2.0
#: A first run's extra wall time (the compiling) on an otherwise idle machine, in units of
#: the CPU time a probe kernel's compile takes just before it (CPU time: one short wall-time
#: sample swung 0.4-2.6 s with the load), by the number of warm-up processes. From
#: ``python -m robocup97.bench coldstart --warm-up-processes 1,2`` on the 2-core build
#: machine (the main job, probe 0.40-0.45 s CPU): one process, the first run's extra CPU
#: 83 s; two, its longest path about 60 s (the extra CPU less the shorter half's share of
#: the halves' CPU, ``python -m robocup97.bench.compile --halves``). A loaded machine waits longer.
COMPILE_PER_PROBE: dict[int, float] = {1: 200.0, 2: 145.0}
#: The seed of the stand-ins' random driving and of the teams' sampled observations.
WARM_UP_SEED = 0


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


def cores() -> int:
    """The cores this process may run on (its affinity where the system says, else all)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def _probe_seconds() -> float:
    """CPU seconds this process takes now to compile a small kernel (never cached)."""

    def probe(x, n):
        total = 0.0
        for k in range(n):
            total += math.sin(x * k) / (1.0 + k)
        return total

    start = time.process_time()
    njit(cache=False)(probe)(0.5, 3)
    return time.process_time() - start


def _any_team(ref: str) -> None:
    """A schedule's team check that builds no team (building one compiles its kernels)."""
    return None


def warm_up(
    schedule: object = "robocup97",
    vision: str | None = None,
    announce: Callable[[str], None] | None = None,
    processes: int | None = None,
) -> float:
    """Before a run's matches start: if the kernels are not compiled yet, say so in one line
    (with an estimate) and compile what the ``schedule``'s matches run (a
    :class:`~robocup97.tournament.schedule.Schedule` or what
    :func:`~robocup97.tournament.schedule.load` takes; ``vision`` overrides its path): the
    two halves of the module docstring, in ``processes`` processes at once (default: two
    when this process may use two cores, else one, here). Returns the seconds spent (0 when
    every kernel is cached). ``announce`` takes the lines (default: stderr)."""
    if not needs_compiling():
        return 0.0
    start = time.perf_counter()
    n = min(2, cores()) if processes is None else processes
    estimate = COMPILE_PER_PROBE[2 if n > 1 else 1] * _probe_seconds()
    say = announce or (lambda line: print(line, file=sys.stderr, flush=True))
    # Said before anything is built (building a team compiles its kernels).
    where = "in two processes" if n > 1 else "in one process"
    say(
        f"robocup97: compiling the numba kernels for their first run (about {estimate:.0f} s here, "
        f"{where}; later runs load them from the cache)"
    )
    try:
        plan = schedule if isinstance(schedule, Schedule) else load(schedule, team_check=_any_team)
    except Exception:  # the run itself reports a bad schedule, in its own words
        return time.perf_counter() - start
    settings = dataclasses.replace(plan.settings, match_seconds=WARM_UP_SECONDS)
    if vision is not None:
        settings = dataclasses.replace(settings, vision=vision)
    pairings = list(dict.fromkeys((f.home, f.away) for f in plan.fixtures))
    # Read here, not in a half: importing a team module may run (so compile) a kernel of its own.
    lineups = _unbuilt_lineups(ref for pairing in pairings for ref in pairing)
    known = [(h, a) for h, a in pairings if h in lineups and a in lineups]
    ready = [(lineups[h], lineups[a]) for h, a in known if lineups[h] and lineups[a]]
    halves = {
        "vision's half": (vision_half, (ready, settings)),
        "the teams' half": (teams_half, (list(lineups), settings)),
    }
    outcomes = (_in_processes if n > 1 else _here)(halves)
    failed = [f"{name} ({why})" for name, (ok, why) in outcomes.items() if not ok]
    if failed:
        say(
            f"robocup97: the warm-up's {' and '.join(failed)} failed; "
            "the matches compile what was missed as they go"
        )
    for home, away in known:  # a line-up that needs its team built: a real match, alone, now
        if not (lineups[home] and lineups[away]):
            with contextlib.suppress(Exception):  # a team that cannot play is reported by the run itself
                play_match(home, away, seed=WARM_UP_SEED, rules=settings.rules(), noise=settings.noise,
                           vision_path=settings.vision)  # fmt: skip
    return time.perf_counter() - start


def _unbuilt_lineups(refs: Iterable[str]) -> dict[str, Lineup | None]:
    """:func:`robocup97.teams.unbuilt_lineup` of each reference that names a team (the run
    reports the others)."""
    lineups = {}
    for ref in dict.fromkeys(refs):
        with contextlib.suppress(Exception, SystemExit):  # a team module may call sys.exit() as it loads
            lineups[ref] = unbuilt_lineup(ref)
    return lineups


def _here(halves: dict[str, tuple[Callable[..., Any], tuple]]) -> dict[str, tuple[bool, Any]]:
    """Each half in this process, one after the other: ``(True, its value)`` or ``(False, why)``."""
    out = {}
    for name, (fn, args) in halves.items():
        try:
            out[name] = (True, fn(*args))
        except Exception as exc:
            out[name] = (False, describe(exc))
    return out


def _in_processes(halves: dict[str, tuple[Callable[..., Any], tuple]]) -> dict[str, tuple[bool, Any]]:
    """Each half in a match process of its own, all at once (as :func:`_here` reports them)."""
    procs: dict[str, isolate.MatchProcess] = {}
    out: dict[str, tuple[bool, Any]] = {}
    try:
        for name, (fn, args) in halves.items():
            try:
                procs[name] = isolate.MatchProcess()
                procs[name].submit(fn, *args)
            except Exception as exc:  # no process (or nothing to send it): that half is lost
                out[name] = (False, describe(exc))
        while len(out) < len(halves):
            for name, proc in procs.items():
                if name in out or (answer := proc.poll()) is None:
                    continue
                kind, value = answer
                if kind == "ok":
                    out[name] = (True, value)
                else:
                    out[name] = (False, describe(value) if kind == "raised" else f"its process {value.how()}")
            wait([p.conn for name, p in procs.items() if name not in out], timeout=isolate.POLL_S)
    finally:
        for proc in procs.values():
            proc.close()  # a busy one (Ctrl-C) is killed
    return out


# --- vision's half -------------------------------------------------------------------------


def vision_half(pairings: Sequence[tuple[Lineup, Lineup]], settings: MatchSettings) -> int:
    """A ``settings`` match of each pairing of line-ups between :func:`stand_in` s; returns
    how many were played."""
    for lineups in pairings:
        play_match(
            *(stand_in(lineup, WARM_UP_SEED + k) for k, lineup in enumerate(lineups)),
            seed=WARM_UP_SEED, rules=settings.rules(), noise=settings.noise, vision_path=settings.vision,
        )  # fmt: skip
    return len(pairings)


def stand_in(lineup: Lineup, seed: int) -> PolicyTeam:
    """A team of ``lineup``'s robots that drives at random (seeded), sending its actions in the
    forms a kit team does: Python ints (PWS primitives), tuples of floats (holonomic)."""
    env = parallel_env(home=lineup)  # built, never reset: for the action spaces only
    action_spaces = [env.action_space(agent) for agent in env.possible_agents[:TEAM_SIZE]]
    env.close()
    rng = np.random.default_rng(seed)

    def drive(observations: Sequence[Any], infos: Sequence[Any]) -> list[Any]:
        actions = []
        for space in action_spaces:
            if hasattr(space, "n"):  # Discrete: a PWS primitive id
                actions.append(int(rng.integers(space.n)))
            else:
                actions.append(tuple(rng.uniform(space.low, space.high).tolist()))
        return actions

    return PolicyTeam(lineup, drive)


# --- the teams' half -----------------------------------------------------------------------


def teams_half(refs: Sequence[str], settings: MatchSettings) -> int:
    """Build each team of ``refs`` and have it play a ``settings`` match's steps on
    :func:`sampled_steps`; returns how many teams did (a reference that loads no team, or a
    team that raises, is skipped: the run reports it)."""
    # The heartbeat of this match process (if it is one), allowed what the simulator is between
    # steps: a team's first build compiles for as long as vision's first step does.
    mark = isolate.marker()
    played = 0
    for ref in refs:
        mark.enter(0, isolate.DOING.index("loading"), isolate.ENGINE_LIMIT_S)
        try:
            team = load_team(ref)
        except TeamLoadError:
            continue
        finally:
            mark.leave()
        try:
            team.reset(WARM_UP_SEED)
            for observations, infos in sampled_steps(team.lineup(), settings):
                mark.enter(0, isolate.DOING.index("act()"), isolate.ENGINE_LIMIT_S)
                team.act(observations, infos)
                mark.leave()
            played += 1
        except Exception:
            mark.leave()
        finally:
            with contextlib.suppress(Exception):
                team.close()
    return played


def sampled_steps(lineup: Lineup, settings: MatchSettings) -> Iterator[tuple[tuple, tuple]]:
    """A ``settings`` match's steps as one team sees them, without an env stepping: each
    robot's observation drawn (seeded) from its observation space, and the infos a match
    gives (``info_mode="rich"``, see :class:`robocup97.env.RoboCup97Env`), a kick-off
    event where each half starts, no goal, every frame clean."""
    env = parallel_env(
        home=lineup, noise=settings.noise, observation_options={"vision_path": settings.vision}
    )
    spaces = [env.observation_space(agent) for agent in env.possible_agents[:TEAM_SIZE]]
    env.close()
    for k, space in enumerate(spaces):
        space.seed(WARM_UP_SEED + k)
    defaults = [dict(mode_class(mode).info_defaults) for mode in lineup.observations]
    rules = settings.rules()
    starts = rules.half_starts()
    for step in range(rules.match_steps):
        half = sum(step >= s for s in starts) - 1  # 0-based, as the referee counts
        time_s = step * STEP_SECONDS
        events: tuple[Event, ...] = ()
        if step in starts:  # the referee's kick-off (after its half-time, but at the start)
            kickoff = Event(step, time_s, EventKind.KICKOFF, team=TEAM_NAMES[half % 2])
            events = (Event(step, time_s, EventKind.HALF_TIME), kickoff) if step else (kickoff,)
        common = {
            "step": step, "half": half, "kickoff": bool(events), "goals_for": 0, "goals_against": 0,
            "time": time_s, "score": {"home": 0, "away": 0}, "events": events,
        }  # fmt: skip
        infos = tuple({**d, **common, **({"frame_noise": FRAME_KINDS[0]} if d else {})} for d in defaults)
        yield tuple(space.sample() for space in spaces), infos
