"""The learned attackers' controllers, as used in matches: held primitives over discrete states.

This is the interface the Trackies team builds on; it stays stable.

.. code-block:: python

    from robocup97.learning.policy import load_table, HeldPrimitiveController

    table = load_table("teams/data/trackies_shoot.npz", state_space="shooting")
    robot = HeldPrimitiveController(table)      # one per robot
    robot.reset()                               # at every kick-off / episode start
    primitive = robot.act(state_id)             # each 33 ms step: int in [0, 9)

* :func:`load_table` (re-exported from :mod:`robocup97.learning.qtable`) validates the
  file and raises :class:`~robocup97.learning.qtable.TableError` with the reason.
* :class:`HeldPrimitiveController` picks ``argmax_a Q(state, a)`` when the state
  *changes* and otherwise keeps the primitive it is holding, exactly as in training
  (paper, section 4.1). Like the trainer, a primitive held for ``max_hold_steps``
  steps without changing the state is dropped for the best *other* one (so a greedy
  robot does not stay stuck against a wall). Ties go to the optional ``rng`` (a
  ``numpy.random.Generator``), else to the lowest primitive id.
* :class:`ShootAvoidController` does the same over the combined shoot-and-avoid state
  of section 5 (see :mod:`robocup97.learning.coordination`): give it the shooting
  state id and the opponent substate each step; it tracks the "ball occluded" memory
  itself.
"""

from __future__ import annotations

import numpy as np

from robocup97.learning.qtable import QTable, TableError, load_table
from robocup97.world.drive import PWS_PRIMITIVES, PWS_STOP

__all__ = ["HeldPrimitiveController", "QTable", "ShootAvoidController", "TableError", "load_table"]

#: Re-decide after this many steps in one state when the table does not say (3 s).
DEFAULT_MAX_HOLD_STEPS = 90


class HeldPrimitiveController:
    """One robot's greedy policy over a Q-table, holding each primitive until the state changes."""

    def __init__(
        self,
        table: QTable,
        rng: np.random.Generator | None = None,
        max_hold_steps: int | None = None,
    ) -> None:
        if not isinstance(table, QTable):
            raise TypeError(f"table must be a QTable (see load_table), got {type(table).__name__}")
        if table.n_actions != len(PWS_PRIMITIVES):
            raise TableError(
                f"table has {table.n_actions} actions, expected {len(PWS_PRIMITIVES)} PWS primitives"
            )
        if rng is not None and not isinstance(rng, np.random.Generator):
            raise TypeError(f"rng must be a numpy.random.Generator or None, got {type(rng).__name__}")
        self.table = table
        self.rng = rng
        settings = table.meta.get("settings", {})
        hold = max_hold_steps if max_hold_steps is not None else settings.get("max_hold_steps")
        self.max_hold_steps = int(hold) if hold is not None else DEFAULT_MAX_HOLD_STEPS
        if self.max_hold_steps < 1:
            raise ValueError(f"max_hold_steps must be >= 1, got {self.max_hold_steps}")
        self.reset()

    @property
    def n_states(self) -> int:
        return self.table.n_states

    def reset(self) -> None:
        """Forget the held primitive (call at every kick-off)."""
        self.state = -1
        self.primitive = PWS_STOP
        self.held = 0

    def act(self, state_id: int) -> int:
        """The primitive to drive now, given this step's discrete state id."""
        state = self._check_state(state_id)
        self.held += 1
        if state != self.state:
            self.state = state
            self.primitive = self._greedy(state)
            self.held = 0
        elif self.held >= self.max_hold_steps:
            # Held this long without changing the state: as in training, try the best
            # *other* primitive so a greedy robot cannot stay stuck (e.g. against a wall).
            self.primitive = self._greedy(state, exclude=self.primitive)
            self.held = 0
        return self.primitive

    def _check_state(self, state_id: int) -> int:
        if isinstance(state_id, bool) or not isinstance(state_id, int | np.integer):
            raise TypeError(f"state_id must be an int, got {state_id!r}")
        state = int(state_id)
        if not 0 <= state < self.n_states:
            raise ValueError(
                f"state_id {state} is outside [0, {self.n_states}) of table {self.table.state_space!r}"
            )
        return state

    def _greedy(self, state: int, exclude: int = -1) -> int:
        row = self.table.values[state].copy()
        if exclude >= 0:
            row[exclude] = -np.inf
        best = np.flatnonzero(row == row.max())
        if self.rng is None or len(best) == 1:
            return int(best[0])
        return int(best[self.rng.integers(len(best))])


class ShootAvoidController(HeldPrimitiveController):
    """The shoot-and-avoid policy of section 5 over the combined state space.

    Feed it the env's ``state`` observation of the robot each step (the vector
    ``[shooting_id, ball_sub, goal_sub, opponent_sub, occluded]``, see
    :mod:`robocup97.vision.observe`); it keeps the last ball substate in which the ball
    was seen, so that while the ball is occluded by the opponent it uses the "occluded,
    last seen as k" substate the table was learnt with
    (:func:`robocup97.learning.coordination.combined_state`).
    """

    def __init__(
        self,
        table: QTable,
        rng: np.random.Generator | None = None,
        max_hold_steps: int | None = None,
    ) -> None:
        from robocup97.learning.coordination import SHOOT_AVOID_SPACE, SHOOT_AVOID_STATES

        if table.n_states != SHOOT_AVOID_STATES:
            raise TableError(
                f"a shoot-and-avoid table needs {SHOOT_AVOID_STATES} states ({SHOOT_AVOID_SPACE!r}), "
                f"got {table.n_states} ({table.state_space!r})"
            )
        super().__init__(table, rng, max_hold_steps)

    def reset(self) -> None:
        super().reset()
        self.last_seen_ball = -1

    def combined_state(self, observation) -> int:
        """The combined state id of this frame (updates the last-seen-ball memory)."""
        from robocup97.learning.coordination import combined_state, extended_ball
        from robocup97.learning.senses import BALL_STATES, BALL_VISIBLE, GOAL_STATES, OPPONENT_STATES

        try:
            _, ball, goal, opponent, occluded = (int(v) for v in observation)
        except (TypeError, ValueError):
            raise ValueError(
                "observation must be the state-mode vector [shooting_id, ball_sub, goal_sub, opponent_sub, "
                f"occluded], got {observation!r}"
            ) from None
        limits = (
            ("ball_sub", ball, BALL_STATES),
            ("goal_sub", goal, GOAL_STATES),
            ("opponent_sub", opponent, OPPONENT_STATES),
            ("occluded", occluded, 2),
        )
        for name, value, n in limits:
            if not 0 <= value < n:
                raise ValueError(f"{name} {value} is outside [0, {n})")
        if ball < BALL_VISIBLE:
            self.last_seen_ball = ball
        return int(combined_state(extended_ball(ball, bool(occluded), self.last_seen_ball), goal, opponent))

    def act(self, observation) -> int:  # type: ignore[override]
        """The primitive to drive now, given this step's ``state`` observation vector."""
        return super().act(self.combined_state(observation))
