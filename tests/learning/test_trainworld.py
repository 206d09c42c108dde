"""The training world's settled-shot test (trainworld.shot_decided) against its own physics."""

from __future__ import annotations

import numpy as np

from robocup97.learning.trainworld import GOAL_SCORED, PLAYING, shot_decided, train_params, world_step
from robocup97.world.drive import PWS_STOP

P = train_params()
GOAL_X = P.half_length


def scene(bx, by, vx, vy, robot_x=None):
    robot = np.array([bx - 1.0 if robot_x is None else robot_x, by, 0.0, 0.0, 0.0, 0.0])
    return robot, np.array([bx, by, vx, vy])


def test_a_ball_rolling_at_the_goal_is_settled_a_slow_or_wide_one_is_not():
    assert shot_decided(*scene(GOAL_X - 1.0, 0.0, 2.0, 0.0), 1.0, P)
    assert not shot_decided(*scene(GOAL_X - 1.0, 0.0, 0.2, 0.0), 1.0, P)  # stops short
    assert not shot_decided(*scene(GOAL_X - 1.0, 0.0, 2.0, 2.0), 1.0, P)  # wide of the post
    assert not shot_decided(*scene(GOAL_X - 1.0, 0.0, 2.0, 0.0), -1.0, P)  # the other goal
    # Still on the plate (the robot is pushing it): not settled yet.
    assert not shot_decided(*scene(GOAL_X - 1.0, 0.0, 2.0, 0.0, robot_x=GOAL_X - 1.3), 1.0, P)


def test_every_settled_shot_goes_in_when_the_robot_stands_still():
    rng = np.random.default_rng(11)
    settled = scored = 0
    for _ in range(400):
        bx, by = GOAL_X - rng.uniform(0.3, 3.0), rng.uniform(-1.0, 1.0)
        speed, angle = rng.uniform(0.3, 2.5), rng.uniform(-0.6, 0.6)
        robot, ball = scene(bx, by, speed * np.cos(angle), speed * np.sin(angle), robot_x=bx - 1.0)
        if not shot_decided(robot, ball, 1.0, P):
            continue
        settled += 1
        for _ in range(300):
            outcome = world_step(robot, ball, PWS_STOP, 1.0, P)
            if outcome != PLAYING:
                scored += outcome == GOAL_SCORED
                break
    assert settled > 50
    assert scored == settled
