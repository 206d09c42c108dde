"""Training scenarios: who is on the field, LEM's starts, the episode's end, every scenario runs."""

from __future__ import annotations

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

from robocup97.learning.lem import S1, S2, S3
from robocup97.learning.senses import GOAL_VISIBLE, goal_set
from robocup97.rl import BENCH_DISTANCE, SCENARIOS, scenario_env, scenario_gym
from robocup97.rl.scenarios import LemStart
from robocup97.vision.states import BALL_UNSEEN

LEARNERS = {"shoot": 1, "shoot_keeper": 1, "small_sided": 3, "full_match": 5}


@pytest.mark.parametrize("name", SCENARIOS)
def test_every_scenario_keeps_the_pettingzoo_contract(name):
    env = scenario_env(name, seconds=5.0)
    assert len(env.possible_agents) == LEARNERS[name]
    parallel_api_test(env, num_cycles=160)


@pytest.mark.parametrize("name", SCENARIOS)
def test_who_is_on_the_field(name):
    env = scenario_env(name)
    env.reset(seed=3)
    robots = env.env.state()[4:].reshape(10, 6)
    on_field = sorted(np.flatnonzero(robots[:, 1] > -BENCH_DISTANCE / 2).tolist())
    sc = SCENARIOS[name]
    everyone = [f"{s}_{k}" for s in ("home", "away") for k in range(5)]
    assert on_field == sorted(everyone.index(a) for a in sc.learners + sc.opponent_robots)


@pytest.mark.parametrize("code", [S1, S2, S3])
def test_shoot_starts_are_drawn_from_the_lem_set(code):
    """The learner's own camera (state mode) sees the ball and its target goal at the set's size."""
    env = scenario_env("shoot", observation="state", start_sets=(code,))
    for seed in range(12):
        obs, _ = env.reset(seed=seed)
        _, ball, goal, _, _ = obs["home_1"].tolist()
        assert ball < BALL_UNSEEN and goal < GOAL_VISIBLE
        assert goal_set(goal) == code, (seed, goal)


@pytest.mark.parametrize("name", ["shoot", "shoot_keeper"])
def test_by_default_the_starts_come_from_all_three_lem_sets(name):
    # LEM's three sets, drawn uniformly: in 45 resets each set comes up (a set missed has
    # probability 3 * (2/3)**45 < 1e-7) and none takes more than half. Catches a default of
    # S1 alone (the easy set only) or a draw that never reaches the last set. With a keeper
    # in the goal, its body may hide the goal from the start (set 0, goal unseen: 1 of 45).
    env = scenario_env(name, observation="state")
    counts = {0: 0, S1: 0, S2: 0, S3: 0}
    for seed in range(45):
        obs, _ = env.reset(seed=seed)
        counts[goal_set(obs["home_1"].tolist()[2])] += 1
    assert counts[0] <= (3 if name == "shoot_keeper" else 0), counts
    assert min(counts[S1], counts[S2], counts[S3]) >= 5 and max(counts.values()) <= 25, counts


def test_a_start_is_turned_for_a_side_that_attacks_minus_x():
    from robocup97.field import ATTACKER, WORLD, Side
    from robocup97.referee import HOME

    start = LemStart(robot=0, sets=(S1,))
    specs = (ATTACKER,) * 10
    team = np.repeat(np.arange(2), 5)
    for attacks in ((Side.YELLOW, Side.BLUE), (Side.BLUE, Side.YELLOW)):
        poses, _ = start(HOME, attacks, specs, team, WORLD, np.random.default_rng(1))
        goal_x = attacks[0].sign * WORLD.field.half_length
        # S1: the goal is near and ahead: the robot faces it
        to_goal = np.arctan2(-poses[0, 1], goal_x - poses[0, 0]) - poses[0, 2]
        assert abs((to_goal + np.pi) % (2 * np.pi) - np.pi) < np.pi / 2
        assert abs(goal_x - poses[0, 0]) < 3.0


def test_a_goal_ends_the_episode_with_its_reward():
    env = scenario_env("shoot", start_sets=(S1,))
    env.reset(seed=0)
    m = env.env
    goal_x = m.referee.attacks[0].sign * m.world.field.half_length
    m.physics.place_ball(goal_x - 0.4 * np.sign(goal_x), 0.0, 3.0 * np.sign(goal_x), 0.0)
    for _ in range(30):
        _, rewards, terminations, truncations, infos = env.step({"home_1": 4})
        if not env.agents:
            break
    assert terminations == {"home_1": True} and truncations == {"home_1": False}
    assert rewards["home_1"] == 1.0 and infos["home_1"]["goals_for"] == 1
    assert [e.kind for e in env.events[-2:]] == ["goal", "full_time"]


def test_an_own_goal_ends_it_with_minus_one():
    env = scenario_env("shoot")
    env.reset(seed=0)
    m = env.env
    own_x = -m.referee.attacks[0].sign * m.world.field.half_length
    m.physics.place_ball(own_x + 0.4 * np.sign(-own_x), 0.0, 3.0 * np.sign(own_x), 0.0)
    m.physics.last_touch = m.referee.scorer = 1  # home_1 touched it last, and sent it in
    for _ in range(30):
        _, rewards, terminations, *_ = env.step({"home_1": 4})
        if not env.agents:
            break
    assert terminations["home_1"] and rewards["home_1"] == -1.0 and env.events[-2].own_goal


def test_the_time_limit_truncates():
    env = scenario_env("shoot", seconds=2.0)
    env.reset(seed=5)
    steps = 0
    while env.agents:
        _, _, terminations, truncations, _ = env.step({"home_1": 4})
        steps += 1
    assert steps == 60 and truncations["home_1"] and not terminations["home_1"]


def test_the_shoot_keeper_goalie_is_a_team_and_keeps_clear_of_the_start():
    env = scenario_env("shoot_keeper", start_sets=(S1,))
    for seed in range(8):
        env.reset(seed=seed)
        robots = env.env.state()[4:].reshape(10, 6)
        ball = env.env.state()[:2]
        keeper = robots[5, :2]
        assert np.hypot(*(robots[1, :2] - keeper)) > 0.5 and np.hypot(*(ball - keeper)) > 0.3
    assert env.teams[1].name == "Trackies"


def test_an_opponent_may_be_swapped_and_bad_names_are_refused():
    env = scenario_env("small_sided", opponent="usc_dreamteam")
    assert env.teams[1].name == "USC Dreamteam"
    with pytest.raises(ValueError, match="unknown scenario"):
        scenario_env("penalties")
    with pytest.raises(ValueError, match="LEM starts only"):
        scenario_env("small_sided", start_sets=(S1,))
    with pytest.raises(ValueError, match="start sets"):
        scenario_env("shoot", start_sets=(7,))
    with pytest.raises(ValueError, match="a Gymnasium env drives one"):
        scenario_gym("small_sided")


def test_a_goal_is_within_reach_from_easy_starts():
    """The learning signal exists: driving straight on scores from some S1 starts."""
    env = scenario_env("shoot", start_sets=(S1,))
    goals = 0
    for seed in range(30):
        env.reset(seed=seed)
        while env.agents:
            _, rewards, *_ = env.step({"home_1": 8})
        goals += rewards["home_1"] > 0
    assert 0 < goals < 30
