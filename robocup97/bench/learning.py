"""Training throughput and the wall time of the Figure 7 reproduction (issue 4).

* steps/s of the numba training loop (shooting, LEM schedule), median of repeats after
  a warm-up that compiles the kernels;
* steps/s of the full pymunk env with ten robots (one in ``state`` mode, as the learner
  would be) in the same run, and the ratio;
* wall time of the whole Figure 7 run (three curves of 6 M steps; ``quick``: 0.5 M).
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from robocup97.learning.figure7 import run_figure7
from robocup97.learning.trainer import train_shooting


def training_rate(steps: int, repeats: int) -> list[float]:
    train_shooting(50_000, 0, "lem")  # compile (or load the cache) outside the clock
    rates = []
    for k in range(repeats):
        start = time.perf_counter()
        train_shooting(steps, 100 + k, "lem")
        rates.append(steps / (time.perf_counter() - start))
    return rates


def env_rate(steps: int, repeats: int) -> list[float]:
    from robocup97 import Lineup, parallel_env
    from robocup97.field import ATTACKER

    home = Lineup("learners", (ATTACKER,) * 5, ("state",) + ("truth",) * 4)
    rates = []
    for k in range(repeats):
        env = parallel_env(home=home, max_cycles=steps + 1, noise="clean")
        env.reset(seed=k)
        plan = np.random.default_rng(k).integers(0, 9, size=(steps, len(env.agents))).tolist()
        agents = env.agents
        start = time.perf_counter()
        for row in plan:
            env.step(dict(zip(agents, row)))
        rates.append(steps / (time.perf_counter() - start))
        env.close()
    return rates


def run(quick: bool = False) -> None:
    steps, repeats = (200_000, 3) if quick else (1_000_000, 5)
    train = training_rate(steps, repeats)
    env = env_rate(300 if quick else 2000, 3)
    t_med, e_med = statistics.median(train), statistics.median(env)
    print(f"training world: {t_med:,.0f} steps/s (median of {repeats} x {steps:,}; min {min(train):,.0f})")
    print(
        f"pymunk env, 10 robots: {e_med:,.0f} steps/s (median of 3); "
        f"training world / env = {t_med / e_med:,.0f}x"
    )
    curve_steps = 500_000 if quick else 6_000_000
    figure = run_figure7(curve_steps, 1997)
    total = 3 * curve_steps
    print(
        f"Figure 7 ({len(figure.runs)} curves x {curve_steps:,} steps): {figure.wall_seconds:.1f} s wall "
        f"({total / figure.wall_seconds:,.0f} steps/s); target < 180 s"
    )
