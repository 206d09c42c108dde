"""The held-primitive controller changes its primitive only when the state changes."""

from __future__ import annotations

import numpy as np
import pytest

from robocup97.learning.policy import HeldPrimitiveController
from robocup97.learning.qtable import QTable, make_meta


def _table(values: np.ndarray, max_hold: int = 90) -> QTable:
    meta = make_meta("shooting", values, gamma=0.8, steps=0, seed=0, settings={"max_hold_steps": max_hold})
    return QTable(values, meta)


def test_primitive_changes_only_when_the_state_changes():
    rng = np.random.default_rng(0)
    table = _table(rng.random((360, 9)))
    robot = HeldPrimitiveController(table)
    states = [5, 5, 5, 7, 7, 5, 200, 200, 200, 3]
    primitives = [robot.act(s) for s in states]
    for k in range(1, len(states)):
        if states[k] == states[k - 1]:
            assert primitives[k] == primitives[k - 1]
    # At each change the choice is the greedy one of the new state.
    for s, a in zip(states, primitives):
        assert a == int(np.argmax(table.values[s]))


def test_a_held_primitive_stays_even_if_the_table_changes_underneath():
    values = np.zeros((360, 9))
    values[10, 2] = 1.0
    robot = HeldPrimitiveController(_table(values))
    assert robot.act(10) == 2
    values[10, 6] = 5.0  # a new best action, but the state has not changed
    assert robot.act(10) == 2
    values[11, 7] = 0.5
    assert robot.act(11) == 7  # a new state: its own best primitive
    assert robot.act(12) == 0  # an all-zero row: the tie goes to the lowest primitive id
    assert robot.act(10) == 6  # re-entering the state decides afresh


def test_reset_forgets_the_held_primitive():
    values = np.zeros((360, 9))
    values[0, 8] = 1.0
    values[1, 0] = 1.0
    robot = HeldPrimitiveController(_table(values))
    assert robot.act(0) == 8
    robot.reset()
    assert robot.state == -1
    assert robot.act(1) == 0


def test_ties_are_broken_by_the_given_generator_reproducibly():
    table = _table(np.zeros((360, 9)))
    first = HeldPrimitiveController(table, rng=np.random.default_rng(4))
    second = HeldPrimitiveController(table, rng=np.random.default_rng(4))
    a = [first.act(s) for s in range(40)]
    b = [second.act(s) for s in range(40)]
    assert a == b
    assert len(set(a)) > 1


def test_bad_state_ids_are_refused():
    robot = HeldPrimitiveController(_table(np.zeros((360, 9))))
    with pytest.raises(ValueError, match="outside"):
        robot.act(360)
    with pytest.raises(TypeError, match="must be an int"):
        robot.act(3.0)
    with pytest.raises(TypeError, match="QTable"):
        HeldPrimitiveController(np.zeros((360, 9)))


def test_a_primitive_that_never_changes_the_state_is_dropped_after_max_hold():
    values = np.zeros((360, 9))
    values[7] = [0, 0, 0, 0, 0.9, 0, 0, 0.5, 0]  # best: stop; second best: 7
    robot = HeldPrimitiveController(_table(values, max_hold=10))
    picks = [robot.act(7) for _ in range(25)]
    assert picks[:10] == [4] * 10
    assert picks[10] == 7  # the best other primitive, as the trainer does
    assert len(set(picks[10:20])) == 1


def test_timing_out_again_and_again_tries_every_primitive_in_rank_order():
    values = np.zeros((360, 9))
    values[7] = np.arange(9) / 10.0  # rank: 8, 7, 6, ..., 0
    robot = HeldPrimitiveController(_table(values, max_hold=5))
    held = [robot.act(7) for _ in range(5 * 10)][::5]
    # Not forward-stop-forward-stop: each timed-out primitive is struck off for this
    # visit of the state, until all nine have been tried; then the round starts again.
    assert held == [8, 7, 6, 5, 4, 3, 2, 1, 0, 8]
    robot.act(8)  # a new state ...
    assert robot.act(7) == 8  # ... and back: a new visit decides afresh


def test_an_unvisited_row_is_searched_at_random_not_by_the_lowest_id():
    values = np.zeros((360, 9))  # nothing learnt anywhere: every row is all ties
    robot = HeldPrimitiveController(_table(values, max_hold=3), rng=np.random.default_rng(5))
    picks = {robot.act(s % 2) for s in range(200)}
    assert len(picks) > 4
