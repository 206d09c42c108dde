"""The gamma study (Figure 6 b/c): shared starts, common successes, first shots, the figure's start rule."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from robocup97.learning.evaluate import Outcomes, play_outcomes
from robocup97.learning.figure6 import (
    POOLED,
    SETS,
    GammaStudy,
    check_gammas,
    figure_start,
    plot_figure6,
    record_path,
    run_gamma_study,
    summarise_study,
)
from robocup97.learning.lem import S1, S2, S3, SET_NAMES
from robocup97.learning.policy import load_table
from robocup97.learning.trainer import DEFAULT_SETTINGS, SHOOTING_SPACE
from robocup97.train import SHIPPED_DIR


def _rows(frame, quantity, start=POOLED):
    return frame[(frame["quantity"] == quantity) & (frame["start"] == start)]


@pytest.mark.parametrize(
    ("gammas", "message"),
    [([0.5], "at least two"), ([0.5, 0.5], "distinct"), ([0.5, 1.0], r"\[0, 1\)"), (["x", 0.5], "numbers")],
)
def test_bad_gammas_are_refused(gammas, message):
    with pytest.raises(ValueError, match=message):
        check_gammas(gammas)


@pytest.fixture(scope="module")
def tiny() -> GammaStudy:
    return run_gamma_study((0.5, 0.95), steps=200_000, seed=5, episodes=20)


def test_a_tiny_study_compares_on_common_starts_only(tiny):
    frame = summarise_study(tiny, resamples=500)
    for name in [SET_NAMES[c] for c in SETS] + [POOLED]:
        success = _rows(frame, "success", name)
        common = _rows(frame, "time_to_goal_common_s", name)
        assert (success["n"] == (60 if name == POOLED else 20)).all()
        # Common successes: no more than either gamma's own goals.
        assert (common["n"].to_numpy() <= np.round(success["value"] * success["n"]).to_numpy()).all()
        rate = _rows(frame, "first_shot_rate", name)
        shots = _rows(frame, "first_shot_distance_median_m", name)
        np.testing.assert_array_equal(shots["n"], np.round(rate["value"] * rate["n"]))
    diff = _rows(frame, "time_to_goal_common_diff_s")
    assert list(zip(diff["gamma"], diff["versus"])) == [(0.95, 0.5)]
    assert _rows(frame, "time_to_goal_common_diff_over_runs_s").empty  # one run: no spread over runs
    # The same seeds, the same study.
    again = summarise_study(run_gamma_study((0.5, 0.95), steps=200_000, seed=5, episodes=20), resamples=500)
    assert frame.equals(again)


def test_runs_pool_their_common_starts_and_report_their_own_spread(tiny):
    one = tiny
    two = run_gamma_study((0.5, 0.95), steps=200_000, seed=5, episodes=20, runs=2)
    assert two.seeds == (5, 6) and len(two.tables[0.5]) == 2
    # Run 0 is the one-run study, entry for entry; run 1 follows it.
    for g in (0.5, 0.95):
        for c in SETS:
            np.testing.assert_array_equal(two.outcomes[g][c].steps[:20], one.outcomes[g][c].steps)
    frame = summarise_study(two, resamples=200)
    assert (_rows(frame, "success")["n"] == 120).all()
    with pytest.raises(ValueError, match="runs must be"):
        run_gamma_study((0.5, 0.95), steps=200_000, seed=5, episodes=20, runs=0)


@pytest.fixture(scope="module")
def twin_study() -> GammaStudy:
    """The shipped table under two gamma labels: every success is common, every difference 0."""
    table = load_table(Path(SHIPPED_DIR) / "trackies_shoot.npz", state_space=SHOOTING_SPACE)
    gammas = (0.5, 0.95)
    outcomes = {g: {c: play_outcomes(table, c, 30, k) for k, c in enumerate(SETS)} for g in gammas}
    return GammaStudy(gammas, {g: (table,) for g in gammas}, outcomes, 30, 0, DEFAULT_SETTINGS, 0.0)


def test_identical_tables_have_all_successes_in_common_and_no_difference(twin_study):
    frame = summarise_study(twin_study, resamples=200)
    goals = sum(int(twin_study.outcomes[0.5][c].scored.sum()) for c in SETS)
    assert goals > 2
    assert (_rows(frame, "time_to_goal_common_s")["n"] == goals).all()
    diff = _rows(frame, "time_to_goal_common_diff_s").iloc[0]
    assert (diff.value, diff.lo, diff.hi) == (0.0, 0.0, 0.0)


def test_the_figure_is_drawn_from_a_start_both_score_from(twin_study, tmp_path):
    path = plot_figure6(twin_study, tmp_path / "figure6.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    code, episode = figure_start(twin_study, 0.5, 0.95)
    assert twin_study.outcomes[0.5][code].scored[episode]


def test_the_figure_replays_an_entry_of_a_later_run_with_that_runs_table(twin_study):
    # The shipped table as run 1 behind an all-zero table as run 0: only run 1 scores.
    table = twin_study.tables[0.5][0]
    blank = type(table)(np.zeros_like(table.values), table.meta)
    runs = (blank, table)
    outcomes = {}
    for g in twin_study.gammas:
        outcomes[g] = {}
        for k, c in enumerate(SETS):
            parts = [play_outcomes(t, c, 30, k) for t in runs]
            fields = {f: np.concatenate([getattr(o, f) for o in parts])
                      for f in ("scored", "steps", "shot_step", "shot_distance", "starts")}  # fmt: skip
            outcomes[g][c] = Outcomes(**fields, path=parts[0].path)
    study = GammaStudy(twin_study.gammas, {g: runs for g in twin_study.gammas}, outcomes, 30, 0,
                       DEFAULT_SETTINGS, 0.0, seeds=(8, 9))  # fmt: skip
    code, episode = figure_start(study, 0.5, 0.95)
    run, local = study.run_of(episode)
    assert run == 1 and twin_study.outcomes[0.5][code].scored[local]
    replay = record_path(study, 0.95, code, episode)
    assert replay.steps[local] == twin_study.outcomes[0.95][code].steps[local]
    frame = summarise_study(study, resamples=200)
    over = _rows(frame, "time_to_goal_common_diff_over_runs_s")
    assert over.empty  # only one run has common successes: no spread to report
    # The same table as both runs: both have common successes, and no gamma differs in either.
    both = GammaStudy(study.gammas, {g: (table, table) for g in study.gammas},
                      {g: {c: _twice(twin_study.outcomes[g][c]) for c in SETS} for g in study.gammas},
                      30, 0, DEFAULT_SETTINGS, 0.0, seeds=(8, 9))  # fmt: skip
    over = _rows(summarise_study(both, resamples=200), "time_to_goal_common_diff_over_runs_s").iloc[0]
    assert over.n == 2 and (over.value, over.lo, over.hi) == (0.0, 0.0, 0.0)


def _twice(o: Outcomes) -> Outcomes:
    fields = ("scored", "steps", "shot_step", "shot_distance", "starts")
    return Outcomes(**{f: np.concatenate([getattr(o, f)] * 2) for f in fields}, path=o.path)


def _fake(steps_by_set: dict[int, list[int]]) -> dict[int, Outcomes]:
    out = {}
    for code, steps in steps_by_set.items():
        steps = np.array(steps)
        n = len(steps)
        out[code] = Outcomes(steps > 0, np.abs(steps), np.full(n, -1), np.full(n, np.nan), np.zeros((n, 10)),
                             np.zeros((0, 10)))  # fmt: skip
    return out


def test_the_figure_start_rule_takes_the_median_or_the_largest_difference():
    # Negative steps mark a miss. Common starts and differences (high - low):
    # S1 e0: 5, S1 e2: -10, S2 e1: 40, S3 e0: 0 -> sorted -10, 0, 5, 40; lower median 0 (S3 e0).
    low = _fake({S1: [100, 50, 60], S2: [-10, 20, 30], S3: [70, 80, -90]})
    high = _fake({S1: [105, -50, 50], S2: [30, 60, -30], S3: [70, -80, 90]})
    study = GammaStudy((0.5, 0.95), {}, {0.5: low, 0.95: high}, 3, 0, DEFAULT_SETTINGS, 0.0)
    assert figure_start(study, 0.5, 0.95) == (S3, 0)
    assert figure_start(study, 0.5, 0.95, "largest") == (S2, 1)
    with pytest.raises(ValueError, match="figure rule"):
        figure_start(study, 0.5, 0.95, "best")
    none = GammaStudy((0.5, 0.95), {}, {0.5: low, 0.95: _fake({c: [-1, -1, -1] for c in SETS})}, 3, 0,
                      DEFAULT_SETTINGS, 0.0)  # fmt: skip
    with pytest.raises(ValueError, match="no start is scored"):
        figure_start(none, 0.5, 0.95)
