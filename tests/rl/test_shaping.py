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
from robocup97.rl.shaping import match_of


def _distances(env):
    m = env.env
    ball, robot = m.physics.ball[:2], m.physics.robots[1, :2]
    goal = np.array([m.referee.attacks[0].sign * m.world.field.half_length, 0.0])
    return float(np.hypot(*(goal - ball))), float(np.hypot(*(ball - robot)))


def test_the_envs_own_rewards_are_the_goal_rewards():
    # A ball rolled into the goal the learner attacks: 0 every step, then 1 on the goal step;
    # a wrapper with every weight 0 pays exactly the same. Catches shaping switched on by
    # default, or a wrapper that drops or rescales the env's own reward.
    def rewards(env):
        env.reset(seed=1)
        m = match_of(env)
        goal_x = m.referee.attacks[0].sign * m.world.field.half_length
        m.physics.place_ball(goal_x - 0.5 * np.sign(goal_x), 0.0, 3.0 * np.sign(goal_x), 0.0)
        out = []
        while env.agents and len(out) < 60:
            out.append(env.step({"home_1": 4})[1]["home_1"])
        return out

    plain = rewards(scenario_env("shoot", start_sets=(S1,)))
    assert plain == [0.0] * (len(plain) - 1) + [1.0] and len(plain) > 2
    zero = ShapedRewards(scenario_env("shoot", start_sets=(S1,)), progress=0.0, approach=0.0, touch=0.0)
    assert rewards(zero) == plain


def test_a_learner_on_the_away_side_is_paid_for_progress_towards_the_goal_it_attacks():
    # Both teams' agents of a full match, the ball rolling across the field: each agent's
    # progress is how much nearer the ball came to the goal its own team attacks (x = sign *
    # half length, the sign from the referee), its approach how much nearer its own robot came
    # to the ball. Catches the away side paid for the home side's goal (its progress then
    # has the wrong sign) or for another robot's approach.
    env = ShapedRewards(
        robocup97.parallel_env(rules=MatchRules(match_seconds=20.0)), progress=1.0, approach=0.5, touch=0.0
    )
    env.reset(seed=4)
    m = env.env
    hl = m.world.field.half_length
    m.physics.place_ball(0.5, 1.2, -2.5, 0.3)
    m.physics.place_robot(7, -1.5, 1.0, 0.0)  # away_2, in the ball's path
    env.step(dict.fromkeys(env.agents, 8))  # paid from the kick-off poses: not checked
    before_ball, before_robots = m.physics.ball[:2].copy(), m.physics.robots[:, :2].copy()
    _, rewards, *_ = env.step(dict.fromkeys(env.agents, 8))
    ball, robots = m.physics.ball[:2], m.physics.robots[:, :2]
    for row, agent in enumerate(m.possible_agents):
        goal = np.array([m.referee.attacks[row // 5].sign * hl, 0.0])
        progress = np.hypot(*(goal - before_ball)) - np.hypot(*(goal - ball))
        approach = np.hypot(*(before_robots[row] - before_ball)) - np.hypot(*(robots[row] - ball))
        assert rewards[agent] == pytest.approx(progress + 0.5 * approach, abs=1e-9), agent
    away_goal = m.referee.attacks[1].sign
    assert away_goal == -m.referee.attacks[0].sign
    assert (rewards["away_0"] > rewards["home_0"]) == (away_goal < 0)  # the ball runs towards -x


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


def test_the_gymnasium_wrapper_pays_the_progress_of_its_robot():
    # The single-robot wrapper: reset reports no shaping; each step pays the env's reward
    # plus progress * (metres the ball came nearer the goal its robot attacks), measured here
    # from the ball's positions. Catches a reset that does not restart the distances (the
    # first step then pays for the start's placement) or a step that drops the bonus.
    env = ShapedReward(
        gym.make("robocup97/Shoot-v0", start_sets=(S1,)), progress=1.0, approach=0.0, touch=0.0
    )
    plain = gym.make("robocup97/Shoot-v0", start_sets=(S1,))
    paid = []
    for seed in (2, 3):  # on seed 2 the robot pushes the ball (away from the goal, as it happens)
        _, info = env.reset(seed=seed)
        plain.reset(seed=seed)
        assert info["shaping"] == 0.0
        m = match_of(env)
        goal = np.array([m.referee.attacks[0].sign * m.world.field.half_length, 0.0])
        before = np.hypot(*(goal - m.physics.ball[:2]))
        for _ in range(90):
            _, reward, terminated, truncated, info = env.step(8)
            _, raw, *_ = plain.step(8)
            now = np.hypot(*(goal - m.physics.ball[:2]))
            assert info["shaping"] == pytest.approx(before - now, abs=1e-9)
            assert reward == pytest.approx(raw + before - now, abs=1e-9)
            before = now
            paid.append(info["shaping"])
            if terminated or truncated:
                break
    assert max(np.abs(paid)) > 0.01  # the ball moved


def test_bad_weights_are_refused():
    with pytest.raises(ValueError, match="progress"):
        ShapedRewards(scenario_env("shoot"), progress=float("nan"))
    with pytest.raises(ValueError, match="does not wrap"):
        ShapedRewards(object())
