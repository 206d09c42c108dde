"""Full-match speed of the env in each observation mode against a bare pymunk loop, same run.

The bare loop replays the very same motion in the same pymunk space: it writes the
body velocities the env wrote at each step (recorded in an unmeasured run) with one
batched pymunk call and takes the same substeps; no drive, referee, observations or
PettingZoo dicts. The ratio is the env's overhead factor. Times are CPU time of this
process (``time.process_time``), so a loaded machine slows both sides alike; the wall
time of the ``truth`` match is printed too.

Rows: ``truth`` (the default env, clean), ``state`` and ``blobs`` (all ten robots seeing
through their cameras on the geometric path, the 1997 link noise). Issue targets: a full
``truth`` match under 2 s, and at most 1.5x the bare replay. Then the ``truth`` step by
stage (:mod:`robocup97.bench.stages`' CPU counters, about a microsecond a call, which
``loop`` holds with the step's reward and end dicts), beside the same run's bare replay.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import numpy as np
import pymunk.batch

import robocup97
from robocup97.field import STEP_SECONDS
from robocup97.world import physics

#: The clock of every figure (CPU seconds of this process).
CPU_CLOCK: Callable[[], float] = time.process_time
#: The observation modes measured, with the link noise each runs under.
MODES: tuple[tuple[str, str], ...] = (("truth", "clean"), ("state", "robocup97"), ("blobs", "robocup97"))


def _random_plan(steps: int, seed: int) -> list[list[int]]:
    return np.random.default_rng(seed).integers(0, 9, size=(steps, 10)).tolist()


def _env(steps: int, observation: str = "truth", noise: str = "clean") -> robocup97.RoboCup97Env:
    if observation == "truth":
        return robocup97.parallel_env(max_cycles=steps)
    home = robocup97.Lineup("home", observations=(observation,) * 5)
    away = robocup97.Lineup("away", observations=(observation,) * 5)
    return robocup97.parallel_env(home=home, away=away, noise=noise, max_cycles=steps)


def env_match(
    steps: int,
    seed: int,
    record: bool = False,
    observation: str = "truth",
    noise: str = "clean",
    clock: Callable[[], float] = time.perf_counter,
) -> tuple[float, list[np.ndarray]]:
    """Seconds (of ``clock``) for one match of ``steps`` through the Parallel API with random
    actions, and (if ``record``) the velocity records the env wrote to pymunk at each step."""
    env = _env(steps, observation, noise)
    env.reset(seed=seed)
    agents = env.possible_agents
    written = []
    start = clock()
    for row in _random_plan(steps, seed):
        env.step(dict(zip(agents, row)))
        if record:
            written.append(env.physics._velocities.copy())
    return clock() - start, written


def bare_pymunk(
    steps: int, seed: int, written: list[np.ndarray], clock: Callable[[], float] = time.perf_counter
) -> float:
    """Seconds (of ``clock``) for pymunk alone to replay the same motion of the same bodies."""
    env = _env(steps)
    env.reset(seed=seed)
    space, substeps = env.physics.space, env.world.substeps
    dt = STEP_SECONDS / substeps
    velocities = np.zeros_like(written[0])
    buffer = pymunk.batch.Buffer()
    buffer.set_float_buf(velocities)
    start = clock()
    for record in written:
        velocities[:] = record
        pymunk.batch.set_space_bodies(space, physics._WRITE, buffer)
        for _ in range(substeps):
            space.step(dt)
    return clock() - start


def truth_stages(steps: int, seed: int) -> dict[str, float]:
    """CPU microseconds a step of each stage of one ``truth`` match (random actions): the
    env's action checks, physics (drive, substeps, exchange), referee, snapshot, the
    observations with their dicts, and ``loop`` (the rest of the step and the driver)."""
    from robocup97.bench import stages

    env = _env(steps)
    env.reset(seed=seed)
    agents = env.possible_agents
    plan = [dict(zip(agents, row)) for row in _random_plan(steps, seed)]
    with stages.timed_stages(None) as totals:
        start = time.process_time_ns()
        for actions in plan:
            env.step(actions)
        cpu = time.process_time_ns() - start
    used = {stage: ns for stage, ns in totals.items() if ns}
    used["loop"] = cpu - sum(used.values())
    return {stage: ns / steps / 1e3 for stage, ns in used.items()}


def run(quick: bool = False) -> None:
    steps = 3000 if quick else round(robocup97.MatchRules().match_seconds / STEP_SECONDS)
    repeats = 3 if quick else 5
    times: dict[str, list[float]] = {mode: [] for mode, _ in MODES}
    ratios: dict[str, list[float]] = {mode: [] for mode, _ in MODES}
    bare_times, walls = [], []
    for r in range(repeats):
        _, written = env_match(steps, r, record=True)
        walls.append(env_match(steps, r)[0])
        b = bare_pymunk(steps, r, written, clock=CPU_CLOCK)
        bare_times.append(b)
        for mode, noise in MODES:
            e, _ = env_match(steps, r, observation=mode, noise=noise, clock=CPU_CLOCK)
            times[mode].append(e)
            ratios[mode].append(e / b)
    bare_s = statistics.median(bare_times)
    print(f"match of {steps} steps (5 v 5, random actions), CPU time, median of {repeats}:")
    print(f"  bare pymunk, same bodies   {bare_s:7.3f} s   {steps / bare_s:9.0f} steps/s")
    for mode, noise in MODES:
        e = statistics.median(times[mode])
        print(
            f"  env, {mode:6s} ({noise:9s})   {e:7.3f} s   {steps / e:9.0f} steps/s   "
            f"{statistics.median(ratios[mode]):5.2f}x bare (median of per-run ratios)"
        )
    print(f"  truth match wall time      {statistics.median(walls):7.3f} s")
    staged = truth_stages(steps, 0)
    print(f"  truth step by stage, CPU us a step (pymunk alone: {bare_s / steps * 1e6:.1f}):")
    for stage, us in staged.items():
        print(f"    {stage:14s} {us:6.1f}")
    if not quick:
        print("  targets: truth match < 2 s; truth <= 1.5x bare")
