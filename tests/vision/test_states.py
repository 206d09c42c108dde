"""Known poses give known states (paper section 4.1 and 5.1), and the numbering is stable."""

from __future__ import annotations

import math

import pytest

from robocup97.vision import states as st


def shoot(rx, ry, rh, bx, by, goal=1, prev_b=st.BALL_UNSEEN, prev_g=st.GOAL_UNSEEN):
    return st.shooting_state(rx, ry, rh, bx, by, goal, prev_b, prev_g)


def test_ball_dead_ahead_and_near_is_centre_large():
    _, b, _ = shoot(0.0, 0.0, 0.0, 0.45, 0.0)
    assert st.describe_ball(b) == "ball centre large"


def test_ball_sizes_shrink_with_distance():
    sizes = [shoot(0.0, 0.0, 0.0, d, 0.0)[1] % 3 for d in (0.45, 0.8, 3.0)]
    assert sizes == [st.LARGE, st.MEDIUM, st.SMALL]


def test_classes_hold_across_a_boundary_until_the_margin_is_crossed():
    large, medium = st.THRESHOLDS.ball_large, st.THRESHOLDS.ball_medium
    # Without history a size just under the boundary is medium; a held "large" stays large
    # until the size falls 30 % under the boundary.
    assert st.size_class(0.95 * large, medium, large) == st.MEDIUM
    assert st.size_class(0.95 * large, medium, large, st.LARGE, 0.3) == st.LARGE
    assert st.size_class(0.65 * large, medium, large, st.LARGE, 0.3) == st.MEDIUM
    assert st.size_class(1.05 * large, medium, large, st.MEDIUM, 0.3) == st.MEDIUM
    c = st.PERSP_CENTRE_HALF_ANGLE
    assert st.position_class(c + 0.05, c) == st.LEFT
    assert st.position_class(c + 0.05, c, st.CENTRE, 0.1) == st.CENTRE
    assert st.position_class(c - 0.05, c, st.LEFT, 0.1) == st.LEFT
    assert st.position_class(-(c - 0.05), c, st.RIGHT, 0.1) == st.RIGHT
    log_ratio = st.THRESHOLDS.orientation_log_ratio
    near = math.exp(log_ratio * 0.9)  # the left post a little less taller than the boundary
    assert st.orientation_class(near, 1.0, log_ratio) == st.FRONTAL
    assert st.orientation_class(near, 1.0, log_ratio, st.FROM_LEFT, 0.2) == st.FROM_LEFT


def test_a_ball_on_a_boundary_keeps_its_state_from_frame_to_frame():
    # The ball sits where the size boundary falls: it flips with no history, holds with it.
    unseen = (st.BALL_UNSEEN, st.GOAL_UNSEEN)
    sizes = {cm: shoot(0.0, 0.0, 0.0, cm / 100, 0.0, 1, *unseen)[1] % 3 for cm in range(30, 100)}
    d = min(cm for cm, size in sizes.items() if size != st.LARGE) / 100
    assert 0.4 < d < 0.6  # "large" is a ball at the plate, about half a metre from the centre
    _, near, _ = shoot(0.0, 0.0, 0.0, d - 0.02, 0.0, 1, *unseen)
    _, held, _ = shoot(0.0, 0.0, 0.0, d + 0.02, 0.0, 1, near, st.GOAL_UNSEEN)
    _, fresh, _ = shoot(0.0, 0.0, 0.0, d + 0.02, 0.0, 1, *unseen)
    assert near % 3 == held % 3 == st.LARGE and fresh % 3 == st.MEDIUM


def test_ball_left_and_right_of_the_view():
    assert shoot(0.0, 0.0, 0.0, 1.0, 0.8)[1] // 3 == st.LEFT
    assert shoot(0.0, 0.0, 0.0, 1.0, -0.8)[1] // 3 == st.RIGHT


def test_goal_seen_from_the_left_at_an_angle():
    # Robot to the left (+y) of the yellow goal's axis, looking at the goal centre.
    rx, ry = 2.6, 1.6
    rh = math.atan2(0.0 - ry, 4.11 - rx)
    _, _, q = shoot(rx, ry, rh, -3.0, 0.0)
    assert q < 27 and q % 3 == st.FROM_LEFT
    assert "seen from the left" in st.describe_goal(q)
    _, _, q = shoot(rx, -ry, -rh, -3.0, 0.0)
    assert q < 27 and q % 3 == st.FROM_RIGHT
    _, _, q = shoot(2.0, 0.0, 0.0, -3.0, 0.0)
    assert q < 27 and q % 3 == st.FRONTAL


def test_goal_behind_the_robot_is_unseen_and_far_goal_small():
    assert shoot(0.0, 0.0, math.pi, 3.0, 0.0)[2] == st.GOAL_UNSEEN
    _, _, q = shoot(-3.0, 0.0, 0.0, 3.0, 3.0)
    assert (q // 3) % 3 == st.SMALL and q // 9 == st.CENTRE


def test_ball_behind_is_unseen_then_lost_into_the_side_it_left_by():
    assert shoot(0.0, 0.0, 0.0, -1.0, 0.0)[1] == st.BALL_UNSEEN
    # The robot turns right (clockwise): the ball drifts left in the image and leaves on the left.
    prev_b, prev_g, seen_left = st.BALL_UNSEEN, st.GOAL_UNSEEN, False
    for k in range(40):
        _, prev_b, prev_g = shoot(0.0, 0.0, -k * math.radians(5), 1.0, 0.0, 1, prev_b, prev_g)
        seen_left |= prev_b < 9 and prev_b // 3 == st.LEFT
    assert seen_left and prev_b == st.BALL_LOST_LEFT
    prev_b = st.BALL_UNSEEN
    for k in range(40):
        _, prev_b, prev_g = shoot(0.0, 0.0, k * math.radians(5), 1.0, 0.0, 1, prev_b, prev_g)
    assert prev_b == st.BALL_LOST_RIGHT
    # Seen again: the memory is gone.
    assert shoot(0.0, 0.0, 0.0, 1.0, 0.0, 1, prev_b, prev_g)[1] < 9


def test_opponent_between_robot_and_ball_hides_it_and_is_the_occluded_situation():
    free = st.avoid_state(0.0, 0.0, 0.0, 1.5, 0.0, 1, 0.8, 1.0, 0.0, 9, 27, 9, False)
    assert free[1] < 9  # ball seen, opponent off to the side
    _, b, _, o, occluded = st.avoid_state(
        0.0, 0.0, 0.0, 1.5, 0.0, 1, 0.8, 0.0, 0.0, free[1], free[2], free[3], False
    )
    assert b == st.BALL_UNSEEN and o // 3 == st.CENTRE and occluded
    # Without a previous sighting there is nothing to infer: not "occluded".
    assert not st.avoid_state(0.0, 0.0, 0.0, 1.5, 0.0, 1, 0.8, 0.0, 0.0, 9, 27, 9, False)[4]


def test_state_numbering_and_names():
    assert st.SHOOTING_STATES == 360
    s, b, q = shoot(0.0, 0.0, 0.0, 0.45, 0.0)
    assert s == b * 30 + q and st.split_state(s) == (b, q)
    names = {st.describe_state(i) for i in range(360)}
    assert len(names) == 360
    assert st.describe_state(0) == "ball left small, goal left small seen from the left"
    assert st.describe_state(359) == "ball lost into right, goal lost into right"
    for bad in (-1, 360, 3.0, True, "1"):
        with pytest.raises(ValueError, match="shooting state id"):
            st.describe_state(bad)
