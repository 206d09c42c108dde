"""A table learned in the numba training world scores in the full pymunk env.

One learning attacker (home_0, ``state`` observations through its own camera, clean
link) against an empty goal; the nine other robots are parked against the side walls
of the far half and stand still. The starts are the training world's S1 starts from
which the learned policy scores there; in the env the same policy, through the env's
vision and pymunk physics, must score from a good share of them and more often than
the random policy does.
"""

from __future__ import annotations

import numpy as np
import pytest

from robocup97 import Lineup, MatchRules, parallel_env
from robocup97.field import ATTACKER, WORLD
from robocup97.learning.lem import S1
from robocup97.learning.policy import HeldPrimitiveController, QTable
from robocup97.learning.trainer import DEFAULT_SETTINGS, run_from, start_episode, train_shooting
from robocup97.learning.trainworld import train_params
from robocup97.world.drive import PWS_STOP

EPISODE_STEPS = 300
N_STARTS = 6


def _parking() -> list[tuple[float, float, float]]:
    """Poses for the nine bystanders: along both side walls of the blue (-x) half."""
    hw = WORLD.field.half_width - 0.3
    xs = (-3.5, -2.7, -1.9, -1.1, -0.4)
    spots = [(x, hw, 0.0) for x in xs] + [(x, -hw, 0.0) for x in xs[:4]]
    return spots


def _easy_starts(q: np.ndarray, n: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """S1 starts (ball in the attacking half) from which the greedy policy scores in the training world."""
    p = train_params()
    rng = np.random.default_rng(2024)
    starts = []
    robot, ball, memory = np.zeros(6), np.zeros(4), np.zeros(2, dtype=np.int64)
    for _ in range(4000):
        start_episode(robot, ball, memory, S1, p, rng)
        if ball[0] < 0.5 or robot[0] < 0.5:
            continue  # keep the play away from the parked robots
        r, b = robot.copy(), ball.copy()
        scored, _ = run_from(
            q, p, np.random.default_rng(0), r, b, DEFAULT_SETTINGS.max_hold_steps, EPISODE_STEPS
        )
        if scored:
            starts.append((robot.copy(), ball.copy()))
        if len(starts) == n:
            break
    return starts


def _play_in_env(table, starts, seed: int, random_policy: bool) -> int:
    home = Lineup("learners", (ATTACKER,) * 5, ("state",) + ("truth",) * 4)
    away = Lineup("bystanders", (ATTACKER,) * 5, ("truth",) * 5)
    env = parallel_env(home=home, away=away, rules=MatchRules(), noise="clean")
    goals = 0
    for k, (robot, ball) in enumerate(starts):
        obs, _ = env.reset(seed=seed + k)
        assert env.snapshot().attacks[0].sign == 1  # home attacks +x, as in training
        for i, (x, y, h) in enumerate(_parking()):
            env.physics.place_robot(1 + i, x, y, h)
        env.physics.place_robot(0, float(robot[0]), float(robot[1]), float(robot[2]))
        env.physics.place_ball(float(ball[0]), float(ball[1]))
        env.physics.read()
        # The random policy is the same held-primitive controller over an all-zero table:
        # every state change draws a uniformly random primitive.
        values = np.zeros_like(table.values) if random_policy else table.values
        controller = HeldPrimitiveController(QTable(values, table.meta), rng=np.random.default_rng(k))
        actions = {agent: PWS_STOP for agent in env.agents}
        obs, *_ = env.step(actions)  # one frame so the camera sees the new placement
        for _ in range(EPISODE_STEPS):
            state = int(obs["home_0"][0])
            actions["home_0"] = controller.act(state)
            obs, rewards, *_ = env.step(actions)
            if rewards["home_0"] != 0:
                goals += rewards["home_0"] > 0
                break
    env.close()
    return goals


@pytest.fixture(scope="module")
def learned():
    return train_shooting(3_000_000, 7, "partial").table


def test_learned_table_scores_in_the_full_env(learned):
    starts = _easy_starts(learned.values, N_STARTS)
    assert len(starts) == N_STARTS
    goals = _play_in_env(learned, starts, seed=5, random_policy=False)
    random_goals = _play_in_env(learned, starts, seed=5, random_policy=True)
    print(f"learned: {goals}/{N_STARTS}, random: {random_goals}/{N_STARTS}")
    assert goals >= N_STARTS // 2
    assert goals > random_goals
