"""The Trackies goalie keeps out balls rolled at its goal from a spread of angles."""

from __future__ import annotations

import math

import numpy as np
import pytest
from robocup97_teams.trackies import Trackies

from robocup97 import parallel_env
from robocup97.field import WORLD
from robocup97.referee import MatchRules

SHOTS = 18
SETTLE_STEPS = 20  # the goalie takes its line before the shot
SHOT_STEPS = 150  # five seconds for the ball to arrive or be stopped


def _rolled_shots(with_goalie: bool, seed: int = 0, noise: str = "clean") -> int:
    """Goals conceded by the home (blue, -x) goal from SHOTS rolled balls."""
    team = Trackies()
    env = parallel_env(
        home=team.lineup(),
        away=team.lineup(),
        rules=MatchRules(stuck_seconds=60),
        noise=noise,
        info_mode="rich",
    )
    rng = np.random.default_rng(seed)
    goal_x = -WORLD.field.half_length
    angles = np.linspace(-math.radians(60), math.radians(60), SHOTS)
    conceded = 0
    for k, angle in enumerate(angles):
        observations, infos = env.reset(seed=k)
        team.reset(k)
        physics = env.physics
        for i in range(1, 10):  # everybody else parked far up the field, out of the way
            physics.place_robot(i, 1.0 + 0.5 * (i % 5), -1.8 if i < 5 else 1.8, 0.0)
        if not with_goalie:
            physics.place_robot(0, 3.0, 0.0, 0.0)
        distance = rng.uniform(2.0, 3.0)
        bx, by = goal_x + distance * math.cos(angle), distance * math.sin(angle)
        aim = (goal_x, rng.uniform(-0.6, 0.6) * WORLD.field.goal_width / 1.5)
        speed = rng.uniform(1.6, 2.4)
        start = env.score["away"]
        for step in range(SETTLE_STEPS + SHOT_STEPS):
            if step < SETTLE_STEPS:
                physics.place_ball(bx, by)
            elif step == SETTLE_STEPS:
                dx, dy = aim[0] - bx, aim[1] - by
                norm = math.hypot(dx, dy)
                physics.place_ball(bx, by, dx / norm * speed, dy / norm * speed)
            team_actions = team.act(
                [observations[f"home_{j}"] for j in range(5)], [infos[f"home_{j}"] for j in range(5)]
            )
            actions = dict.fromkeys(env.agents, 4)
            if with_goalie:
                actions["home_0"] = team_actions[0]
            observations, _, _, _, infos = env.step(actions)
            if env.score["away"] > start:
                conceded += 1
                break
    return conceded


@pytest.mark.parametrize("noise", ["clean", "robocup97"])
def test_goalie_blocks_far_more_than_an_empty_goal(noise):
    empty = _rolled_shots(with_goalie=False, noise=noise)
    kept = _rolled_shots(with_goalie=True, noise=noise)
    assert empty >= 0.7 * SHOTS, f"the rolled balls must mostly score into an empty goal ({empty}/{SHOTS})"
    assert kept <= empty / 3, f"goalie conceded {kept}/{SHOTS}, empty goal {empty}/{SHOTS}"


def test_goalie_clears_a_ball_stopped_near_it():
    team = Trackies()
    env = parallel_env(
        home=team.lineup(),
        away=team.lineup(),
        rules=MatchRules(stuck_seconds=60),
        noise="clean",
        info_mode="rich",
    )
    goal_x = -WORLD.field.half_length
    cleared = 0
    for k, by in enumerate((-0.5, -0.2, 0.2, 0.5)):
        observations, infos = env.reset(seed=k)
        team.reset(k)
        physics = env.physics
        for i in range(1, 10):
            physics.place_robot(i, 1.0 + 0.5 * (i % 5), -1.8 if i < 5 else 1.8, 0.0)
        physics.place_ball(goal_x + 0.75, by)
        for _ in range(120):
            actions = dict.fromkeys(env.agents, 4)
            home = [f"home_{j}" for j in range(5)]
            actions["home_0"] = team.act([observations[a] for a in home], [infos[a] for a in home])[0]
            observations, _, _, _, infos = env.step(actions)
        cleared += env.physics.ball[0] > goal_x + 1.2 and env.score["away"] == 0
    assert cleared >= 3


def test_goalie_does_not_knock_a_ball_near_it_into_its_own_goal():
    """40 seeded scenes: the goalie near its line (0.2-0.5 m out, anywhere across the mouth
    and a little beyond, heading within 40 degrees of along the line), a ball at rest
    within 0.6 m of it between 0.12 and 0.7 m from the goal line; five seconds of play with
    nobody else near. Measured: 0 own goals (the goalie before its keep-off rules: 6 of 40)."""
    team = Trackies()
    env = parallel_env(
        home=team.lineup(),
        away=team.lineup(),
        rules=MatchRules(stuck_seconds=60),
        noise="clean",
        info_mode="rich",
    )
    goal_x = -WORLD.field.half_length
    rng = np.random.default_rng(0)
    conceded = 0
    for k in range(40):
        observations, infos = env.reset(seed=k)
        team.reset(k)
        physics = env.physics
        for i in range(1, 10):
            physics.place_robot(i, 1.0 + 0.5 * (i % 5), -1.8 if i < 5 else 1.8, 0.0)
        gx, gy = goal_x + rng.uniform(0.2, 0.5), rng.uniform(-0.9, 0.9)
        gh = -math.pi / 2 + rng.uniform(-0.7, 0.7)
        while True:
            bx, by = goal_x + rng.uniform(0.12, 0.7), gy + rng.uniform(-0.6, 0.6)
            if math.hypot(bx - gx, by - gy) > 0.36 and abs(by) < 1.2:
                break
        physics.place_robot(0, gx, gy, gh)
        physics.place_ball(bx, by)
        for _ in range(150):
            actions = dict.fromkeys(env.agents, 4)
            home = [f"home_{j}" for j in range(5)]
            actions["home_0"] = team.act([observations[a] for a in home], [infos[a] for a in home])[0]
            observations, _, _, _, infos = env.step(actions)
        conceded += env.score["away"]
    assert conceded <= 1, f"the goalie put {conceded} of 40 balls near it into its own goal"


@pytest.mark.parametrize("lost_after, comes_out", [(30, True), (100_000, False)])
def test_a_goalie_pushed_into_its_goal_drives_back_out(lost_after, comes_out):
    """Behind its goal line the goalie's camera sees nothing (the goal is a plane seen from
    the field side). After ``lost_after`` blind frames it drives out by dead reckoning; with
    the rule off it stands blind in the goal, as it did for minutes in 1997 replays."""
    from robocup97_teams.trackies import GoalieRules

    team = Trackies(goalie=GoalieRules(lost_after=lost_after))
    env = parallel_env(home=team.lineup(), away=team.lineup(), rules=MatchRules(stuck_seconds=60),
                       noise="clean", info_mode="rich")  # fmt: skip
    observations, infos = env.reset(seed=0)
    team.reset(0)
    physics = env.physics
    for i in range(1, 10):
        physics.place_robot(i, 1.0 + 0.5 * (i % 5), -1.8 if i < 5 else 1.8, 0.0)
    physics.place_ball(2.0, 0.0)
    goal_line = -WORLD.field.half_length
    xs = []
    for step in range(30 + 150):
        if step == 30:  # it has taken its line and a fix; now it is pushed over the goal line
            physics.place_robot(0, goal_line - 0.03, 0.1, -math.pi / 2)
        home = team.act([observations[f"home_{j}"] for j in range(5)], [infos[f"home_{j}"] for j in range(5)])
        actions = dict.fromkeys(env.agents, 4)
        actions["home_0"] = home[0]
        observations, _, _, _, infos = env.step(actions)
        xs.append(float(physics.robots[0, 0]))
    assert xs[30] < goal_line  # in the goal
    # Out: its camera 3 cm or more in front of the goal line sees its goal whole again.
    assert (xs[-1] > goal_line + 0.03) == comes_out, xs[-1]
    assert comes_out or xs[-1] < goal_line
