"""LEM switches start sets exactly when its Delta-Q criterion holds."""

from __future__ import annotations

import numpy as np
import pytest

from robocup97.learning.lem import ANYWHERE, S1, S2, S3, LemCriterion, delta_q_step, schedule, set_value
from robocup97.learning.senses import start_sets
from robocup97.learning.trainer import train_shooting


def test_criterion_switches_only_when_the_smoothed_change_is_small_enough():
    # Converged values (no change) after enough steps: the average falls, then it switches.
    smoothed, switched_at = 1.0, None
    for k in range(20):
        switch, smoothed = delta_q_step(5.0, 5.0, smoothed, 10 * k, 0.05, 4, 0)
        if switch:
            switched_at = k
            break
    # 1 * (3/4)^k < 0.05 first at k = 11 (0-based: the 11th look).
    assert switched_at == 10
    # Large changes keep it from switching.
    smoothed = 0.0
    switch, smoothed = delta_q_step(1.0, 2.0, smoothed, 10**9, 0.05, 4, 0)
    assert not switch and smoothed == pytest.approx(0.125)


def test_criterion_waits_for_min_steps_and_for_some_value():
    switch, _ = delta_q_step(5.0, 5.0, 0.0, 99, 0.05, 4, 100)
    assert not switch
    switch, _ = delta_q_step(5.0, 5.0, 0.0, 100, 0.05, 4, 100)
    assert switch
    switch, _ = delta_q_step(0.0, 0.0, 0.0, 10**9, 0.05, 4, 0)  # an all-zero table has learnt nothing
    assert not switch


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
    crit = LemCriterion(window=20_000, tolerance=10.0, smoothing=1, min_steps=40_000)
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
    crit = LemCriterion(window=20_000, tolerance=1e-12, smoothing=1, min_steps=0)
    run = train_shooting(100_000, 11, "lem", criterion=crit)
    assert run.switches == []
    assert set(run.curve["start_set"]) == {"S1 (goal large)"}


def test_unknown_schedule_is_refused():
    with pytest.raises(ValueError, match="unknown LEM schedule"):
        schedule("hard-first")
