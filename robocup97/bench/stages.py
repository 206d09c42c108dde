"""Where a Table 1 match's time goes: CPU per step of each stage, against the bare pymunk replay.

One Table 1 fixture after another is played through :func:`robocup97.match.play_match`
(the tournament's own settings: ``robocup97`` link noise, the geometric path, rich
infos) with a CPU-time counter around each stage's call, and the bare pymunk replay of
:mod:`robocup97.bench.world` runs in the same process, so the ratios hold on a loaded
machine. The counters cost about a microsecond a call (two ``process_time_ns`` reads);
the match's own CPU time is measured in a separate, untimed play of the same fixture.

Stages: ``vision`` (the shared sight's compiled frame for all ten cameras),
``observations`` (the rest of the observation modes and the info dicts), ``physics``
(the drive commands, pymunk's substeps and the batched state exchange), ``actions``
(the env's action checks), ``snapshot``, ``referee``, ``trackies`` (the Trackies' own
``act``: the goalie's rules and the four learned attackers) and ``teams`` (the opponent's
``act`` and both guards); ``loop`` is the rest (the match loop, the env's reward dicts).
"""

from __future__ import annotations

import contextlib
import statistics
import time
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
import pymunk.batch

from robocup97.field import STEP_SECONDS
from robocup97.world.physics import _READ as _READ_FIELDS
from robocup97.world.physics import Physics

_Fields = pymunk.batch.BodyFields

#: (stage, module, class, method): the calls timed, outermost first within a stage.
TIMED: tuple[tuple[str, str, str, str], ...] = (
    ("vision", "robocup97.vision.observe", "_SharedSight", "see"),
    ("observations", "robocup97.env", "RoboCup97Env", "_observe"),
    ("physics", "robocup97.world.physics", "Physics", "step"),
    ("actions", "robocup97.env", "RoboCup97Env", "_set_commands"),
    ("snapshot", "robocup97.env", "RoboCup97Env", "snapshot"),
    ("referee", "robocup97.referee", "Referee", "judge"),
    ("teams", "robocup97.match.guard", "Guard", "act"),
    ("trackies", "robocup97_teams.trackies", "Trackies", "act"),
)
#: Stages timed inside another stage's call (subtracted from it).
INSIDE = {"vision": "observations", "trackies": "teams"}


@contextlib.contextmanager
def timed_stages(motion: list[Any] | None) -> Iterator[dict[str, int]]:
    """Wrap every :data:`TIMED` method with a CPU-time counter (yields ``{stage: ns}``) and
    append to ``motion`` the physics, then each step's body state and written velocities
    (``None``: record nothing, so the physics stage holds no copies)."""
    import importlib

    totals = dict.fromkeys([stage for stage, *_ in TIMED], 0)
    saved = []
    for stage, module, cls_name, method in TIMED:
        cls = getattr(importlib.import_module(module), cls_name)
        original = cls.__dict__[method]
        saved.append((cls, method, original))
        if method == "step" and cls_name == "Physics" and motion is not None:
            original = _recorder(original, motion)
        setattr(cls, method, _counter(original, stage, totals))
    try:
        yield totals
    finally:
        for cls, method, original in saved:
            setattr(cls, method, original)


def _recorder(step: Callable, motion: list[Any]) -> Callable:
    def recorded(physics: Physics, commands: np.ndarray) -> None:
        if not motion:
            motion.append(physics)
        state = physics._raw.copy()  # the bodies now (after any kick-off placement)
        step(physics, commands)
        motion.append((state, physics._velocities.copy()))

    return recorded


def _counter(function: Callable, stage: str, totals: dict[str, int]) -> Callable:
    clock = time.process_time_ns

    def timed(*args: Any, **kwargs: Any) -> Any:
        start = clock()
        try:
            return function(*args, **kwargs)
        finally:
            totals[stage] += clock() - start

    return timed


def fixture_cpu(away: str, seconds: float, seed: int) -> float:
    """CPU seconds of one Trackies v ``away`` match of ``seconds``."""
    from robocup97.match import play_match
    from robocup97.referee import MatchRules

    start = time.process_time()
    play_match("trackies", away, seed=seed, rules=MatchRules(match_seconds=seconds))
    return time.process_time() - start


def fixture_stages(away: str, seconds: float, seed: int) -> tuple[dict[str, int], list[Any]]:
    """The same match with every stage timed: ``{stage: CPU ns}`` (``loop``: what no stage
    holds, the match loop and the env's reward and end dicts) and its recorded motion."""
    from robocup97.match import play_match
    from robocup97.referee import MatchRules

    motion: list[Any] = []
    with timed_stages(motion) as totals:
        start = time.process_time_ns()
        play_match("trackies", away, seed=seed, rules=MatchRules(match_seconds=seconds))
        cpu = time.process_time_ns() - start
    totals["loop"] = cpu - sum(v for k, v in totals.items() if k not in INSIDE)
    return dict(totals), motion


def bare_replay(motion: list[Any], bare: Physics | None = None) -> float:
    """CPU seconds for pymunk alone to replay a recorded match: a fresh space of the same
    bodies (or ``bare``'s), each step one batched write of every body's state then the
    same substeps."""
    recorded = motion[0]
    bare = bare or Physics(recorded.specs, recorded.world)
    fields = _Fields.POSITION | _Fields.ANGLE | _Fields.VELOCITY | _Fields.ANGULAR_VELOCITY
    layout = pymunk.batch.get_body_layout(fields)
    read = pymunk.batch.get_body_layout(_READ_FIELDS)
    # Columns of the write record: position and angle from the state, velocities as written.
    state_cols = [read[_Fields.POSITION][0], read[_Fields.POSITION][0] + 1, read[_Fields.ANGLE][0]]
    write_state = [layout[_Fields.POSITION][0], layout[_Fields.POSITION][0] + 1, layout[_Fields.ANGLE][0]]
    vel = layout[_Fields.VELOCITY][0]
    write_vel = [vel, vel + 1, layout[_Fields.ANGULAR_VELOCITY][0]]
    records = []
    for state, velocities in motion[1:]:
        record = np.zeros((state.shape[0], layout.float_stride))
        record[:, write_state] = state[:, state_cols]
        record[:, write_vel] = velocities[:, np.argsort(bare._write_order)]
        records.append(record)
    buffer_array = np.zeros_like(records[0])
    buffer = pymunk.batch.Buffer()
    buffer.set_float_buf(buffer_array)
    space, substeps, dt = bare.space, bare.world.substeps, STEP_SECONDS / bare.world.substeps
    start = time.process_time()
    for record in records:
        buffer_array[:] = record
        pymunk.batch.set_space_bodies(space, fields, buffer)
        for _ in range(substeps):
            space.step(dt)
    return time.process_time() - start


def run(quick: bool = False) -> None:
    from robocup97.tournament.schedule import load

    fixtures = [f.away for f in load("robocup97").fixtures]
    seconds = 60.0 if quick else 120.0
    steps = round(seconds / STEP_SECONDS)
    fixture_cpu(fixtures[0], 2.0, 0)  # compiled kernels and teams loaded before timing
    cpu, bare, staged = [], [], []
    for k, away in enumerate(fixtures):
        cpu.append(fixture_cpu(away, seconds, k))
        totals, motion = fixture_stages(away, seconds, k)
        staged.append(totals)
        bare.append(statistics.median(bare_replay(motion) for _ in range(3)))
    ratios = [c / b for c, b in zip(cpu, bare)]
    print(f"Table 1 fixtures, Trackies v each, {seconds:g} s matches ({steps} steps), CPU time a step:")
    print("  fixture                     match us   bare pymunk us (same motion)   ratio")
    for away, c, b, r in zip(fixtures, cpu, bare, ratios):
        print(f"    v {away:20s}   {c / steps * 1e6:7.1f}   {b / steps * 1e6:7.1f}   {r:5.2f}x")
    print(f"  Table 1 match / its bare physics: {statistics.median(ratios):.2f}x (median; target <= 4x)")
    print("  stages, us a step, median over the fixtures (min-max); timed play, the counters' cost in loop:")
    for stage in staged[0]:
        values = []
        for totals in staged:
            own = totals[stage] - sum(totals[s] for s, outer in INSIDE.items() if outer == stage)
            values.append(own / steps / 1e3)
        print(f"    {stage:14s} {statistics.median(values):7.1f}   ({min(values):.1f}-{max(values):.1f})")
