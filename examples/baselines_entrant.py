"""A newcomer's row in the baselines table: the paper's Q-learning without LEM.

    python -m robocup97.train baselines --entrant examples/baselines_entrant.py:NO_LEM \
        --policies rules paper no_lem --csv no_lem.csv

An :class:`~robocup97.learning.benchmark.Entrant` names the row, says what it trains on and
with what budget, and gives ``train(seed, steps)``, which returns the trained policy. A
learner whose policy is a table over the 360 shooting states returns a ``TablePolicy``
(the evaluation, the keeper episodes and the matches then play it as they play the paper's
tables); any other policy implements ``shoot``, ``keeper`` and ``team`` itself
(:class:`robocup97.learning.benchmark.Policy`). Here the learner is the project's own
Q(lambda) trainer with the schedule ``none``: episodes start anywhere, no easy missions.
"""

from __future__ import annotations

import time

from robocup97.learning.benchmark import Entrant, TablePolicy
from robocup97.learning.trainer import train_shooting


def train(seed: int, steps: int) -> TablePolicy:
    wall, cpu = time.perf_counter(), time.process_time()
    table = train_shooting(steps, seed, "none").table
    return TablePolicy(table, env_steps=steps, wall_seconds=time.perf_counter() - wall,
                       cpu_seconds=time.process_time() - cpu)  # fmt: skip


NO_LEM = Entrant("no_lem", train, env="training world", budget=6_000_000, quick_budget=50_000,
                 about="the paper's Q(lambda) without LEM: every episode starts anywhere")  # fmt: skip
