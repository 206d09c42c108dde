"""Hand-written shooters on the paper's states: what the learned table is measured against.

:func:`hand_primitive` answers each of the 360 shooting states with one primitive, the
way an engineer would script the attacker with the same eyes and body (and, held until
the state changes, the same action rule):

* ball in the centre third: both motors forward (go to it, push it); once it is *large*
  (at the plate), arc towards the side where the goal is seen or was lost;
* ball to the left (right): spin towards it when it is near, else arc towards it;
* ball lost into the left (right): spin that way; ball unseen: spin left (search).

:func:`hand_table` writes that answer as a one-hot Q-table, so the evaluation plays it
through exactly the code path of a learned table. The Trackies team's stand-in attacker
(used only when no learned table is shipped) plays the same rule.
"""

from __future__ import annotations

import numpy as np

from robocup97.learning.qlearning import N_ACTIONS
from robocup97.learning.qtable import QTable, make_meta
from robocup97.vision.states import (
    BALL_LOST_RIGHT,
    BALL_UNSEEN,
    CENTRE,
    GOAL_LOST_LEFT,
    GOAL_LOST_RIGHT,
    GOAL_STATES,
    GOAL_UNSEEN,
    LARGE,
    LEFT,
    RIGHT,
    SHOOTING_STATES,
)

#: Name of the hand-written table's state numbering (the shooting ids).
HAND_SPACE = "shooting"


def primitive(left: int, right: int) -> int:
    """The primitive id driving the left and right motors at -1 (back), 0 (stop) or +1 (forward)."""
    return (left + 1) * 3 + (right + 1)


FORWARD = primitive(1, 1)
ARC_LEFT, ARC_RIGHT = primitive(0, 1), primitive(1, 0)
SPIN_LEFT, SPIN_RIGHT = primitive(-1, 1), primitive(1, -1)


def goal_side(goal_sub: int) -> int:
    """LEFT, CENTRE or RIGHT: where the goal is seen, or the side it was lost into (CENTRE if unknown)."""
    if goal_sub < GOAL_UNSEEN:
        return goal_sub // 9
    return {GOAL_LOST_LEFT: LEFT, GOAL_LOST_RIGHT: RIGHT}.get(goal_sub, CENTRE)


def hand_primitive(ball_sub: int, goal_sub: int) -> int:
    """The hand-written shooter's primitive for one state (see the module docstring)."""
    if ball_sub < BALL_UNSEEN:
        side, size = divmod(ball_sub, 3)
        if side == CENTRE:
            if size != LARGE:
                return FORWARD
            return {LEFT: ARC_LEFT, CENTRE: FORWARD, RIGHT: ARC_RIGHT}[goal_side(goal_sub)]
        if size == LARGE:
            return SPIN_LEFT if side == LEFT else SPIN_RIGHT
        return ARC_LEFT if side == LEFT else ARC_RIGHT
    return SPIN_RIGHT if ball_sub == BALL_LOST_RIGHT else SPIN_LEFT


def hand_table() -> QTable:
    """:func:`hand_primitive` as a one-hot table over the shooting states (value 1 on its primitive)."""
    values = np.zeros((SHOOTING_STATES, N_ACTIONS))
    for s in range(SHOOTING_STATES):
        values[s, hand_primitive(s // GOAL_STATES, s % GOAL_STATES)] = 1.0
    meta = make_meta(HAND_SPACE, values, gamma=0.0, steps=0, seed=0, task="shoot", policy="hand-written")
    return QTable(values, meta)


#: What the drift study's learners start from (:func:`robocup97.learning.drift.learning_drift`):
#: zeros, as every shipped learner, or the rules' policy, their primitive :data:`RULES_MARGIN`
#: above the other eight.
DRIFT_STARTS: tuple[str, ...] = ("zeros", "rules")
#: Lead of the rules' primitive in a table that starts from them: small against the values
#: learnt (0.8^(k-1) for a goal k decisions away), so learning can overturn it at once.
RULES_MARGIN: float = 0.01
