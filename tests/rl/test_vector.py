"""The vectorised training-world env: its decisions, its spaces, and a policy learnt there
scoring in the full pymunk env."""

from __future__ import annotations

import numpy as np
import pytest

from robocup97.learning.lem import S1
from robocup97.learning.policy import HeldPrimitiveController, QTable
from robocup97.learning.qlearning import LearningSettings
from robocup97.learning.qtable import make_meta
from robocup97.rl import scenario_env
from robocup97.rl.vector import OBSERVATION_SPACE, ShootVector, observations
from tests.rl.vector_contract import (
    check_bad_actions_and_sizes_are_named,
    check_standing_still_holds_to_the_limit_and_times_out,
    check_the_same_seed_gives_the_same_episodes,
)


def test_a_robot_standing_still_holds_each_decision_to_the_limit_and_times_out():
    # Nothing moves, so the state never changes: every decision lasts max_hold world
    # steps and an episode of episode_steps is episode_steps / max_hold decisions.
    settings = LearningSettings(max_hold_steps=30, episode_steps=120)
    check_standing_still_holds_to_the_limit_and_times_out(ShootVector(3, settings=settings), seed=1)


def test_observations_are_the_state_mode_of_a_robot_alone_on_the_field():
    obs = observations(np.array([0, 31, 359]))
    np.testing.assert_array_equal(obs, [[0, 0, 0, 9, 0], [31, 1, 1, 9, 0], [359, 11, 29, 9, 0]])
    vector = ShootVector(8, start_sets=(S1,))
    for o in vector.reset(seed=3):
        assert OBSERVATION_SPACE.contains(o)
        assert o[1] < 9  # every start has the ball in view


def test_the_same_seed_gives_the_same_episodes():
    check_the_same_seed_gives_the_same_episodes(ShootVector)


def test_bad_actions_and_settings_are_named():
    check_bad_actions_and_sizes_are_named(ShootVector)
    with pytest.raises(ValueError, match="start_sets"):
        ShootVector(2, start_sets=(7,))


def _learn_on_the_vector(decisions: int, seed: int) -> np.ndarray:
    """Every-visit Monte Carlo control (epsilon 0.1, alpha 0.1, gamma 0.7 a decision) on
    ShootVector's S1 starts: the smallest learner that learns there in seconds."""
    n = 64
    vector = ShootVector(n, start_sets=(S1,))
    rng = np.random.default_rng(seed)
    q = np.zeros((360, 9))
    s = vector.reset(seed=seed)[:, 0]
    paths: list[list[tuple[int, int]]] = [[] for _ in range(n)]
    for _ in range(decisions // n):
        greedy = (q[s] + 1e-9 * rng.random((n, 9))).argmax(axis=1)  # ties at random
        a = np.where(rng.random(n) < 0.1, rng.integers(0, 9, n), greedy)
        obs, rewards, terminated, truncated, _ = vector.step(a)
        for i in range(n):
            paths[i].append((s[i], a[i]))
            if terminated[i] or truncated[i]:
                value = float(rewards[i])
                for state, action in reversed(paths[i]):
                    q[state, action] += 0.1 * (value - q[state, action])
                    value *= 0.7
                paths[i] = []
        s = obs[:, 0]
    return q


def _goals_in_pymunk(values: np.ndarray, episodes: int) -> int:
    env = scenario_env("shoot", observation="state", start_sets=(S1,))
    table = QTable(values, make_meta("shooting", values, gamma=0.8, steps=0, seed=0))
    goals = 0
    for k in range(episodes):
        obs, _ = env.reset(seed=100 + k)
        controller = HeldPrimitiveController(table, rng=np.random.default_rng(k))
        while env.agents:
            obs, rewards, terminations, *_ = env.step({"home_1": controller.act(int(obs["home_1"][0]))})
        goals += bool(terminations["home_1"] and rewards["home_1"] > 0)
    env.close()
    return goals


def test_a_policy_learnt_on_the_vector_env_scores_in_the_full_pymunk_env():
    q = _learn_on_the_vector(100_000, seed=5)
    episodes = 60
    learnt = _goals_in_pymunk(q, episodes)
    random = _goals_in_pymunk(np.zeros_like(q), episodes)
    print(f"learnt on the vector env: {learnt}/{episodes} in pymunk; random {random}/{episodes}")
    assert learnt >= 5
    assert learnt > 2 * random
