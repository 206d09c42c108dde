"""Section 5: occluded substates are found and added, and the combined Q starts per equations 3-4."""

from __future__ import annotations

import numpy as np
import pytest

from robocup97.learning.coordination import (
    BALL_EXTENDED,
    OCCLUDED_BASE,
    SHOOT_AVOID_STATES,
    combined_state,
    extended_ball,
    find_inconsistent_states,
    initial_q,
    is_new_substate,
    split_combined,
    train_shoot_avoid,
)
from robocup97.learning.policy import ShootAvoidController
from robocup97.learning.qtable import QTable, make_meta
from robocup97.learning.senses import BALL_UNSEEN, BALL_VISIBLE, GOAL_STATES, OPPONENT_STATES


def _shoot_table(values: np.ndarray) -> QTable:
    return QTable(values, make_meta("shooting", values, gamma=0.8, steps=0, seed=0))


def test_initial_q_follows_equations_3_and_4():
    rng = np.random.default_rng(0)
    q1, q2 = rng.random((360, 9)), -rng.random((12, 9))
    q = initial_q(q1, q2)
    assert q.shape == (SHOOT_AVOID_STATES, 9)
    for ball, goal, opp in [(0, 0, 0), (5, 16, 4), (11, 29, 11), (9, 3, 2)]:
        np.testing.assert_allclose(q[combined_state(ball, goal, opp)], q1[ball * 30 + goal] + q2[opp])
    # An occluded substate "last seen as k" starts from the summed value of the state where
    # the ball is seen as k (equation 4), not from the "ball lost" state the robot observes.
    for k, goal, opp in [(0, 0, 5), (4, 16, 4), (8, 26, 1)]:
        occluded = combined_state(OCCLUDED_BASE + k, goal, opp)
        np.testing.assert_allclose(q[occluded], q1[k * 30 + goal] + q2[opp])
        assert not np.allclose(q[occluded], q1[BALL_UNSEEN * 30 + goal] + q2[opp])
    with pytest.raises(ValueError, match="expected Q1"):
        initial_q(q1[:100], q2)


def test_combined_numbering_round_trips():
    assert BALL_EXTENDED == 21 and SHOOT_AVOID_STATES == 21 * 30 * 12
    for ball, goal, opp in [(0, 0, 0), (20, 29, 11), (13, 7, 3)]:
        assert split_combined(combined_state(ball, goal, opp)) == (ball, goal, opp)
    assert extended_ball(BALL_UNSEEN, True, 4) == OCCLUDED_BASE + 4
    assert extended_ball(BALL_UNSEEN, False, 4) == BALL_UNSEEN
    assert extended_ball(3, False, 3) == 3
    new = is_new_substate()
    assert new.sum() == BALL_VISIBLE * GOAL_STATES * OPPONENT_STATES
    assert not new[combined_state(11, 29, 11)] and new[combined_state(OCCLUDED_BASE, 0, 0)]


def test_inconsistent_states_are_found_and_resolved_by_occluded_substates():
    shoot = _shoot_table(np.zeros((360, 9)))  # all ties: a random held-primitive explorer
    counts, occluded = find_inconsistent_states(shoot, 200_000, seed=3)
    found = np.flatnonzero(counts)
    assert len(found) > 0, "play against a keeper should hide the ball behind it sometimes"
    for state in found:
        ball, _, opp = split_combined(int(state))
        assert ball >= BALL_VISIBLE, (
            "an inconsistent state is one where the shooting view says ball unseen/lost"
        )
        assert opp < 9, "... while the opponent is in view"
    for state in np.flatnonzero(occluded):
        assert is_new_substate()[state]
    assert counts.sum() == occluded.sum()


def test_shoot_avoid_training_makes_a_combined_table_with_its_record():
    shoot = _shoot_table(np.random.default_rng(1).random((360, 9)) * 0.01)
    run = train_shoot_avoid(shoot, 60_000, seed=2, avoid_steps=30_000, probe_steps=30_000)
    meta = run.table.meta
    assert run.table.values.shape == (SHOOT_AVOID_STATES, 9)
    assert meta["state_space"] == "shoot_avoid"
    assert meta["occluded_substates_found"] == int((run.occluded_seen > 0).sum())
    assert np.all(np.isfinite(run.table.values))
    again = train_shoot_avoid(shoot, 60_000, seed=2, avoid_steps=30_000, probe_steps=30_000)
    np.testing.assert_array_equal(run.table.values, again.table.values)


def test_shoot_avoid_controller_uses_the_occluded_substate():
    values = np.zeros((SHOOT_AVOID_STATES, 9))
    seen = combined_state(4, 16, 4)
    occluded = combined_state(OCCLUDED_BASE + 4, 16, 4)
    values[seen, 8] = 1.0
    values[occluded, 2] = 1.0
    table = QTable(values, make_meta("shoot_avoid", values, gamma=0.8, steps=0, seed=0))
    robot = ShootAvoidController(table)
    assert robot.act([4 * 30 + 16, 4, 16, 4, 0]) == 8
    # The ball vanishes behind the opponent: the controller knows it was last seen as 4.
    assert robot.combined_state([BALL_UNSEEN * 30 + 16, BALL_UNSEEN, 16, 4, 1]) == occluded
    assert robot.act([BALL_UNSEEN * 30 + 16, BALL_UNSEEN, 16, 4, 1]) == 2
    with pytest.raises(ValueError, match="state-mode vector"):
        robot.act(5)
    with pytest.raises(ValueError, match="needs 7560 states"):
        ShootAvoidController(_shoot_table(np.zeros((360, 9))))
