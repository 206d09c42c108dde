"""Full-match speed of the env in ``truth`` mode against a bare pymunk loop, same run.

The bare loop replays the very same motion in the same pymunk space: it writes the
body velocities the env wrote at each step (recorded in an unmeasured run) with one
batched pymunk call and takes the same substeps; no drive, referee, observations or
PettingZoo dicts. The ratio is the env's overhead factor; the issue's targets are a full
match under 2 s and a ratio of at most 4.
"""

from __future__ import annotations

import statistics
import time

import numpy as np
import pymunk.batch

import robocup97
from robocup97.field import STEP_SECONDS
from robocup97.world import physics


def _random_plan(steps: int, seed: int) -> list[list[int]]:
    return np.random.default_rng(seed).integers(0, 9, size=(steps, 10)).tolist()


def env_match(steps: int, seed: int, record: bool = False) -> tuple[float, list[np.ndarray]]:
    """Seconds for one match of ``steps`` through the Parallel API with random actions,
    and (if ``record``) the velocity records the env wrote to pymunk at each step."""
    env = robocup97.parallel_env(max_cycles=steps)
    env.reset(seed=seed)
    agents = env.possible_agents
    written = []
    start = time.perf_counter()
    for row in _random_plan(steps, seed):
        env.step(dict(zip(agents, row)))
        if record:
            written.append(env.physics._velocities.copy())
    return time.perf_counter() - start, written


def bare_pymunk(steps: int, seed: int, written: list[np.ndarray]) -> float:
    """Seconds for pymunk alone to replay the same motion of the same bodies."""
    env = robocup97.parallel_env(max_cycles=steps)
    env.reset(seed=seed)
    space, substeps = env.physics.space, env.world.substeps
    dt = STEP_SECONDS / substeps
    velocities = np.zeros_like(written[0])
    buffer = pymunk.batch.Buffer()
    buffer.set_float_buf(velocities)
    start = time.perf_counter()
    for record in written:
        velocities[:] = record
        pymunk.batch.set_space_bodies(space, physics._WRITE, buffer)
        for _ in range(substeps):
            space.step(dt)
    return time.perf_counter() - start


def run(quick: bool = False) -> None:
    steps = 3000 if quick else round(robocup97.MatchRules().match_seconds / STEP_SECONDS)
    repeats = 3 if quick else 5
    env_times, bare_times, ratios = [], [], []
    for r in range(repeats):
        _, written = env_match(steps, r, record=True)
        e, _ = env_match(steps, r)
        b = bare_pymunk(steps, r, written)
        env_times.append(e)
        bare_times.append(b)
        ratios.append(e / b)
    env_s, bare_s = statistics.median(env_times), statistics.median(bare_times)
    print(f"match of {steps} steps (5 v 5, truth, random actions), median of {repeats}:")
    print(f"  env (ParallelEnv API)    {env_s:7.3f} s   {steps / env_s:9.0f} steps/s")
    print(f"  bare pymunk, same bodies {bare_s:7.3f} s   {steps / bare_s:9.0f} steps/s")
    print(f"  env / bare ratio         {statistics.median(ratios):7.2f} x  (median of per-run ratios)")
    if not quick:
        print("  targets: full match < 2 s; ratio <= 4 x")
