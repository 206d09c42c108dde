"""Equation (2), greedy choice with random ties, exploration and the settings' checks."""

from __future__ import annotations

import numpy as np
import pytest

from robocup97.learning.qlearning import (
    LearningSettings,
    cut_trace,
    greedy_action,
    is_greedy,
    new_trace,
    q_lambda_update,
    q_update,
    select_action,
)


def test_update_follows_equation_2():
    q = np.zeros((3, 9))
    q[1] = np.arange(9) / 10.0
    change = q_update(q, 0, 4, 0.0, 1, False, 0.5, 0.8)
    assert q[0, 4] == pytest.approx(0.5 * 0.8 * 0.8)
    assert change == pytest.approx(0.32)
    q_update(q, 2, 1, 1.0, 0, True, 0.25, 0.8)  # terminal: no bootstrap
    assert q[2, 1] == pytest.approx(0.25)


def test_q_lambda_with_lambda_0_is_equation_2():
    rng = np.random.default_rng(3)
    a_q = rng.random((6, 9))
    b_q = a_q.copy()
    trace = new_trace()
    for _ in range(50):
        s, a, s2 = int(rng.integers(6)), int(rng.integers(9)), int(rng.integers(6))
        r, done = float(rng.random() < 0.2), bool(rng.random() < 0.1)
        change = q_lambda_update(a_q, *trace, s, a, r, s2, done, 0.1, 0.8, 0.0)
        assert change == q_update(b_q, s, a, r, s2, done, 0.1, 0.8)
    assert np.array_equal(a_q, b_q)


def test_q_lambda_carries_a_reward_back_along_the_trace():
    q, trace = np.zeros((4, 9)), new_trace()
    alpha, gamma, lam = 0.5, 0.8, 0.9
    q_lambda_update(q, *trace, 0, 1, 0.0, 1, False, alpha, gamma, lam)
    q_lambda_update(q, *trace, 1, 2, 0.0, 2, False, alpha, gamma, lam)
    q_lambda_update(q, *trace, 2, 3, 1.0, 3, True, alpha, gamma, lam)
    # One-step Q-learning would have moved Q(2, 3) only; the trace gives each earlier pair
    # its share, (gamma * lambda) per decision back.
    assert q[2, 3] == pytest.approx(alpha)
    assert q[1, 2] == pytest.approx(alpha * gamma * lam)
    assert q[0, 1] == pytest.approx(alpha * (gamma * lam) ** 2)
    assert np.count_nonzero(q) == 3


def test_a_revisited_pair_is_replaced_not_accumulated_and_a_cut_forgets_the_past():
    q, trace = np.zeros((4, 9)), new_trace()
    for _ in range(3):
        q_lambda_update(q, *trace, 0, 1, 0.0, 0, False, 0.5, 0.8, 0.9)
    assert np.count_nonzero(trace[2]) == 1 and trace[2].max() == pytest.approx(0.72)
    cut_trace(trace[2])
    q_lambda_update(q, *trace, 1, 2, 1.0, 1, True, 0.5, 0.8, 0.9)
    assert q[0, 1] == 0.0 and q[1, 2] == 0.5  # the cut pair (0, 1) got no credit
    assert is_greedy(q, 1, 2) and not is_greedy(q, 1, 3)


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
