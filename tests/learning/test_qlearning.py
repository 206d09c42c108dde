"""Equation (2), greedy choice with random ties, exploration and the settings' checks."""

from __future__ import annotations

import numpy as np
import pytest

from robocup97.learning.qlearning import LearningSettings, greedy_action, q_update, select_action


def test_update_follows_equation_2():
    q = np.zeros((3, 9))
    q[1] = np.arange(9) / 10.0
    change = q_update(q, 0, 4, 0.0, 1, False, 0.5, 0.8)
    assert q[0, 4] == pytest.approx(0.5 * 0.8 * 0.8)
    assert change == pytest.approx(0.32)
    q_update(q, 2, 1, 1.0, 0, True, 0.25, 0.8)  # terminal: no bootstrap
    assert q[2, 1] == pytest.approx(0.25)


def test_greedy_breaks_ties_at_random_and_honours_exclude():
    q = np.zeros((2, 9))
    rng = np.random.default_rng(0)
    picks = {greedy_action(q, 0, rng, -1) for _ in range(300)}
    assert picks == set(range(9))
    q[1, 3] = 1.0
    assert greedy_action(q, 1, rng, -1) == 3
    assert greedy_action(q, 1, rng, 3) != 3


def test_epsilon_greedy_explores_at_the_set_rate():
    q = np.zeros((1, 9))
    q[0, 8] = 1.0
    rng = np.random.default_rng(1)
    picks = np.array([select_action(q, 0, 0.2, 0.0, rng, -1) for _ in range(20000)])
    # Non-greedy picks: 0.2 * 8/9 of the time.
    assert np.mean(picks != 8) == pytest.approx(0.2 * 8 / 9, abs=0.01)


def test_boltzmann_prefers_higher_values():
    q = np.zeros((1, 9))
    q[0, 2] = 1.0
    rng = np.random.default_rng(2)
    picks = np.array([select_action(q, 0, 0.0, 0.5, rng, -1) for _ in range(9000)])
    counts = np.bincount(picks, minlength=9)
    assert counts[2] > 3 * counts[[0, 1, 3, 4, 5, 6, 7, 8]].max()


def test_settings_are_checked():
    assert LearningSettings().gamma == 0.8
    with pytest.raises(ValueError, match="gamma"):
        LearningSettings(gamma=1.0)
    with pytest.raises(ValueError, match="alpha"):
        LearningSettings(alpha=0.0)
    with pytest.raises(ValueError, match="epsilon"):
        LearningSettings(epsilon=1.5)
