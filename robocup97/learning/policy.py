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
* The decision is compiled: a controller's memory is one :data:`MEMORY` record (its own,
  or a row of a team's array passed as ``memory``), and :func:`decision` and
  :func:`shoot_avoid_id` are numba functions over such a record, so a team can decide
  for all its robots in one compiled call (the Trackies do). A tie for the generator is
  left to Python (:meth:`HeldPrimitiveController.settle`), which draws exactly as
  before: the same draws, in the same order, from the same generator.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.learning.coordination import combined_state as _combined_id
from robocup97.learning.coordination import extended_ball
from robocup97.learning.qtable import QTable, TableError, load_table
from robocup97.learning.senses import BALL_STATES, BALL_VISIBLE, GOAL_STATES, OPPONENT_STATES
from robocup97.world.drive import PWS_PRIMITIVES, PWS_STOP

__all__ = ["HeldPrimitiveController", "QTable", "ShootAvoidController", "TableError", "load_table"]

jitcache.guard(__file__)  # the kernels inline coordination's and the drive's constants and functions

#: Re-decide after this many steps in one state when the table does not say (3 s).
DEFAULT_MAX_HOLD_STEPS = 90
#: One bit per primitive, for the mask of primitives tried in a visit of a state.
_BITS = 1 << np.arange(len(PWS_PRIMITIVES))
_ALL_TRIED = (1 << len(PWS_PRIMITIVES)) - 1
_INT64 = np.dtype(np.int64)
#: A controller's memory, one record the compiled decision (:func:`decision`) reads and
#: writes: a team can keep its robots' records in one array and decide for all in one call.
MEMORY = np.dtype(
    [
        ("state", np.int64),
        ("primitive", np.int64),
        ("held", np.int64),
        ("tried", np.int64),  # bit mask of the primitives timed out in this visit of the state
        ("max_hold", np.int64),
        ("draws", np.bool_),  # ties go to a generator (Python's), not to the lowest id
        ("last_seen_ball", np.int64),  # ShootAvoidController's memory
    ],
    align=True,
)
#: What :func:`decision` answers when Python must choose (:meth:`HeldPrimitiveController._greedy`):
#: a tie to draw from the generator, or a row holding a NaN (whose error Python raises).
UNDECIDED = -1
#: What :func:`shoot_avoid_id` answers for a substate outside its range.
OUT_OF_RANGE = -1


class HeldPrimitiveController:
    """One robot's greedy policy over a Q-table, holding each primitive until the state changes.

    Its memory (:attr:`state`, :attr:`primitive`, :attr:`held`, :attr:`tried`) is a
    :data:`MEMORY` record: ``memory`` (a length-1 array, e.g. one row of a team's array)
    or its own.
    """

    def __init__(
        self,
        table: QTable,
        rng: np.random.Generator | None = None,
        max_hold_steps: int | None = None,
        memory: np.ndarray | None = None,
    ) -> None:
        if not isinstance(table, QTable):
            raise TypeError(f"table must be a QTable (see load_table), got {type(table).__name__}")
        if table.n_actions != len(PWS_PRIMITIVES):
            raise TableError(
                f"table has {table.n_actions} actions, expected {len(PWS_PRIMITIVES)} PWS primitives"
            )
        if memory is None:
            memory = np.zeros(1, MEMORY)
        elif not (isinstance(memory, np.ndarray) and memory.dtype == MEMORY and memory.shape == (1,)):
            raise TypeError("memory must be a length-1 array of robocup97.learning.policy.MEMORY records")
        self.memory = memory
        self.record = memory[0]  # a view: what the compiled calls read and write
        self.table = table
        self.rng = rng
        settings = table.meta.get("settings", {})
        hold = max_hold_steps if max_hold_steps is not None else settings.get("max_hold_steps")
        self.max_hold_steps = int(hold) if hold is not None else DEFAULT_MAX_HOLD_STEPS
        self.reset()

    @property
    def n_states(self) -> int:
        return self.table.n_states

    @property
    def rng(self) -> np.random.Generator | None:
        return self._rng

    @rng.setter
    def rng(self, rng: np.random.Generator | None) -> None:
        if rng is not None and not isinstance(rng, np.random.Generator):
            raise TypeError(f"rng must be a numpy.random.Generator or None, got {type(rng).__name__}")
        self._rng = rng
        self.record["draws"] = rng is not None

    @property
    def max_hold_steps(self) -> int:
        return int(self.record["max_hold"])

    @max_hold_steps.setter
    def max_hold_steps(self, steps: int) -> None:
        if steps < 1:
            raise ValueError(f"max_hold_steps must be >= 1, got {steps}")
        self.record["max_hold"] = steps

    # The record's fields, as the attributes they were before they moved into it.
    state = property(lambda self: _get(self, "state"), lambda self, v: _put(self, "state", v))
    primitive = property(lambda self: _get(self, "primitive"), lambda self, v: _put(self, "primitive", v))
    held = property(lambda self: _get(self, "held"), lambda self, v: _put(self, "held", v))
    tried = property(lambda self: _get(self, "tried"), lambda self, v: _put(self, "tried", v))

    def reset(self) -> None:
        """Forget the held primitive (call at every kick-off)."""
        forget(self.record)

    def act(self, state_id: int) -> int:
        """The primitive to drive now, given this step's discrete state id."""
        return self._act(self._check_state(state_id))

    def _act(self, state: int) -> int:
        """:meth:`act` for a state id already known to be valid."""
        primitive = decision(self.record, self.table.values, state)
        return primitive if primitive != UNDECIDED else self.settle()

    def settle(self) -> int:
        """The choice :func:`decision` left to Python (a tie to draw, or a NaN row), held from now."""
        record = self.record
        primitive = self._greedy(int(record["state"]), int(record["tried"]))
        record["primitive"], record["held"] = primitive, 0
        return primitive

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


def _get(controller: HeldPrimitiveController, name: str) -> int:
    return int(controller.record[name])


def _put(controller: HeldPrimitiveController, name: str, value: int) -> None:
    controller.record[name] = value


@njit(cache=True)
def forget(m):
    """:meth:`HeldPrimitiveController.reset` of the :data:`MEMORY` record ``m``: no state,
    no primitive held, no ball seen."""
    m.state, m.primitive, m.held, m.tried, m.last_seen_ball = -1, PWS_STOP, 0, 0, -1


@njit(cache=True)
def decision(m, values, state):
    """:meth:`HeldPrimitiveController.act` of the :data:`MEMORY` record ``m`` for a valid
    ``state`` of ``values`` (the Q-table): the primitive to drive, or :data:`UNDECIDED` when
    the greedy choice is a tie for the generator or meets a NaN (then ``m`` holds the state
    and the mask to choose with, and the controller's ``settle`` chooses and holds it)."""
    m.held += 1
    if state != m.state:
        m.state, m.tried = state, 0
    elif m.held >= m.max_hold:
        # Held this long without changing the state: try the best primitive not yet
        # tried in this visit, so a greedy robot cannot stay stuck (e.g. at a wall).
        m.tried |= 1 << m.primitive
        if m.tried == _ALL_TRIED:
            m.tried = 1 << m.primitive
    else:
        return m.primitive
    # The masked row's best, as numpy's argmax gives it (masked entries count as -inf).
    best, top, ties = 0, -np.inf, 0
    for a in range(values.shape[1]):
        v = -np.inf if m.tried & (1 << a) else values[state, a]
        if v != v:
            return UNDECIDED
        if v > top or a == 0:
            best, top, ties = a, v, 1
        elif v == top:
            ties += 1
    if ties > 1 and m.draws:
        return UNDECIDED
    m.primitive, m.held = best, 0
    return best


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
        memory: np.ndarray | None = None,
    ) -> None:
        from robocup97.learning.coordination import SHOOT_AVOID_SPACE, SHOOT_AVOID_STATES

        if table.n_states != SHOOT_AVOID_STATES:
            raise TableError(
                f"a shoot-and-avoid table needs {SHOOT_AVOID_STATES} states ({SHOOT_AVOID_SPACE!r}), "
                f"got {table.n_states} ({table.state_space!r})"
            )
        super().__init__(table, rng, max_hold_steps, memory)

    last_seen_ball = property(
        lambda self: _get(self, "last_seen_ball"), lambda self, v: _put(self, "last_seen_ball", v)
    )

    def combined_state(self, observation) -> int:
        """The combined state id of this frame (updates the last-seen-ball memory)."""
        state = shoot_avoid_id(self.record, as_state_vector(observation))
        if state == OUT_OF_RANGE:
            raise_out_of_range(observation)
        return state

    def act(self, observation) -> int:  # type: ignore[override]
        """The primitive to drive now, given this step's ``state`` observation vector."""
        # combined_state checked the substates, so the combined id is in the table's range.
        return self._act(self.combined_state(observation))


def as_state_vector(observation) -> np.ndarray:
    """``observation`` as the int64 vector ``[shooting_id, ball_sub, goal_sub, opponent_sub,
    occluded]`` (the env's own passes through), or a ValueError naming the expected form."""
    if type(observation) is np.ndarray and observation.dtype is _INT64 and observation.shape == (5,):
        return observation
    try:
        values = [int(v) for v in observation]
        if len(values) == 5:
            return np.array(values, dtype=np.int64)
    except (TypeError, ValueError, OverflowError):
        pass
    raise ValueError(
        "observation must be the state-mode vector [shooting_id, ball_sub, goal_sub, opponent_sub, "
        f"occluded], got {observation!r}"
    )


def raise_out_of_range(observation) -> None:
    """The ValueError naming the first substate of a state vector outside its range."""
    _, ball, goal, opponent, occluded = as_state_vector(observation).tolist()
    limits = (
        ("ball_sub", ball, BALL_STATES),
        ("goal_sub", goal, GOAL_STATES),
        ("opponent_sub", opponent, OPPONENT_STATES),
        ("occluded", occluded, 2),
    )
    for name, value, n in limits:
        if not 0 <= value < n:
            raise ValueError(f"{name} {value} is outside [0, {n})")


@njit(cache=True)
def shoot_avoid_id(m, observation):
    """:meth:`ShootAvoidController.combined_state` of the :data:`MEMORY` record ``m`` for a
    state vector: the combined id (``m``'s last-seen ball updated), or :data:`OUT_OF_RANGE`."""
    ball, goal, opponent, occluded = observation[1], observation[2], observation[3], observation[4]
    if not (
        0 <= ball < BALL_STATES
        and 0 <= goal < GOAL_STATES
        and 0 <= opponent < OPPONENT_STATES
        and 0 <= occluded < 2
    ):
        return OUT_OF_RANGE
    if ball < BALL_VISIBLE:
        m.last_seen_ball = ball
    return _combined_id(extended_ball(ball, occluded != 0, m.last_seen_ball), goal, opponent)
