"""Memory: where and when the ball was last seen, kept in the attacking frame when a pose is known."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit

from robocup97.field import STEP_SECONDS
from robocup97.kit.brains import BRAIN_FIELDS
from robocup97.kit.memory import MEMORY_FIELDS, ball_seconds_ago, forget, recalled_ball, remember
from robocup97.kit.sightings import BALL_X, POINTS

ROW = np.dtype(list(BRAIN_FIELDS + MEMORY_FIELDS), align=True)


@njit
def _remember(rows, p):
    remember(rows[0], p)


@njit
def _recall(rows):
    return recalled_ball(rows[0]), ball_seconds_ago(rows[0])


@njit
def _forget(rows):
    forget(rows[0])


def test_a_zeroed_record_remembers_nothing():
    rows = np.zeros(1, ROW)
    (x, y), ago = _recall(rows)
    assert math.isnan(x) and math.isnan(y) and ago == math.inf


def test_a_ball_seen_ahead_is_to_the_right_once_the_robot_has_turned_left():
    rows = np.zeros(1, ROW)
    rows["has_pose"] = True  # at the centre spot facing the attacked goal
    p = np.full(POINTS, np.nan)
    p[BALL_X : BALL_X + 2] = (1.0, 0.0)
    _remember(rows, p)
    rows["heading"] = math.pi / 2  # turned to face +y; the ball is no longer in view
    p[:] = np.nan
    _remember(rows, p)
    _remember(rows, p)
    (x, y), ago = _recall(rows)
    assert (x, y) == pytest.approx((0.0, -1.0))
    assert ago == pytest.approx(2 * STEP_SECONDS)


def test_without_a_pose_the_ball_is_where_it_was_seen_and_a_kickoff_forgets_it():
    rows = np.zeros(1, ROW)
    p = np.full(POINTS, np.nan)
    p[BALL_X : BALL_X + 2] = (0.5, 0.3)
    _remember(rows, p)
    rows["heading"] = 1.0  # no pose: the turn is not known
    assert _recall(rows)[0] == pytest.approx((0.5, 0.3))
    _forget(rows)
    assert _recall(rows)[1] == math.inf
