"""Frame geometry: the robot frame and the attacking frame, hand-built cases."""

from __future__ import annotations

import math

import pytest

from robocup97.kit.geometry import bearing, to_robot, to_world, wrap


def test_a_point_ahead_left_of_a_robot_facing_plus_y_lies_towards_minus_x_in_the_world():
    pose = (1.0, 2.0, math.pi / 2)  # at (1, 2), facing +y
    assert to_world(pose, (1.0, 0.5)) == pytest.approx((0.5, 3.0))  # 1 m ahead is +y, 0.5 m left is -x
    assert to_robot(pose, (0.5, 3.0)) == pytest.approx((1.0, 0.5))


def test_bearings_are_counter_clockwise_from_ahead_and_wrap_into_minus_pi_pi():
    assert bearing((0.0, 1.0)) == pytest.approx(math.pi / 2)  # to the left
    assert wrap(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert -math.pi <= wrap(math.pi) < math.pi
