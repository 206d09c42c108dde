"""The Trackies' four learned attackers: the shipped Q-tables through the learning room's
held-primitive controllers, the search for a lost ball (:data:`~robocup97_teams.trackies.SEARCH_AFTER`),
and a hand-written stand-in while no table is shipped.

A team's attackers keep their memories in records, one row each, so that
:meth:`~robocup97_teams.trackies.Trackies.act` decides for all four in one compiled call
(:func:`decide`); :meth:`LearnedAttacker.act` is the same call for one robot. Ties of a
table (an unvisited row is all ties) are drawn in Python from the robot's own generator,
as the controllers do.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.kit.actions import pws_primitive
from robocup97.kit.brains import kickoff_in
from robocup97.learning.policy import (
    MEMORY,
    OUT_OF_RANGE,
    UNDECIDED,
    HeldPrimitiveController,
    ShootAvoidController,
    as_state_vector,
    decision,
    forget,
    raise_out_of_range,
    shoot_avoid_id,
)
from robocup97.vision.states import (
    BALL_LOST_RIGHT,
    BALL_UNSEEN,
    CENTRE,
    GOAL_STATES,
    GOAL_UNSEEN,
    LARGE,
    LEFT,
    OPP_UNSEEN,
    RIGHT,
)
from robocup97.world.drive import PWS_FORWARD

jitcache.guard(__file__)

#: The ball substate "centre, large": at the plate (robocup97.vision.states numbering).
BALL_AT_PLATE = CENTRE * 3 + LARGE
#: A ``state`` observation with nothing in view (robocup97.vision.states numbering).
NOTHING_IN_VIEW = np.array([BALL_UNSEEN * GOAL_STATES + GOAL_UNSEEN, BALL_UNSEEN, GOAL_UNSEEN, OPP_UNSEEN, 0])


class StandInShooter:
    """A hand-written stand-in for the learned shooting policy, used only while
    ``teams/data/`` holds no trained table (results then carry the mark
    ``"stand-in attackers"``). It reads the same discrete state and answers with one
    primitive per state, so it holds each primitive until the state changes too:

    * ball in the centre third: both motors forward (push it); if the goal is seen to
      one side, arc towards that side on one track;
    * ball to the left (right): arc left (right) on one track, or spin when it is near;
    * ball lost into the left (right): spin left (right); ball unseen: spin left;
    * an opponent large and centred ahead of a ball not yet near: arc round it.
    """

    def reset(self, rng: object) -> None:
        pass

    def act(self, state_id: int, ball: int, goal: int, opponent: int) -> int:
        if ball < BALL_UNSEEN:
            side, size = divmod(ball, 3)
            if side == CENTRE:
                goal_side = goal // 9 if goal < GOAL_UNSEEN else CENTRE
                blocked = opponent < OPP_UNSEEN and opponent // 3 == CENTRE and opponent % 3 == LARGE
                if blocked and size != LARGE:
                    return pws_primitive(1.0, 0.5)  # an opponent in the way: arc round it
                turn = {LEFT: 0.5, CENTRE: 0.0, RIGHT: -0.5}[goal_side] if size == LARGE else 0.0
                return pws_primitive(1.0, turn)
            turn = 1.0 if side == LEFT else -1.0
            return pws_primitive(0.0 if size == LARGE else 1.0, turn if size == LARGE else 0.5 * turn)
        if ball == BALL_LOST_RIGHT:
            return pws_primitive(0.0, -1.0)
        return pws_primitive(0.0, 1.0)


#: An attacker's own memory, beside its two controllers' records
#: (:data:`robocup97.learning.policy.MEMORY`, one row each: shooting, shoot-and-avoid).
ATTACKER_MEMORY = np.dtype(
    [
        ("search_frames", np.int64),  # -1: no search (the tables alone)
        ("unseen_frames", np.int64),
        ("last_seen_ball", np.int64),
        ("avoids", np.bool_),  # it has a shoot-and-avoid table
        ("avoiding", np.bool_),
        ("blind", np.bool_),  # this frame's decision counts as a frame without the ball
    ],
    align=True,
)
_INT64 = np.dtype(np.int64)
#: :func:`_attackers_act`'s answers for an observation outside the state space.
_BAD_SUBSTATE, _BAD_STATE = -2, -3
#: The search: spinning on the spot towards where the ball was lost.
SPIN_LEFT, SPIN_RIGHT = pws_primitive(0.0, 1.0), pws_primitive(0.0, -1.0)


class LearnedAttacker:
    """An attacker driven by Q-tables through the learning room's held-primitive controllers:
    the shooting table, and the shoot-and-avoid table when an opponent is in view (if one is
    shipped). ``state`` observations: ``[state_id, ball_sub, goal_sub, opponent_sub, occluded]``.

    Its memory and its controllers' are records (``row``: a length-1 :data:`ATTACKER_MEMORY` array,
    ``memory``: a (1, 2) :data:`~robocup97.learning.policy.MEMORY` array, by default its
    own), so that :class:`~robocup97_teams.trackies.Trackies` decides for all four attackers
    in one compiled call (:func:`decide`); :meth:`act` is the same call for one robot."""

    def __init__(
        self,
        shoot: object | None,
        avoid: object | None,
        search_frames: int | None = None,
        row: np.ndarray | None = None,
        memory: np.ndarray | None = None,
    ) -> None:
        self.row = np.zeros(1, ATTACKER_MEMORY) if row is None else row
        self.memory = np.zeros((1, 2), MEMORY) if memory is None else memory
        self.record = self.row[0]
        #: Frames without the ball in view after which the robot turns on the spot to look
        #: for it (towards the side it was lost into), or None for the table alone.
        self.record["search_frames"] = -1 if search_frames is None else search_frames
        self.stand_in = StandInShooter() if shoot is None else None
        self.shoot = HeldPrimitiveController(shoot, memory=self.memory[0, 0:1]) if shoot is not None else None
        self.avoid = ShootAvoidController(avoid, memory=self.memory[0, 1:2]) if avoid is not None else None
        self.record["avoids"] = self.avoid is not None
        self.reset(None)
        if self.shoot is not None:
            # Compile (or load from numba's cache) the kernels now, not in the first timed act().
            self.act(NOTHING_IN_VIEW, {})
            self.reset(None)

    search_frames = property(lambda self: _frames(self.record["search_frames"]))
    unseen_frames = property(lambda self: int(self.record["unseen_frames"]))
    last_seen_ball = property(lambda self: int(self.record["last_seen_ball"]))
    avoiding = property(lambda self: bool(self.record["avoiding"]))

    def reset(self, rng: np.random.Generator | None) -> None:
        for controller in (self.shoot, self.avoid):
            if controller is not None and rng is not None:
                # Ties (an unvisited row is all ties) go to this robot's stream, as in
                # training and evaluation: the lowest id would reverse in every state
                # the training never met.
                controller.rng = rng
        _forget(self.record, self.memory[0, 0], self.memory[0, 1])

    def act(self, observation: np.ndarray, info: dict) -> int:
        if self.stand_in is not None:
            if info.get("events") and kickoff_in(info):
                self.reset(None)
            state_id, ball, goal, opponent, _ = observation.tolist()
            return self.stand_in.act(state_id, ball, goal, opponent)
        kickoff = int(bool(info.get("events")) and kickoff_in(info))
        return decide((self,), self.row, self.memory, (observation,), kickoff)[0]


def decide(
    attackers: Sequence[LearnedAttacker],
    rows: np.ndarray,
    memory: np.ndarray,
    observations: Sequence[np.ndarray],
    kickoffs: int,
) -> list[int]:
    """The learned ``attackers``' primitives (Python ints) in one compiled call: their
    records are ``rows[k]`` and ``memory[k]``, their ``state`` observations
    ``observations[k]``; bit k of ``kickoffs`` is set when a kick-off re-placed robot k.
    They play the first one's tables (a team's attackers share them), read now, as a
    controller reads its table at every decision. Observations that are not int64 state
    vectors are converted and checked robot by robot (a clear error for a bad one)."""
    first = attackers[0]
    shoot = first.shoot.table.values
    avoid = first.avoid.table.values if first.avoid is not None else shoot  # (unused then)
    actions = np.empty(len(attackers), dtype=np.int64)
    stop = -1
    if len(observations) == 4 and _vectors(observations):
        o0, o1, o2, o3 = observations
        stop = _four_act(rows, memory, o0, o1, o2, o3, kickoffs, shoot, avoid, actions)
    if stop < 0:
        observations = np.array([as_state_vector(o) for o in observations])
        stop = _attackers_act(rows, memory, observations, kickoffs, shoot, avoid, actions)
    out = actions.tolist()
    if UNDECIDED in out:  # a tie to draw from the robot's generator (or a NaN row)
        for k in range(stop):
            if out[k] == UNDECIDED:
                attacker = attackers[k]
                controller = attacker.avoid if attacker.avoiding else attacker.shoot
                out[k] = _after_tables(attacker.record, controller.settle())
    if stop < len(attackers):
        _refuse(attackers[stop], observations[stop], out[stop])
    return out


def _vectors(observations: Sequence[np.ndarray]) -> bool:
    """True if every observation is a 1-D int64 array, what the compiled call is compiled for."""
    # (``is`` first: the env's arrays carry numpy's own int64 dtype; an unpickled one is only equal)
    return all(
        type(o) is np.ndarray and o.ndim == 1 and (o.dtype is _INT64 or o.dtype == _INT64)
        for o in observations
    )


def _refuse(attacker: LearnedAttacker, observation: np.ndarray, code: int) -> None:
    """The ValueError for an observation outside the state space, as the controllers word it."""
    if code == _BAD_SUBSTATE:
        raise_out_of_range(observation)
    attacker.shoot._check_state(int(observation[0]))
    raise AssertionError(f"no fault found in observation {observation!r} (code {code})")


def _frames(value: int) -> int | None:
    return None if value < 0 else int(value)


@njit(cache=True)
def _attackers_act(rows, memory, observations, kickoffs, shoot, avoid, actions):
    """Each learned attacker's primitive into ``actions`` (:data:`UNDECIDED` where its
    controller leaves a tie to Python). Returns the number of robots decided: fewer when
    robot k's observation is outside the state space (``actions[k]`` says which part)."""
    for k in range(rows.shape[0]):
        a = rows[k]
        if kickoffs >> k & 1:  # the referee re-placed everybody: decide afresh
            _forget(a, memory[k, 0], memory[k, 1])
        action = _attacker_act(a, memory[k, 0], memory[k, 1], observations[k], shoot, avoid)
        actions[k] = action
        if action < UNDECIDED:
            return k
    return rows.shape[0]


@njit(cache=True)
def _four_act(rows, memory, o0, o1, o2, o3, kickoffs, shoot, avoid, actions):
    """:func:`_attackers_act` for a team's four attackers, their vectors one argument each
    (stacking them here costs less than in Python); -1 if one is not five long."""
    observations = np.empty((4, 5), np.int64)
    for k, observation in enumerate((o0, o1, o2, o3)):
        if observation.shape[0] != 5:
            return -1
        observations[k] = observation
    return _attackers_act(rows, memory, observations, kickoffs, shoot, avoid, actions)


@njit(cache=True)
def _attacker_act(a, shoot_memory, avoid_memory, observation, shoot, avoid):
    """One attacker's step: the search for a ball not seen for a while, else the tables."""
    ball = observation[1]
    a.blind = False
    if a.search_frames >= 0:
        if ball < BALL_UNSEEN:
            if a.unseen_frames > a.search_frames:
                _forget(a, shoot_memory, avoid_memory)  # found it: back to the tables, deciding afresh
            a.unseen_frames = 0
            a.last_seen_ball = ball
        elif a.unseen_frames > a.search_frames:
            return SPIN_RIGHT if ball == BALL_LOST_RIGHT else SPIN_LEFT
        else:
            a.blind = True
    return _after_tables(a, _tables(a, shoot_memory, avoid_memory, observation, shoot, avoid))


@njit(cache=True)
def _after_tables(a, action):
    """Count a blind frame, unless the ball vanished at the plate (last seen large in the
    centre) and the robot pushes straight on: a blind dribble is not a lost ball."""
    if a.blind and action >= 0 and not (a.last_seen_ball == BALL_AT_PLATE and action == PWS_FORWARD):
        a.unseen_frames += 1
    return action


@njit(cache=True)
def _tables(a, shoot_memory, avoid_memory, observation, shoot, avoid):
    """The shooting table's primitive, or the shoot-and-avoid table's while an opponent is in view."""
    avoiding = a.avoids and observation[3] < OPP_UNSEEN
    if avoiding != a.avoiding:
        # Switching behaviour is a state change: the new controller decides afresh
        # (its memory of where the ball was last seen is kept).
        if avoiding:
            last_seen = avoid_memory.last_seen_ball
            forget(avoid_memory)
            avoid_memory.last_seen_ball = last_seen
        else:
            forget(shoot_memory)
        a.avoiding = avoiding
    if a.avoids:  # its memory of the ball is kept current while it shoots, too
        state = shoot_avoid_id(avoid_memory, observation)
        if state == OUT_OF_RANGE:
            return _BAD_SUBSTATE
        if avoiding:
            return decision(avoid_memory, avoid, state)
    state = observation[0]
    if not 0 <= state < shoot.shape[0]:
        return _BAD_STATE
    return decision(shoot_memory, shoot, state)


@njit(cache=True)
def _forget(a, shoot_memory, avoid_memory):
    """Both controllers and the search forget (a kick-off, a ball found after a search)."""
    forget(shoot_memory)
    forget(avoid_memory)
    a.avoiding, a.unseen_frames, a.last_seen_ball = False, 0, BALL_UNSEEN
