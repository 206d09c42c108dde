"""Learning from Easy Missions (paper, section 4.2): start-state schedules and the Delta-Q switch.

The start states are grouped by the apparent size of the goal at the start of an
episode, which is what makes a mission easy: S1 = goal *large* (near), S2 = *medium*,
S3 = *small* (far), regardless of the goal's position and orientation in the image and
of the ball. A schedule is a sequence of such sets:

* ``lem``: S1, then S2, then S3 (the paper's solid line in Figure 7);
* ``partial``: S1 only, "if we know only the easy situations" (the finely dotted line);
* ``none``: no LEM, the robot placed anywhere (the broken line).

**The Delta-Q criterion** (FACTS 20: switch once the current set's Q-values have nearly
converged). Every ``window`` steps the trainer sums ``max_a Q(s, a)`` over the states
of the current set, ``Sigma_k``. Goals are rare events, so ``Sigma`` is noisy from one
window to the next (10-30 %); the criterion therefore looks at its *trend*: a
least-squares line through the last ``span`` values, whose rise over the span,
``|slope| * span``, is Delta Q. The schedule moves on to the next set once
``Delta Q < tolerance * mean(Sigma)`` over the span, after at least ``min_steps`` steps
on the current set and only once ``Sigma > 0`` (some goal has been scored from it: an
untouched all-zero table is "converged" too, trivially).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from numba import njit

#: Start-set codes used by the numba trainer: 0 = anywhere, k = S_k.
ANYWHERE, S1, S2, S3 = 0, 1, 2, 3
SET_NAMES = {ANYWHERE: "anywhere", S1: "S1 (goal large)", S2: "S2 (goal medium)", S3: "S3 (goal small)"}

SCHEDULES: dict[str, tuple[int, ...]] = {
    "lem": (S1, S2, S3),
    "partial": (S1,),
    "none": (ANYWHERE,),
}


@dataclass(frozen=True)
class LemCriterion:
    """When a schedule moves to its next start set (see the module docstring). Values are ours (L)."""

    #: Steps between two looks at the Q-values (also the resolution of the learning curve).
    window: int = 50_000
    #: How many windows the trend line is fitted through.
    span: int = 10
    #: Largest rise of Sigma max Q over the span, relative to its mean, that counts as converged.
    tolerance: float = 0.15
    #: Fewest steps spent on a set before switching away from it.
    min_steps: int = 500_000

    def __post_init__(self) -> None:
        if self.window < 1 or self.span < 2 or self.min_steps < 0:
            raise ValueError("window must be >= 1, span >= 2, min_steps >= 0")
        if not self.tolerance > 0.0:
            raise ValueError(f"tolerance must be > 0, got {self.tolerance!r}")

    def as_dict(self) -> dict:
        return asdict(self)


def schedule(name: str) -> np.ndarray:
    """The start-set codes of schedule ``name`` as an int64 array for the trainer."""
    try:
        return np.array(SCHEDULES[name], dtype=np.int64)
    except KeyError:
        raise ValueError(f"unknown LEM schedule {name!r}; expected one of {sorted(SCHEDULES)}") from None


@njit(cache=True)
def set_value(q: np.ndarray, state_set: np.ndarray, code: int) -> float:
    """Sigma over the states of start set ``code`` of max_a Q (``ANYWHERE``: all of S1+S2+S3).

    ``state_set[s]`` is the start set of state ``s`` (1, 2, 3 for S1, S2, S3; 0 when the
    goal is not seen), see :func:`robocup97.learning.senses.start_sets`.
    """
    total = 0.0
    for s in range(q.shape[0]):
        k = state_set[s]
        if k == 0 or (code != ANYWHERE and k != code):
            continue
        total += q[s].max()
    return total


@njit(cache=True)
def delta_q_step(
    history: np.ndarray, count: int, current: float, steps_on_set: int, tolerance: float, min_steps: int
) -> tuple[bool, int, float]:
    """One look at the criterion with this window's ``current`` Sigma.

    ``history`` holds the last ``len(history)`` (the span) values, oldest first, of which
    ``count`` are filled; it is shifted in place. Returns (switch now?, new count, Delta Q).
    """
    span = history.shape[0]
    for k in range(span - 1):
        history[k] = history[k + 1]
    history[span - 1] = current
    count = min(count + 1, span)
    if count < span:
        return False, count, math.nan
    mean_x = 0.5 * (span - 1)
    mean_y = history.mean()
    sxy, sxx = 0.0, 0.0
    for k in range(span):
        sxy += (k - mean_x) * (history[k] - mean_y)
        sxx += (k - mean_x) * (k - mean_x)
    delta = abs(sxy / sxx) * span
    return mean_y > 0.0 and delta < tolerance * mean_y and steps_on_set >= min_steps, count, delta
