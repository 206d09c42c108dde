"""What the learning robot sees: the vision engineer's state kernels, as the trainer uses them.

Nothing is re-defined here; the states come from :mod:`robocup97.vision.states` (the
same njit kernels the env's geometric ``state`` path calls). This module only adds the
one question LEM asks of a state: which start set (goal large / medium / small) it
belongs to.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.vision.states import (
    BALL_STATES,
    BALL_UNSEEN,
    GOAL_STATES,
    GOAL_UNSEEN,
    LARGE,
    MEDIUM,
    OPP_UNSEEN,
    OPPONENT_STATES,
    SHOOTING_STATES,
    SMALL,
    avoid_state,
    shooting_state,
)

# The kernels read the states' numbering.
jitcache.guard(__file__)

__all__ = [
    "BALL_STATES",
    "BALL_UNSEEN",
    "BALL_VISIBLE",
    "GOAL_STATES",
    "GOAL_UNSEEN",
    "GOAL_VISIBLE",
    "OPPONENT_STATES",
    "OPP_UNSEEN",
    "SHOOTING_STATES",
    "avoid_state",
    "goal_set",
    "shooting_state",
    "start_sets",
]

#: Substates below these ids are "seen" (position x size [x orientation]); the rest are
#: unseen / lost-into-left / lost-into-right.
BALL_VISIBLE: int = 9
GOAL_VISIBLE: int = 27


@njit(cache=True)
def goal_set(goal_sub: int) -> int:
    """LEM start set of a goal substate: 1 = S1 (goal large), 2 = S2 (medium), 3 = S3 (small), 0 unseen."""
    if goal_sub >= GOAL_VISIBLE or goal_sub < 0:
        return 0
    size = (goal_sub // 3) % 3
    if size == LARGE:
        return 1
    if size == MEDIUM:
        return 2
    if size == SMALL:
        return 3
    return 0


def start_sets(n_states: int = SHOOTING_STATES) -> np.ndarray:
    """:func:`goal_set` of every shooting state id (``state_id % GOAL_STATES`` is its goal substate)."""
    return np.array([goal_set(s % GOAL_STATES) for s in range(n_states)], dtype=np.int64)


def state_fingerprint() -> str:
    """A short hash of the source that defines the states (vision kernels, camera, field numbers).

    Stored in every table's metadata: a table learnt on other state definitions can be
    recognised (its rows would mean different situations).
    """
    import hashlib
    from pathlib import Path

    import robocup97.field
    import robocup97.vision.camera
    import robocup97.vision.geometry
    import robocup97.vision.states

    digest = hashlib.sha256()
    modules = (robocup97.field, robocup97.vision.camera, robocup97.vision.geometry, robocup97.vision.states)
    for module in modules:
        source = Path(module.__file__)
        # A package (the geometry) is every module in it.
        for path in sorted(source.parent.glob("*.py")) if hasattr(module, "__path__") else [source]:
            digest.update(path.read_bytes())
    return digest.hexdigest()[:16]
