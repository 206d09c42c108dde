"""The drift study: snapshots of the greedy policy along training, from zeros or from the rules."""

from __future__ import annotations

import pytest

from robocup97.learning.baselines import hand_table
from robocup97.learning.drift import (
    format_drift,
    learning_drift,
    mean_success,
    plot_drift,
    rules_agreement,
    rules_success,
)
from robocup97.learning.evaluate import play
from robocup97.learning.lem import S1, S2, S3


@pytest.fixture(scope="module")
def drift():
    return learning_drift(("rules", "zeros"), (5,), steps=100_000, every=50_000, episodes=20)


def test_drift_from_the_rules_starts_at_the_rules_and_follows_learning(drift):
    rules = drift[drift["start_from"] == "rules"]
    assert list(rules["step"].unique()) == [0, 50_000, 100_000] and len(drift) == 2 * 9
    first = rules[rules["step"] == 0]
    # Step 0 is the rules themselves, played on the same starts.
    played = [play(hand_table(), code, 20, k)[0].mean() for k, code in enumerate((S1, S2, S3))]
    assert list(first["success"]) == played and (first["rules_agreement"] == 1.0).all()
    assert rules_success(20) == pytest.approx(sum(played) / 3)
    assert rules["rules_agreement"].iloc[-1] < 1.0  # learning overturns some of the rules' rows
    zeros = drift[drift["start_from"] == "zeros"]
    assert (zeros[zeros["step"] == 0]["rules_agreement"] == 0.0).all()  # all ties: no row agrees
    assert zeros[zeros["step"] == 0]["success"].max() < first["success"].min()


def test_summaries_and_the_figure(drift, tmp_path):
    means = mean_success(drift)
    assert len(means) == 6 and means["success"].iloc[0] == pytest.approx(drift["success"].iloc[:3].mean())
    text = format_drift(drift)
    assert text.startswith("from") and len(text.splitlines()) == 7
    out = plot_drift(drift, tmp_path / "drift.png", rules=0.6)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_agreement_counts_only_an_unshared_lead():
    values = hand_table().values.copy()
    assert rules_agreement(values) == 1.0
    values[0] = 1.0  # a tie with every other primitive is no longer the rules' choice
    assert rules_agreement(values) == pytest.approx(359 / 360)


@pytest.mark.parametrize("starts", [("hand",), ()])
def test_unknown_starts_are_refused(starts):
    with pytest.raises(ValueError, match="starts must be some of"):
        learning_drift(starts, (1,))
