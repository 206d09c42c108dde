"""Skills: where to drive, from hand-built sightings."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robocup97.kit.geometry import HALF_LENGTH
from robocup97.kit.sightings import BALL_X, OWN, POINTS, TARGET
from robocup97.kit.skills import attack_point, behind_ball, clearing_point, own_goal_beyond, steer_pws


def test_behind_the_ball_lies_on_the_line_from_the_goal_through_the_ball():
    assert behind_ball((1.0, 0.0), (3.0, 0.0), 0.5) == pytest.approx((0.5, 0.0))
    assert behind_ball((0.0, 1.0), (0.0, 3.0), 0.5) == pytest.approx((0.0, 0.5))


def test_a_pws_robot_spins_towards_a_target_outside_its_cone_and_drives_at_one_inside():
    assert steer_pws((0.0, 1.0), 0.35) == (0.0, 1.0)  # to its left: spin left
    forward, turn = steer_pws((1.0, 0.1), 0.35)
    assert forward == 1.0 and turn == pytest.approx(2.0 * math.atan2(0.1, 1.0))


def test_a_clearance_drives_through_the_ball_away_from_the_own_goal():
    x, y = clearing_point((-HALF_LENGTH + 1.0, 0.0), 0.4)
    assert (x, y) == pytest.approx((-HALF_LENGTH + 1.4, 0.0))


def test_the_attack_point_is_behind_the_ball_until_lined_up_and_the_ball_itself_after():
    p = np.full(POINTS, np.nan)
    p[BALL_X : BALL_X + 2] = (1.0, 1.0)
    p[TARGET : TARGET + 2] = (3.0, 1.0)  # ball and goal on one line along +x, robot off it
    assert attack_point(p, 0.35, 0.1) == pytest.approx((0.65, 1.0))
    p[BALL_X : BALL_X + 2] = (1.0, 0.0)
    p[TARGET : TARGET + 2] = (3.0, 0.0)  # robot, ball and goal in line
    assert attack_point(p, 0.35, 0.1) == pytest.approx((1.0, 0.0))


def test_a_ball_with_the_own_goal_beyond_it_is_one_not_to_push():
    p = np.full(POINTS, np.nan)
    p[BALL_X : BALL_X + 2] = (1.0, 0.0)
    p[OWN : OWN + 2] = (3.0, 0.5)
    assert own_goal_beyond(p)
    p[OWN : OWN + 2] = (-3.0, 0.0)  # behind the robot
    assert not own_goal_beyond(p)
