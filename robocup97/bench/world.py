"""Full-match speed of the env in ``truth`` mode against a bare pymunk loop, same run.

The bare loop steps the very same pymunk space (same bodies, substeps and dt) with
nothing else: no drive, referee, observations or PettingZoo dicts. The ratio is the
env's overhead factor; the issue's targets are a full match under 2 s and a ratio of
at most 4.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

import robocup97
from robocup97.field import STEP_SECONDS


def env_match(steps: int, seed: int) -> float:
    """Seconds for one match of ``steps`` through the Parallel API with random actions."""
    env = robocup97.parallel_env(max_cycles=steps)
    env.reset(seed=seed)
    agents = env.possible_agents
    primitives = np.random.default_rng(seed).integers(0, 9, size=(steps, len(agents))).tolist()
    start = time.perf_counter()
    for row in primitives:
        env.step(dict(zip(agents, row)))
    return time.perf_counter() - start


def bare_pymunk(steps: int, seed: int) -> float:
    """Seconds for the same number of steps of the same pymunk space, physics only."""
    env = robocup97.parallel_env(max_cycles=steps)
    env.reset(seed=seed)
    space, substeps = env.physics.space, env.world.substeps
    dt = STEP_SECONDS / substeps
    start = time.perf_counter()
    for _ in range(steps):
        for _ in range(substeps):
            space.step(dt)
    return time.perf_counter() - start


def run(quick: bool = False) -> None:
    steps = 3000 if quick else round(robocup97.MatchRules().match_seconds / STEP_SECONDS)
    repeats = 3 if quick else 5
    env_times, bare_times, ratios = [], [], []
    for r in range(repeats):
        e, b = env_match(steps, r), bare_pymunk(steps, r)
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
