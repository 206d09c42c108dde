"""The referee: goals for the right side, own goals, kick-offs, stuck ball, halves."""

import math

import numpy as np
import pytest

import robocup97
from robocup97.field import WORLD, Role, Side
from robocup97.referee import EventKind, MatchRules, StandardKickoff, heads_into

STOP = {f"{side}_{k}": 4 for side in ("home", "away") for k in range(5)}


def roll_ball(env, x, y, vx, vy, touched_by=-1, steps=60):
    """Put the ball somewhere moving; optionally mark who touched it last (and so sent it
    on its way: the scorer, as the referee credits it)."""
    env.physics.place_ball(x, y, vx, vy)
    env.physics.last_touch = env.referee.scorer = touched_by
    events = []
    for _ in range(steps):
        _, rewards, *_rest, infos = env.step(STOP)
        events += infos["home_0"]["events"]
        if any(e.kind is EventKind.GOAL for e in events):
            return events, rewards
    return events, rewards


def clear_goal_mouths(env):
    """Move the goalies off their lines so a rolled ball reaches the goal."""
    for i, spec in enumerate(env.specs):
        if spec.role is Role.GOALIE:
            env.physics.place_robot(i, 0.0, 2.0 if i < 5 else -2.0, 0.0)


@pytest.mark.parametrize("goal, credited", [(Side.YELLOW, "home"), (Side.BLUE, "away")])
def test_ball_into_each_goal_scores_for_the_attacking_side(env, goal, credited):
    clear_goal_mouths(env)
    x0 = goal.sign * (WORLD.field.half_length - 0.8)
    toucher = 1 if credited == "home" else 6
    events, rewards = roll_ball(env, x0, 0.0, goal.sign * 3.0, 0.0, touched_by=toucher)
    goals = [e for e in events if e.kind is EventKind.GOAL]
    assert len(goals) == 1 and goals[0].team == credited and not goals[0].own_goal
    assert env.score[credited] == 1
    sign = 1 if credited == "home" else -1
    assert rewards["home_0"] == sign and rewards["away_3"] == -sign


def test_own_goal_is_recorded_and_credited_to_the_other_side(env):
    clear_goal_mouths(env)
    # home defends blue (-x) in the first half; home_2 knocks the ball into its own goal
    events, _rewards = roll_ball(env, -WORLD.field.half_length + 0.8, 0.1, -3.0, 0.0, touched_by=2)
    goal = next(e for e in events if e.kind is EventKind.GOAL)
    assert goal.own_goal and goal.team == "away" and goal.robot == "home_2"
    assert goal.last_touch_own_goal and goal.last_touch == "home_2"
    assert env.score == {"home": 0, "away": 1}


HL = WORLD.field.half_length


def test_heading_into_a_goal():
    # Goal line x = -4.11, mouth |y| < 0.75, the ball rolls v / rolling_decay metres.
    assert heads_into(-3.0, 0.0, -1.0, 0.0, -HL, 0.3)
    assert not heads_into(-3.0, 0.0, 1.0, 0.0, -HL, 0.3)  # going the other way
    assert not heads_into(-3.0, 0.0, -1.0, 1.0, -HL, 0.3)  # crosses the line at y = 1.11, wide
    assert heads_into(-3.0, 0.0, -1.0, 0.6, -HL, 0.3)  # crosses at y = 0.67, inside the post
    assert not heads_into(-3.0, 0.0, -0.1, 0.0, -HL, 0.3)  # too slow
    assert not heads_into(-3.0, 0.0, -1.0, 0.0, -HL, 1.5)  # slower than the rule's minimum
    assert not heads_into(-1.0, 0.0, -1.0, 0.0, -HL, 0.3)  # stops on the carpet 2 m short of the line
    # The goal counts when the whole ball (radius 0.105) is past the line: a ball half over
    # it, rolling in, is going in; 0.3 m/s rolls 0.6 m, enough from 0.49 m out, not from 0.5.
    assert heads_into(-HL - 0.05, 0.0, -0.5, 0.0, -HL, 0.3)
    assert not heads_into(-HL - 0.05, 0.0, 0.5, 0.0, -HL, 0.3)  # coming back out
    assert heads_into(-HL + 0.49, 0.0, -0.3, 0.0, -HL, 0.3)
    assert not heads_into(-HL + 0.5, 0.0, -0.3, 0.0, -HL, 0.3)
    assert heads_into(HL + 0.05, 0.0, 0.5, 0.0, HL, 0.3)  # the other goal


@pytest.mark.parametrize("shooter, own_goal", [("away_1", False), ("home_1", True)])
def test_a_deflected_shot_that_was_going_in_is_the_shooters_goal(shooter, own_goal):
    """``shooter``'s ball rolls at 3 m/s into the blue goal (home's in the first half) and
    clips home_2 standing beside its path on the way: the last touch is home_2's, an own
    goal by the last touch, but football credits the goal to the shooter: away_1's goal,
    or home_1's own goal (a team-mate's touch takes it over no more than an opponent's)."""
    env = robocup97.parallel_env(rules=MatchRules(match_seconds=60.0), info_mode="rich")
    env.reset(seed=0)
    p, index = env.physics, env.possible_agents.index
    for i in range(10):
        p.place_robot(i, -1.0 + 0.4 * i, 2.0 if i % 2 else -2.0, 0.0)
    p.place_robot(index("home_2"), -HL + 0.7, 0.32, math.pi / 2)  # its flank 0.1 m into the path
    p.place_ball(-1.5, 0.0, -3.0, 0.0)
    p.last_touch = env.referee.scorer = index(shooter)
    goals = []
    for _ in range(60):
        *_, infos = env.step(STOP)
        goals += [e for e in infos["home_0"]["events"] if e.kind is EventKind.GOAL]
    assert len(goals) == 1 and goals[0].team == "away"
    assert (goals[0].last_touch, goals[0].last_touch_own_goal) == ("home_2", True)  # it did touch it
    assert (goals[0].robot, goals[0].own_goal) == (shooter, own_goal)


@pytest.mark.parametrize("first, last, own_goal", [("away_1", "home_2", True), ("home_2", "away_1", False)])
def test_the_robot_whose_contact_came_last_is_credited(first, last, own_goal):
    """Crediting through real contacts: two robots push the ball in turn, the second into
    the blue goal (home's own in the first half); the goal is the second one's."""
    env = robocup97.parallel_env(rules=MatchRules(match_seconds=60.0), info_mode="rich")
    env.reset(seed=0)
    p, index = env.physics, env.possible_agents.index
    for i in range(10):  # everyone parked on the touch lines
        p.place_robot(i, -3.0 + 0.6 * i, 2.0 if i % 2 else -2.0, 0.0)
    p.place_robot(index(first), -0.9, 0.0, math.pi)  # facing the blue goal, behind the ball
    p.place_ball(-1.3, 0.0)
    for _ in range(20):
        env.step(STOP | {first: 8})
    assert p.last_touch == index(first)
    p.place_robot(index(first), 3.0, 1.0, 0.0)  # out of the way; the ball at rest, further on
    p.place_ball(-2.0, 0.0)
    p.place_robot(index(last), -1.6, 0.0, math.pi)
    events = []
    for _ in range(150):
        *_, infos = env.step(STOP | {last: 8})
        events += [e for e in infos["home_0"]["events"] if e.kind is EventKind.GOAL]
    assert len(events) == 1 and events[0].step == 99  # pushed in at the robot's speed
    assert (events[0].team, events[0].robot, events[0].own_goal) == ("away", last, own_goal)
    assert env.score == {"home": 0, "away": 1}


def test_kickoff_formation_after_a_goal(env):
    clear_goal_mouths(env)
    events, _ = roll_ball(env, WORLD.field.half_length - 0.8, 0.0, 3.0, 0.0, touched_by=1)
    kickoff = [e for e in events if e.kind is EventKind.KICKOFF]
    assert kickoff and kickoff[-1].team == "away"  # the conceding side kicks off
    snap = env.snapshot()
    assert np.allclose(snap.ball[:2], 0.0, atol=0.01)
    home_x, away_x = snap.robots[:5, 0], snap.robots[5:, 0]
    assert (home_x < 0.05).all() and (away_x > -0.05).all()  # everyone in their own half
    near_centre = np.hypot(snap.robots[:, 0], snap.robots[:, 1]) < WORLD.field.centre_circle_radius
    assert near_centre.sum() == 1 and near_centre[5:].sum() == 1  # only the away kicker


@pytest.mark.parametrize(
    "spots, spot",
    [
        # Nearest quarter spot to (1.9, 1.2): (4.11 / 2, 2.2875 / 2) = (2.055, 1.14375).
        ("quarter", (WORLD.field.half_length / 2, WORLD.field.half_width / 2)),
        # On the halfway line, half way to the side wall nearer the ball.
        ("halfway", (0.0, WORLD.field.half_width / 2)),
    ],
)
def test_stuck_ball_is_dropped_on_the_nearest_neutral_spot(spots, spot):
    rules = MatchRules(match_seconds=60.0, stuck_seconds=2.0, stuck_spots=spots)
    env = robocup97.parallel_env(rules=rules, info_mode="rich")
    env.reset(seed=3)
    env.physics.place_ball(1.9, 1.2)
    for i in range(10):  # park robots in their own half, away from the ball
        env.physics.place_robot(i, -3.0 + 0.3 * i, -1.8 if i % 2 else 1.8, 0.0)
    events = []
    for _ in range(int(2.5 * 30)):
        *_, infos = env.step(STOP)
        events += infos["home_0"]["events"]
    restarts = [e for e in events if e.kind is EventKind.STUCK_RESTART]
    assert len(restarts) == 1 and math.isclose(restarts[0].time, 2.0, abs_tol=0.05)
    assert np.allclose(env.snapshot().ball[:2], spot, atol=0.02)


def test_unknown_neutral_spots_are_refused_by_name():
    with pytest.raises(ValueError, match=r"stuck_spots must be one of \['halfway', 'quarter'\], got 'c"):
        MatchRules(stuck_spots="corner")
    with pytest.raises(ValueError, match="unknown neutral spots 'corner'"):
        WORLD.field.neutral_spots("corner")


def test_half_time_swaps_sides_and_full_time_ends(short_rules):
    env = robocup97.parallel_env(rules=short_rules, info_mode="rich")
    env.reset(seed=1)
    assert env.snapshot().attacks == (Side.YELLOW, Side.BLUE)
    kinds = []
    while env.agents:
        *_, truncations, infos = env.step(STOP)
        kinds += [e.kind for e in infos["home_0"]["events"]]
    assert kinds.count(EventKind.HALF_TIME) == 1 and kinds[-1] is EventKind.FULL_TIME
    assert env.snapshot().attacks == (Side.BLUE, Side.YELLOW)
    assert all(truncations.values())


def test_kickoff_is_seeded_and_injectable():
    env = robocup97.parallel_env()
    formation = StandardKickoff()  # the default jitter, 0.05 m and 0.1 rad

    def poses(seed):
        return formation(0, (Side.YELLOW, Side.BLUE), env.specs, env.team, WORLD, np.random.default_rng(seed))

    a, b, other = poses(4), poses(4), poses(5)
    assert formation.jitter == 0.05 and np.array_equal(a, b) and not np.array_equal(a, other)
    # Every pose lies within the jitter of its formation spot, and the jitter is really drawn.
    spots = StandardKickoff(jitter=0.0)(
        0, (Side.YELLOW, Side.BLUE), env.specs, env.team, WORLD, np.random.default_rng(0)
    )
    offset = np.abs(a - spots)
    assert (offset[:, :2] <= 0.05).all() and (offset[:, 2] <= 0.1).all()
    assert offset[:, :2].max() > 0.025 and offset[:, 2].max() > 0.05
    fixed = robocup97.parallel_env(kickoff=lambda *args: a)
    fixed.reset(seed=9)
    assert np.allclose(fixed.snapshot().robots[:, :2], a[:, :2])


def test_rules_refuse_impossible_settings():
    with pytest.raises(ValueError, match="halves"):
        MatchRules(halves=0)
    with pytest.raises(ValueError, match="match_seconds"):
        MatchRules(match_seconds=-1)
