"""Evaluation statistics (t quantiles, paired differences, bootstrap), play_outcomes' shared starts
and the schedules comparison."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from robocup97.learning.evaluate import (
    bootstrap_median_difference,
    compare_schedules,
    no_lem_baseline,
    paired_difference,
    play_outcomes,
    schedule_verdicts,
    summarise_schedules,
    t95,
    t_interval,
    train_selected,
    welch_difference,
)
from robocup97.learning.lem import S1
from robocup97.learning.policy import load_table
from robocup97.learning.qtable import QTable
from robocup97.learning.trainer import SHOOTING_SPACE
from robocup97.train import SHIPPED_DIR


@pytest.mark.parametrize(
    ("n", "exact"),
    [(2, 12.706205), (5, 2.776445), (10, 2.262157), (11, 2.228139), (21, 2.085963), (101, 1.983972)],
)
def test_t95_is_the_student_quantile(n, exact):
    assert t95(n) == pytest.approx(exact, abs=1e-5)


def test_paired_difference_of_a_small_example():
    a = np.array([3.0, 5.0, 4.0, 6.0])
    b = np.array([1.0, 2.0, 2.0, 3.0])
    # Differences 2, 3, 2, 3: mean 2.5, sd sqrt(1/3), t(3 df) = 3.182446.
    half = 3.182446 * math.sqrt(1.0 / 3.0) / 2.0
    assert paired_difference(a, b) == pytest.approx((2.5, 2.5 - half, 2.5 + half))
    assert paired_difference(b, a) == pytest.approx((-2.5, -2.5 - half, -2.5 + half))
    mean, lo, hi = paired_difference(a[:1], b[:1])
    assert mean == 2.0 and math.isnan(lo) and math.isnan(hi)
    assert all(math.isnan(v) for v in paired_difference(a[:0], b[:0]))
    with pytest.raises(ValueError, match="one length"):
        paired_difference(a, b[:3])
    assert t_interval(a - b) == paired_difference(a, b)


def test_bootstrap_median_difference_is_reproducible_and_brackets_a_clear_shift():
    rng = np.random.default_rng(0)
    a, b = rng.normal(3.0, 0.5, 60), rng.normal(1.0, 0.5, 40)
    first = bootstrap_median_difference(a, b, np.random.default_rng(7), 2000)
    assert first == bootstrap_median_difference(a, b, np.random.default_rng(7), 2000)
    estimate, lo, hi = first
    assert estimate == pytest.approx(np.median(a) - np.median(b))
    assert 1.0 < lo < estimate < hi < 3.0
    assert all(math.isnan(v) for v in bootstrap_median_difference(a, b[:0], np.random.default_rng(7)))


def test_play_outcomes_gives_two_tables_the_same_starts():
    shipped = load_table(Path(SHIPPED_DIR) / "trackies_shoot.npz", state_space=SHOOTING_SPACE)
    blank = QTable(np.zeros_like(shipped.values), dict(shipped.meta))
    a = play_outcomes(shipped, S1, 20, seed=3)
    b = play_outcomes(blank, S1, 20, seed=3)
    np.testing.assert_array_equal(a.starts, b.starts)
    assert a.path.shape == (0, 10)
    traced = play_outcomes(shipped, S1, 20, seed=3, record=19)
    assert traced.path.shape == (a.steps[19] + 1, 10)
    np.testing.assert_array_equal(traced.steps, a.steps)
    with pytest.raises(ValueError, match="record"):
        play_outcomes(shipped, S1, 20, seed=3, record=20)
    with pytest.raises(ValueError, match="episodes"):
        play_outcomes(shipped, S1, 0, seed=3)


def test_selection_puts_matches_first_and_records_every_candidate():
    # A scorer that prefers the seed the training world's validation would not choose.
    goals = {}

    def match_score(table):
        seed = int(table.meta["seed"])
        goals[seed] = 1.0 if seed == 4 else 0.0
        return goals[seed]

    run = train_selected(20_000, (3, 4), episodes=4, match_score=match_score)
    selection = run.table.meta["selection"]
    assert run.table.meta["seed"] == 4
    assert selection["match_goals"] == {3: 0.0, 4: 1.0} and set(selection["candidates"]) == {3, 4}
    with pytest.raises(ValueError, match="match_score"):
        no_lem_baseline(run.table)
    baseline = no_lem_baseline(run.table, match_score=match_score)
    assert baseline.meta["schedule"] == "none" and baseline.meta["seed"] == 4


def test_schedules_are_compared_over_every_seed_on_the_same_starts():
    frame = compare_schedules(("lem", "none"), (3, 4), steps=100_000, episodes=20)
    assert len(frame) == 2 * 2 * 3 and (frame["episodes"] == 20).all()
    # No selection: every seed's own table, reproducible.
    again = compare_schedules(("none",), (4,), steps=100_000, episodes=20)
    mine = frame[(frame["schedule"] == "none") & (frame["seed"] == 4)].reset_index(drop=True)
    assert mine.equals(again)
    summary = summarise_schedules(frame)
    assert list(summary["seeds"]) == [2] * 6
    row = summary.iloc[0]
    group = frame[(frame["schedule"] == row.schedule) & (frame["start"] == row.start)]
    assert math.isclose(row["mean"], group["success"].mean())
    assert row.pooled == group["goals"].sum() / 40
    assert len(schedule_verdicts(summary)) == 3
    with pytest.raises(ValueError, match="at least one schedule"):
        compare_schedules((), (1,))


def test_schedule_verdict_needs_the_intervals_apart():
    import pandas as pd

    rows = [dict(schedule="lem", start="S2", seeds=10, mean=0.5, lo=0.4, hi=0.6, sd=0.1),
            dict(schedule="none", start="S2", seeds=10, mean=0.3, lo=0.2, hi=0.41, sd=0.1)]  # fmt: skip
    assert "intervals overlap" in schedule_verdicts(pd.DataFrame(rows))[0]
    rows[1]["hi"] = 0.39
    assert "above, intervals apart" in schedule_verdicts(pd.DataFrame(rows))[0]


def test_welch_difference_matches_the_equal_variance_case():
    # Equal sds and sizes: Welch's df is 2n - 2 and the interval is the pooled t interval.
    diff, lo, hi = welch_difference(0.5, 0.1, 10, 0.3, 0.1, 10)
    half = t95(19) * math.sqrt(0.01 / 10 * 2)
    assert math.isclose(diff, 0.2) and math.isclose(hi - diff, half) and math.isclose(diff - lo, half)
    assert welch_difference(0.5, 0.0, 3, 0.5, 0.0, 3) == (0.0, 0.0, 0.0)
