"""From intents to actions: PWS primitives from (forward, turn), holonomic commands, a team's five.

A PWS robot sends one of the nine primitives (:data:`robocup97.world.drive.PWS_PRIMITIVES`,
each motor back / stop / forward); a holonomic one three fractions in ``[-1, 1]``
(forward, leftward, turn: positive turns counter-clockwise, to the robot's left).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.kit.geometry import clip
from robocup97.world.drive import PWS_PRIMITIVES

# Its kernels inline the kit's other kernels and freeze field constants.
jitcache.guard(__file__)

#: Primitive id of each (left, right) motor pair, indexed by motor + 1 (each in {-1, 0, 1}).
PRIMITIVE_IDS = np.zeros((3, 3), dtype=np.int64)
for _i, (_left, _right) in enumerate(PWS_PRIMITIVES.tolist()):
    PRIMITIVE_IDS[int(_left) + 1, int(_right) + 1] = _i
#: (left, right) motor commands of each primitive id.
MOTORS = np.ascontiguousarray(PWS_PRIMITIVES, dtype=np.float64)


@njit(cache=True)
def _motor(v):
    return 1 if v > 0.5 else -1 if v < -0.5 else 0


@njit(cache=True)
def pws_primitive(forward: float, turn: float) -> int:
    """The PWS primitive nearest to a (forward, turn) intent, each in [-1, 1].

    Tank steering: the left track runs at ``forward - turn``, the right at
    ``forward + turn``, each rounded to back/stop/forward. So (1, 0) is both forward,
    (0, 1) spins left on the spot and (1, 0.5) arcs left on the right track alone.
    """
    return PRIMITIVE_IDS[_motor(forward - turn) + 1, _motor(forward + turn) + 1]


@njit(cache=True)
def holonomic(forward: float, leftward: float, turn: float) -> tuple[float, float, float]:
    """A holonomic action, each component clipped to [-1, 1]."""
    return (clip(forward), clip(leftward), clip(turn))


@njit(cache=True)
def pws_actions(actions: np.ndarray) -> tuple[int, int, int, int, int]:
    """A team's five primitive ids (``actions``, shape (5,)) as a tuple."""
    return actions[0], actions[1], actions[2], actions[3], actions[4]


@njit(cache=True)
def holonomic_actions(actions: np.ndarray) -> tuple[tuple[float, float, float], ...]:
    """A team's five holonomic commands (``actions``, shape (5, 3)) as a tuple of 3-tuples."""
    a = actions
    return (
        (a[0, 0], a[0, 1], a[0, 2]),
        (a[1, 0], a[1, 1], a[1, 2]),
        (a[2, 0], a[2, 1], a[2, 2]),
        (a[3, 0], a[3, 1], a[3, 2]),
        (a[4, 0], a[4, 1], a[4, 2]),
    )
