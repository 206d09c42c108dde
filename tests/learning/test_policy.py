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


def test_the_compiled_choice_is_numpy_argmax_of_the_masked_row_and_ties_go_to_the_generator():
    # The reference is numpy on the row with the tried primitives struck off (-inf), which
    # is the rule the docstring states: the first of the best without a generator, a draw
    # among all the best with one (an unmasked -inf ties with the masked ones, as in numpy).
    from robocup97.learning.policy import MEMORY, UNDECIDED, decision

    rng = np.random.default_rng(9)
    rows = list(rng.integers(0, 3, (300, 9)).astype(float))  # small ints: many ties
    rows += [np.full(9, -np.inf), np.r_[np.full(8, -np.inf), 0.0]]
    values = np.array(rows)
    for draws in (False, True):
        for state, row in enumerate(values):
            for tried in (0, 0b1, 0b100000001, 0b011111110):
                memory = np.zeros(1, MEMORY)
                m = memory[0]
                m["state"], m["primitive"], m["tried"], m["max_hold"], m["draws"] = state, 8, tried, 1, draws
                m["held"] = 0  # held once more reaches max_hold: strike off primitive 8 too
                masked = np.where((1 << np.arange(9)) & (tried | 1 << 8), -np.inf, row)
                best = np.flatnonzero(masked == masked.max())
                got = decision(m, values, state)
                if draws and len(best) > 1:
                    assert got == UNDECIDED and m["tried"] == (tried | 1 << 8)
                else:
                    assert got == int(np.argmax(masked)) == m["primitive"] and m["held"] == 0


def test_a_nan_in_the_row_is_an_error_with_or_without_a_generator():
    values = np.zeros((360, 9))
    values[3, 4] = np.nan
    values[2, 1] = 1.0
    for rng in (None, np.random.default_rng(0)):
        robot = HeldPrimitiveController(_table(values), rng=rng)
        assert robot.act(2) == 1
        with pytest.raises((IndexError, ValueError)):  # no action is best: numpy's own errors
            robot.act(3)


def test_a_controller_keeps_its_memory_in_the_record_it_is_given():
    from robocup97.learning.policy import MEMORY

    values = np.zeros((360, 9))
    values[5, 6] = 1.0
    team = np.zeros(3, MEMORY)
    robot = HeldPrimitiveController(_table(values, max_hold=7), memory=team[1:2])
    assert robot.act(5) == 6
    assert team[1]["state"] == 5 and team[1]["primitive"] == 6 and team[1]["max_hold"] == 7
    assert team[0]["state"] == 0 and team[2]["state"] == 0  # the neighbours untouched
    team[1]["primitive"] = 2  # and it reads the record back: it holds what the record says
    assert robot.primitive == 2 and robot.act(5) == 2
    with pytest.raises(TypeError, match="MEMORY"):
        HeldPrimitiveController(_table(values), memory=np.zeros(2, MEMORY))
