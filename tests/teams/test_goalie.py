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

    goal_line = -WORLD.field.half_length
    # At step 30 it has taken its line and a fix; now it is pushed over the goal line.
    xs = _moved_goalie(30 + 150, (goal_line - 0.03, 0.1, -math.pi / 2), at=30, start_ball=(2.0, 0.0),
                       team=Trackies(goalie=GoalieRules(lost_after=lost_after)))  # fmt: skip
    assert xs[30] < goal_line  # in the goal
    # Out: its camera 3 cm or more in front of the goal line sees its goal whole again.
    assert (xs[-1] > goal_line + 0.03) == comes_out, xs[-1]
    assert comes_out or xs[-1] < goal_line


def test_its_line_is_where_its_mirror_ranges_its_goal_and_no_ball_passes_behind_it():
    from robocup97_teams.trackies import GOALIE_RULES, RANGED_FROM

    from robocup97.field import GOALIE

    assert math.isclose(RANGED_FROM, GOALIE.camera_height / math.sqrt(3.0))  # foot at 60 degrees down
    assert RANGED_FROM < GOALIE_RULES.line_offset < GOALIE.width / 2.0 + 2.0 * WORLD.ball.radius


def _moved_goalie(
    steps: int,
    goalie: tuple[float, float, float],
    ball: tuple[float, float] | None = None,
    *,
    at: int = 20,
    start_ball: tuple[float, float] = (-WORLD.field.half_length + 2.5, 0.0),
    team: Trackies | None = None,
) -> list[float]:
    """The goalie's x after each of ``steps`` of play in which, at step ``at`` (it has taken
    its line and a fix), it was moved to pose ``goalie`` and the ball (at ``start_ball``
    until then) to ``ball``; nobody else near."""
    team = Trackies() if team is None else team
    env = parallel_env(home=team.lineup(), away=team.lineup(), rules=MatchRules(stuck_seconds=60),
                       noise="clean", info_mode="rich")  # fmt: skip
    observations, infos = env.reset(seed=0)
    team.reset(0)
    physics = env.physics
    for i in range(1, 10):
        physics.place_robot(i, 1.0 + 0.5 * (i % 5), -1.8 if i < 5 else 1.8, 0.0)
    physics.place_ball(*start_ball)
    xs = []
    for step in range(steps):
        if step == at:
            physics.place_robot(0, *goalie)
            if ball is not None:
                physics.place_ball(*ball)
        home = team.act([observations[f"home_{j}"] for j in range(5)], [infos[f"home_{j}"] for j in range(5)])
        actions = dict.fromkeys(env.agents, 4)
        actions["home_0"] = home[0]
        observations, _, _, _, infos = env.step(actions)
        xs.append(float(physics.robots[0, 0]))
    return xs


@pytest.mark.parametrize("gy, by", [(-0.4, 0.6), (0.4, -0.6), (0.0, 0.5), (0.3, -0.3)])
def test_a_goalie_pushed_back_towards_its_goal_line_drives_back_out_to_its_line(gy, by):
    """Pushed to 0.08 m from its goal line, nearer than its mirror ranges its goal, it reads
    0.26 m and, with its line at 0.33 m, knows itself too deep: 4 s later it is back beyond
    0.25 m (measured: 0.27-0.36). With its line at 0.25 m, as before, it read "on my line",
    and it stood at 0.08 m in all four scenes."""
    goal_line = -WORLD.field.half_length
    xs = _moved_goalie(150, (goal_line + 0.08, gy, -math.pi / 2), (goal_line + 2.0, by))
    assert xs[-1] - goal_line > 0.25


def test_a_turn_on_the_spot_by_a_ball_in_front_goes_the_way_that_pushes_it_out():
    """The goalie on its line facing -y (plate to the field, +x), a ball against its plate
    towards its back (+y): a left turn swings its back corner goalwards into the ball, so the
    turn is made to the right; with the ball towards its front (-y), a left turn is kept. A
    ball behind it stops the turn; a ball out of reach changes nothing."""
    from robocup97_teams.trackies import _keep_off

    from robocup97.kit.actions import pws_primitive
    from robocup97.world.drive import PWS_STOP

    pose = (-3.76, -0.46, -math.pi / 2)
    left, right = pws_primitive(0.0, 1.0), pws_primitive(0.0, -1.0)
    assert _keep_off(0.0, 1.0, pose, (-3.48, -0.24), True, False) == right
    assert _keep_off(0.0, -1.0, pose, (-3.48, -0.24), True, False) == right
    assert _keep_off(0.0, 1.0, pose, (-3.48, -0.68), True, False) == left
    assert _keep_off(0.0, -1.0, pose, (-3.48, -0.68), True, False) == left
    assert _keep_off(0.0, 1.0, pose, (-3.9, -0.24), True, True) == PWS_STOP
    assert _keep_off(0.0, 1.0, pose, (-2.0, -0.24), False, False) == left
    # Driving along its line is left alone by a ball in front of it.
    assert _keep_off(1.0, 0.0, pose, (-3.48, -0.24), True, False) == pws_primitive(1.0, 0.0)


@pytest.mark.parametrize(
    "gy, by, tilt", [(-0.5, 0.6, 0.0), (0.5, -0.6, 0.0), (-0.5, 0.6, -0.1), (0.5, -0.6, 0.1)]
)
def test_a_goalie_out_in_front_of_its_line_steers_back_onto_it_as_it_follows_the_ball(gy, by, tilt):
    """0.15 m in front of its line, following a ball across the mouth, it arcs back to within
    0.1 m in 3 s (measured: 0.06-0.07). When it steered in proportion, the turns rounded to
    no turn at all: it stayed 0.15 m out, or drifted to 0.22 m out, heading 6 degrees off."""
    from robocup97_teams.trackies import GOALIE_RULES

    line = -WORLD.field.half_length + GOALIE_RULES.line_offset
    xs = _moved_goalie(110, (line + 0.15, gy, -math.pi / 2 + tilt), (line + 0.9, by))
    assert abs(xs[-1] - line) < 0.1
