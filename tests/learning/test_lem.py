"""LEM switches start sets exactly when its Delta-Q criterion holds."""

from __future__ import annotations

import numpy as np
import pytest

from robocup97.learning.lem import ANYWHERE, S1, S2, S3, LemCriterion, delta_q_step, schedule, set_value
from robocup97.learning.senses import start_sets
from robocup97.learning.trainer import train_shooting


def test_criterion_switches_once_the_trend_over_the_span_is_flat():
    history, count = np.zeros(4), 0
    # A steady rise of 10 % of the level per window is not converged ...
    for value in [1.0, 1.1, 1.2, 1.3]:
        switch, count, rise = delta_q_step(history, count, value, 10**9, 0.15, 0)
        assert not switch
    assert rise == pytest.approx(0.4)  # slope 0.1 per window over a span of 4
    # ... a flat (noisy) plateau is.
    for value in [1.3, 1.35, 1.28, 1.31]:
        switch, count, rise = delta_q_step(history, count, value, 10**9, 0.15, 0)
    assert switch and rise < 0.15 * 1.3


def test_criterion_needs_a_full_span_min_steps_and_some_value():
    history = np.zeros(3)
    switch, count, _ = delta_q_step(history, 0, 5.0, 10**9, 0.15, 0)
    switch, count, _ = delta_q_step(history, count, 5.0, 10**9, 0.15, 0)
    assert not switch and count == 2  # span not yet full
    switch, count, _ = delta_q_step(history.copy(), count, 5.0, 99, 0.15, 100)
    assert not switch  # too few steps on this set
    switch, _, _ = delta_q_step(history, count, 5.0, 100, 0.15, 100)
    assert switch
    zeros, count = np.zeros(3), 0
    for _ in range(3):
        switch, count, _ = delta_q_step(zeros, count, 0.0, 10**9, 0.15, 0)
    assert not switch  # an all-zero table has learnt nothing


def test_set_values_sum_max_q_over_each_goal_size():
    sets = start_sets()
    assert set(np.unique(sets)) == {0, 1, 2, 3}
    q = np.zeros((len(sets), 9))
    q[:, 3] = 1.0
    assert set_value(q, sets, S1) == np.sum(sets == 1)
    assert set_value(q, sets, ANYWHERE) == np.sum(sets > 0)
    assert set_value(q, sets, S1) + set_value(q, sets, S2) + set_value(q, sets, S3) == np.sum(sets > 0)


def test_a_training_run_moves_through_the_sets_when_the_criterion_holds():
    # A lax criterion (every window counts as converged once anything is learnt) must
    # take the schedule through S1, S2 and S3 at window boundaries.
    crit = LemCriterion(window=20_000, span=2, tolerance=10.0, min_steps=40_000)
    run = train_shooting(300_000, 11, "lem", criterion=crit)
    assert len(run.switches) == 2
    assert run.switches[0] >= 40_000 and run.switches[1] - run.switches[0] >= 40_000
    assert run.switches[1] < 300_000
    sets = list(run.curve["start_set"])
    first, second = run.switches[0] // 20_000, run.switches[1] // 20_000
    assert set(sets[:first]) == {"S1 (goal large)"}
    assert set(sets[first:second]) == {"S2 (goal medium)"}
    assert set(sets[second:]) == {"S3 (goal small)"}
    assert run.table.meta["switches"] == run.switches


def test_a_strict_criterion_never_switches():
    crit = LemCriterion(window=20_000, span=2, tolerance=1e-12, min_steps=0)
    run = train_shooting(100_000, 11, "lem", criterion=crit)
    assert run.switches == []
    assert set(run.curve["start_set"]) == {"S1 (goal large)"}


def test_unknown_schedule_is_refused():
    with pytest.raises(ValueError, match="unknown LEM schedule"):
        schedule("hard-first")
