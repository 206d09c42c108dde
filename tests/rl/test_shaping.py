"""Reward shaping: off by default, potential-based progress and approach, touches, copies."""

from __future__ import annotations

import math
import pickle

import gymnasium as gym
import numpy as np
import pytest

import robocup97
import robocup97.rl
from robocup97 import MatchRules
from robocup97.learning.lem import S1
from robocup97.rl import ShapedReward, ShapedRewards, scenario_env


def _distances(env):
    m = env.env
    ball, robot = m.physics.ball[:2], m.physics.robots[1, :2]
    goal = np.array([m.referee.attacks[0].sign * m.world.field.half_length, 0.0])
    return float(np.hypot(*(goal - ball))), float(np.hypot(*(ball - robot)))


def test_the_envs_own_rewards_are_the_goal_rewards():
    env = scenario_env("shoot", start_sets=(S1,))
    env.reset(seed=1)
    rewards = []
    while env.agents:
        _, r, *_ = env.step({"home_1": 8})
        rewards.append(r["home_1"])
    assert set(rewards) <= {0.0, 1.0, -1.0}


def test_progress_and_approach_telescope_to_the_distances_gained():
    plain = scenario_env("shoot", start_sets=(S1,))
    env = ShapedRewards(scenario_env("shoot", start_sets=(S1,)), progress=0.5, approach=0.25, touch=0.0)
    for seed in range(4):
        env.reset(seed=seed)
        plain.reset(seed=seed)
        goal0, ball0 = _distances(env.env)
        total, raw = 0.0, 0.0
        for _ in range(200):
            _, r, _, _, infos = env.step({"home_1": 8})
            _, r0, *_ = plain.step({"home_1": 8})
            total += r["home_1"]
            raw += r0["home_1"]
            assert math.isclose(r["home_1"] - r0["home_1"], infos["home_1"]["shaping"], abs_tol=1e-12)
            if not env.agents:
                break
        goal1, ball1 = _distances(env.env)
        if env.agents:  # no goal: the ball was not re-placed
            assert math.isclose(total - raw, 0.5 * (goal0 - goal1) + 0.25 * (ball0 - ball1), abs_tol=1e-9)


def test_touches_are_paid_to_the_toucher():
    env = ShapedRewards(scenario_env("shoot", start_sets=(S1,)), progress=0.0, approach=0.0, touch=1.0)
    paid = []
    for seed in range(6):
        env.reset(seed=seed)
        bonus = 0.0
        while env.agents:
            *_, infos = env.step({"home_1": 8})
            bonus += infos["home_1"]["shaping"]
        assert bonus == env.env.env.robot_stats()["touches"][1]  # one per contact start
        paid.append(bonus)
    assert max(paid) >= 1


def test_no_shaping_across_a_kickoff():
    env = ShapedRewards(robocup97.parallel_env(rules=MatchRules(match_seconds=20.0)))
    env.reset(seed=0)
    m = env.env
    m.physics.place_ball(m.world.field.half_length - 0.3, 0.0, 3.0, 0.0)
    m.physics.place_robot(5, 0.0, -2.0, 0.0)
    for _ in range(30):
        _, rewards, _, _, infos = env.step(dict.fromkeys(env.agents, 4))
        if infos["home_0"]["kickoff"]:
            break
    assert infos["home_0"]["kickoff"] and rewards["home_0"] == 1.0 and infos["home_0"]["shaping"] == 0.0


def test_the_gymnasium_wrapper_and_copies():
    env = ShapedReward(gym.make("robocup97/Shoot-v0", start_sets=(S1,)))
    env.reset(seed=2)
    for _ in range(40):
        env.step(8)
    twin = pickle.loads(pickle.dumps(env))
    for _ in range(40):
        a, b = env.step(8), twin.step(8)
        assert a[1] == b[1] and a[4]["shaping"] == b[4]["shaping"]


def test_bad_weights_are_refused():
    with pytest.raises(ValueError, match="progress"):
        ShapedRewards(scenario_env("shoot"), progress=float("nan"))
    with pytest.raises(ValueError, match="does not wrap"):
        ShapedRewards(object())
