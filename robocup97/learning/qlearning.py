"""Tabular Q-learning with held primitives (paper, sections 3.1 and 4.1), as numba kernels.

An *action* in the paper is one of the nine PWS primitives held until the observed
state changes (its answer to the state-action deviation problem). So the update of
equation (2),

    Q(s, a) <- (1 - alpha) Q(s, a) + alpha (r + gamma max_a' Q(s', a')),

happens once per *state change*, not once per 33 ms step, and gamma discounts per
action.

With ``trace_decay`` (lambda) above 0 the same error also updates the pairs that led
here, weighted by (gamma lambda)^k for the k-th decision back: Watkins's Q(lambda)
(1989), which cuts the trace at every exploratory action so that what is learnt stays
the value of the greedy policy. lambda = 0 is equation (2) exactly. Why we use it: with
aliased states, one-step backups bootstrap off the best value of situations the robot
cannot tell apart, and the greedy policy chases them (docs/learning.md measures it).

A primitive that never changes the state (stopping in front of a wall) would be held
forever; :attr:`LearningSettings.max_hold_steps` ends such an action after a fixed time
as a transition back into the same state (discounted once, bootstrapped from that
state), which is how it learns that staying there is worth less than moving.

The kernels take the table and a ``numpy.random.Generator`` and are called from the
numba training loops in :mod:`robocup97.learning.trainer`.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from numba import njit

from robocup97.world.drive import PWS_PRIMITIVES

N_ACTIONS: int = len(PWS_PRIMITIVES)


@dataclass(frozen=True)
class LearningSettings:
    """How Q-learning learns and explores. gamma is the paper's (H); the rest are ours (L)."""

    #: Discount per action (H: "we set the value at slightly less than 1 (gamma = 0.8)").
    gamma: float = 0.8
    #: Learning rate alpha of equation (2).
    alpha: float = 0.1
    #: epsilon-greedy exploration: probability of a uniformly random primitive.
    epsilon: float = 0.1
    #: Boltzmann exploration instead when > 0 (temperature in units of Q).
    temperature: float = 0.0
    #: Longest a primitive is held without a state change (steps; 90 = 3 s) before it
    #: counts as a transition into the same state.
    max_hold_steps: int = 90
    #: Longest training episode (steps; 450 = 15 s) before the robot is placed again.
    episode_steps: int = 450
    #: lambda of Watkins's Q(lambda); 0 is the paper's one-step update, equation (2).
    trace_decay: float = 0.9

    def __post_init__(self) -> None:
        if not 0.0 <= self.gamma < 1.0:
            raise ValueError(f"gamma must be in [0, 1), got {self.gamma!r}")
        if not 0.0 < self.alpha <= 1.0:
            raise ValueError(f"alpha must be in (0, 1], got {self.alpha!r}")
        if not 0.0 <= self.epsilon <= 1.0:
            raise ValueError(f"epsilon must be in [0, 1], got {self.epsilon!r}")
        if self.temperature < 0.0:
            raise ValueError(f"temperature must be >= 0, got {self.temperature!r}")
        if self.max_hold_steps < 1 or self.episode_steps < 1:
            raise ValueError("max_hold_steps and episode_steps must be >= 1")
        if not 0.0 <= self.trace_decay <= 1.0:
            raise ValueError(f"trace_decay must be in [0, 1], got {self.trace_decay!r}")

    def as_dict(self) -> dict:
        return asdict(self)


@njit(cache=True)
def greedy_action(q: np.ndarray, s: int, rng: np.random.Generator, exclude: int = -1) -> int:
    """argmax_a Q(s, a), ties broken uniformly at random (an unvisited row is all ties).

    ``exclude`` (if >= 0) is left out: the primitive that was just held for
    ``max_hold_steps`` without changing the state, so a greedy robot cannot stay stuck.
    """
    row = q[s]
    first = 1 if exclude == 0 else 0
    best = row[first]
    count = 1
    choice = first
    for a in range(first + 1, row.shape[0]):
        if a == exclude:
            continue
        v = row[a]
        if v > best:
            best, count, choice = v, 1, a
        elif v == best:
            count += 1
            # Reservoir sampling keeps each tied action with probability 1/count.
            if rng.random() * count < 1.0:
                choice = a
    return choice


@njit(cache=True)
def select_action(
    q: np.ndarray, s: int, epsilon: float, temperature: float, rng: np.random.Generator, exclude: int = -1
) -> int:
    """Exploring choice: Boltzmann when ``temperature > 0``, else epsilon-greedy (see ``exclude``
    in :func:`greedy_action`; exploration may still pick it)."""
    n = q.shape[1]
    if temperature > 0.0:
        row = q[s]
        top = row.max()
        weights = np.empty(n)
        total = 0.0
        for a in range(n):
            weights[a] = math.exp((row[a] - top) / temperature)
            total += weights[a]
        pick = rng.random() * total
        for a in range(n):
            pick -= weights[a]
            if pick < 0.0:
                return a
        return n - 1
    if rng.random() < epsilon:
        return min(int(rng.random() * n), n - 1)
    return greedy_action(q, s, rng, exclude)


@njit(cache=True)
def q_update(
    q: np.ndarray, s: int, a: int, reward: float, s_next: int, terminal: bool, alpha: float, gamma: float
) -> float:
    """Equation (2) in place; returns the absolute change of Q(s, a)."""
    target = reward
    if not terminal:
        target += gamma * q[s_next].max()
    change = alpha * (target - q[s, a])
    q[s, a] += change
    return abs(change)


#: Longest eligibility trace kept, in decisions: with gamma * lambda <= 0.8 * 0.9 the
#: weight of an older pair is below 1e-6.
TRACE_LENGTH: int = 48


@njit(cache=True)
def new_trace() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """An empty eligibility trace: (states, actions, weights), newest first."""
    return np.zeros(TRACE_LENGTH, np.int64), np.zeros(TRACE_LENGTH, np.int64), np.zeros(TRACE_LENGTH)


@njit(cache=True)
def q_lambda_update(
    q: np.ndarray,
    trace_states: np.ndarray,
    trace_actions: np.ndarray,
    trace_weights: np.ndarray,
    s: int,
    a: int,
    reward: float,
    s_next: int,
    terminal: bool,
    alpha: float,
    gamma: float,
    lam: float,
) -> float:
    """Watkins's Q(lambda) step (module docstring); returns the absolute change of Q(s, a).

    ``(s, a)`` enters the trace with weight 1 (a replacing trace), every pair in it moves
    by alpha * error * weight, then the weights decay by gamma * lambda. lambda = 0 is
    :func:`q_update`. The caller empties the trace (:func:`cut_trace`) at the end of an
    episode and when it takes an exploratory action.
    """
    if lam <= 0.0:
        return q_update(q, s, a, reward, s_next, terminal, alpha, gamma)
    target = reward
    if not terminal:
        target += gamma * q[s_next].max()
    error = target - q[s, a]
    n = trace_weights.shape[0]
    for k in range(n):
        if trace_weights[k] > 0.0 and trace_states[k] == s and trace_actions[k] == a:
            trace_weights[k] = 0.0
    for k in range(n - 1, 0, -1):
        trace_states[k], trace_actions[k], trace_weights[k] = (
            trace_states[k - 1], trace_actions[k - 1], trace_weights[k - 1]
        )  # fmt: skip
    trace_states[0], trace_actions[0], trace_weights[0] = s, a, 1.0
    decay = gamma * lam
    for k in range(n):
        if trace_weights[k] > 0.0:
            q[trace_states[k], trace_actions[k]] += alpha * error * trace_weights[k]
            trace_weights[k] *= decay
    return abs(alpha * error)


@njit(cache=True)
def cut_trace(trace_weights: np.ndarray) -> None:
    """Empty a trace (episode end, or an exploratory action: Watkins's cut)."""
    trace_weights[:] = 0.0


@njit(cache=True)
def is_greedy(q: np.ndarray, s: int, a: int) -> bool:
    """True if ``a`` is one of the best actions of ``s`` (ties count as greedy)."""
    return q[s, a] >= q[s].max()
