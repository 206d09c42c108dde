"""Localisation: a pose from a goal's two posts, and odometry blending its fixes."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit

from robocup97.kit.brains import BRAIN_FIELDS, brain_dtype
from robocup97.kit.geometry import HALF_GOAL, HALF_LENGTH, to_robot
from robocup97.kit.localise import FIX_WEIGHT, advance_pws, fix_pose, pose_from_posts
from robocup97.kit.sightings import POINTS, TARGET


def _posts(pose, gx):
    """The robot-frame posts (north at +y) of the goal at x = gx, seen from ``pose``."""
    return to_robot(pose, (gx, HALF_GOAL)), to_robot(pose, (gx, -HALF_GOAL))


@pytest.mark.parametrize("pose", [(0.0, 0.0, 0.0), (-1.5, 0.8, 0.6), (2.0, -1.0, -2.5)])
def test_the_posts_of_either_goal_give_back_the_pose(pose):
    for target, gx in ((True, HALF_LENGTH), (False, -HALF_LENGTH)):
        north, south = _posts(pose, gx)
        assert pose_from_posts(north, south, target) == pytest.approx(pose)


@njit
def _fix(rows, p):
    fix_pose(rows[0], p)


@njit
def _advance(rows, primitive):
    advance_pws(rows[0], primitive)


def _record():
    rows = np.zeros(1, dtype=brain_dtype([]))
    rows["max_speed"], rows["track"] = 0.9, 0.26
    return rows


def test_the_first_fix_is_taken_whole_and_later_ones_blended_in():
    assert {name for name, _ in BRAIN_FIELDS} >= {"has_pose", "x", "y", "heading"}
    rows = _record()
    p = np.full(POINTS, np.nan)
    north, south = _posts((1.0, 0.0, 0.0), HALF_LENGTH)
    p[TARGET : TARGET + 2] = (HALF_LENGTH - 1.0, 0.0)
    p[TARGET + 2 : TARGET + 6] = (*north, *south)
    p[TARGET + 6] = 1.0
    _fix(rows, p)
    assert rows["has_pose"][0] and (rows["x"][0], rows["y"][0]) == pytest.approx((1.0, 0.0))
    rows["x"] = 0.0  # odometry drifted 1 m: the next fix pulls it FIX_WEIGHT of the way back
    _fix(rows, p)
    assert rows["x"][0] == pytest.approx(FIX_WEIGHT * 1.0)


def test_dead_reckoning_moves_a_pws_robot_at_its_track_speeds():
    rows = _record()
    rows["has_pose"] = True
    for _ in range(30):  # one second of both tracks forward
        _advance(rows, 8)
    assert (rows["x"][0], rows["y"][0]) == pytest.approx((0.9, 0.0))
    for _ in range(15):  # half a second spinning left: (0.9 + 0.9) / 0.26 rad/s
        _advance(rows, 2)
    assert rows["heading"][0] == pytest.approx(0.5 * 1.8 / 0.26 - 2 * math.pi)
