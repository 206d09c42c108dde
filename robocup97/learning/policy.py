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
  steps without changing the state is dropped for the best one not yet tried in this
  visit of the state (so a greedy robot does not stay stuck against a wall). In a
  15 s training episode that is the best *other* one, as the trainer does; over a
  10 min match a robot can time out in one state again and again, and alternating
  between the two best primitives (say, forward into a wall and stop) would keep it
  there for good. Ties go to the optional ``rng`` (a ``numpy.random.Generator``; an
  unvisited row is all ties, and the trainer breaks them at random too), else to the
  lowest primitive id.
* :class:`ShootAvoidController` does the same over the combined shoot-and-avoid state
  of section 5 (see :mod:`robocup97.learning.coordination`): give it the shooting
  state id and the opponent substate each step; it tracks the "ball occluded" memory
  itself.
"""

from __future__ import annotations

import functools

import numpy as np

from robocup97.learning.qtable import QTable, TableError, load_table
from robocup97.learning.senses import BALL_STATES, BALL_VISIBLE, GOAL_STATES, OPPONENT_STATES
from robocup97.world.drive import PWS_PRIMITIVES, PWS_STOP

__all__ = ["HeldPrimitiveController", "QTable", "ShootAvoidController", "TableError", "load_table"]

#: Re-decide after this many steps in one state when the table does not say (3 s).
DEFAULT_MAX_HOLD_STEPS = 90
#: One bit per primitive, for the mask of primitives tried in a visit of a state.
_BITS = 1 << np.arange(len(PWS_PRIMITIVES))
_ALL_TRIED = (1 << len(PWS_PRIMITIVES)) - 1
_INT64 = np.dtype(np.int64)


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
        self.tried = 0  # bit mask of the primitives timed out in this visit of the state

    def act(self, state_id: int) -> int:
        """The primitive to drive now, given this step's discrete state id."""
        return self._act(self._check_state(state_id))

    def _act(self, state: int) -> int:
        """:meth:`act` for a state id already known to be valid."""
        self.held += 1
        if state != self.state:
            self.state = state
            self.tried = 0
            self.primitive = self._greedy(state)
            self.held = 0
        elif self.held >= self.max_hold_steps:
            # Held this long without changing the state: try the best primitive not yet
            # tried in this visit, so a greedy robot cannot stay stuck (e.g. at a wall).
            self.tried |= 1 << self.primitive
            if self.tried == _ALL_TRIED:
                self.tried = 1 << self.primitive
            self.primitive = self._greedy(state, self.tried)
            self.held = 0
        return self.primitive

    def _check_state(self, state_id: int) -> int:
        if type(state_id) is int:  # the usual case, checked first because act() runs every step
            state = state_id
        elif isinstance(state_id, bool) or not isinstance(state_id, int | np.integer):
            raise TypeError(f"state_id must be an int, got {state_id!r}")
        else:
            state = int(state_id)
        if not 0 <= state < len(self.table.values):
            raise ValueError(
                f"state_id {state} is outside [0, {self.n_states}) of table {self.table.state_space!r}"
            )
        return state

    def _greedy(self, state: int, tried: int = 0) -> int:
        """The best primitive of ``state`` outside the bit mask ``tried``; ties to ``rng``."""
        # Read the table now, not at construction: a re-entered state decides afresh on
        # whatever the table holds then.
        row = self.table.values[state]
        if tried:
            row = np.where(_BITS & tried, -np.inf, row)
        if self.rng is None:
            # argmax is the first of the best (the tie rule), unless the row holds a NaN:
            # then no action is best and the general path below raises.
            best = int(row.argmax())
            value = row[best]
            if value == value:
                return best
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
        self._extended, self._combined = _state_tables()

    def reset(self) -> None:
        super().reset()
        self.last_seen_ball = -1

    def combined_state(self, observation) -> int:
        """The combined state id of this frame (updates the last-seen-ball memory)."""
        # The env's own vector (int64, 1-D): its tolist() already is the ints that converting
        # each value makes, for a fraction of the cost.
        fast = type(observation) is np.ndarray and observation.dtype is _INT64 and observation.ndim == 1
        try:
            values = observation.tolist() if fast else (int(v) for v in observation)
            _, ball, goal, opponent, occluded = values
        except (TypeError, ValueError):
            raise ValueError(
                "observation must be the state-mode vector [shooting_id, ball_sub, goal_sub, opponent_sub, "
                f"occluded], got {observation!r}"
            ) from None
        if not (
            0 <= ball < BALL_STATES
            and 0 <= goal < GOAL_STATES
            and 0 <= opponent < OPPONENT_STATES
            and 0 <= occluded < 2
        ):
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
        last = self.last_seen_ball
        if -1 <= last < BALL_VISIBLE:
            ball_ext = self._extended[occluded][last + 1][ball]
        else:  # a memory set from outside: the kernel itself decides
            from robocup97.learning.coordination import extended_ball

            ball_ext = int(extended_ball(ball, bool(occluded), last))
        return self._combined[ball_ext][goal][opponent]

    def act(self, observation) -> int:  # type: ignore[override]
        """The primitive to drive now, given this step's ``state`` observation vector."""
        # combined_state checked the substates, so the combined id is in the table's range.
        return self._act(self.combined_state(observation))


@functools.cache
def _state_tables() -> tuple[list, list]:
    """Look-up tables of the coordination kernels, made once by calling them on every input.

    ``extended[occluded][last_seen + 1][ball]`` is
    :func:`~robocup97.learning.coordination.extended_ball` (``last_seen`` in
    ``[-1, BALL_VISIBLE)``) and ``combined[ball_ext][goal][opponent]`` is
    :func:`~robocup97.learning.coordination.combined_state`, both as Python ints: indexing
    nested lists costs far less per step than two compiled calls.
    """
    from robocup97.learning.coordination import BALL_EXTENDED, combined_state, extended_ball

    memories = range(-1, BALL_VISIBLE)
    extended = [
        [[int(extended_ball(b, bool(occ), last)) for b in range(BALL_STATES)] for last in memories]
        for occ in range(2)
    ]
    combined = [
        [[int(combined_state(e, g, o)) for o in range(OPPONENT_STATES)] for g in range(GOAL_STATES)]
        for e in range(BALL_EXTENDED)
    ]
    return extended, combined
