"""Learning on a tiny budget beats the random policy, and training is reproducible bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from robocup97.learning.evaluate import play, wilson_interval
from robocup97.learning.lem import S1
from robocup97.learning.trainer import train_shooting


def test_same_seed_gives_identical_tables_and_curves():
    a = train_shooting(100_000, 42, "lem")
    b = train_shooting(100_000, 42, "lem")
    np.testing.assert_array_equal(a.table.values, b.table.values)
    assert a.table.meta == b.table.meta
    assert a.curve.equals(b.curve)
    c = train_shooting(100_000, 43, "lem")
    assert not np.array_equal(a.table.values, c.table.values)


def test_tiny_budget_learning_beats_random():
    run = train_shooting(1_500_000, 7, "partial")
    learned, _ = play(run.table, S1, 400, seed=123)
    random, _ = play(None, S1, 400, seed=123)
    lo_learned, _ = wilson_interval(int(learned.sum()), len(learned))
    assert learned.mean() > 2 * random.mean()
    assert lo_learned > random.mean()


@pytest.mark.parametrize("bad", [-1, 1.5, "7", True])
def test_bad_seeds_are_refused(bad):
    with pytest.raises(ValueError, match="seed must be an int >= 0"):
        train_shooting(1000, bad)
