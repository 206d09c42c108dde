"""The plus attacker's task as a vectorised env on the numba training world: what PPO learns on.

:class:`PlusVector` runs ``n`` copies of the training world (:mod:`robocup97.learning.trainworld`)
and steps all of them in one compiled call, as :class:`robocup97.rl.vector.ShootVector`
does for the paper's states; what differs is what the robot sees and where it starts:

* the observation is the plus state (:func:`robocup97.learning.plus.senses.plus_state`,
  made every 33 ms world step, as a match attacker makes it every frame), split for a
  network into ``MultiDiscrete([36, 30])`` (ball situation, the paper's goal substate);
* each episode starts anywhere on the field or from S1 / S2 / S3 (the trainer's
  :func:`~robocup97.learning.trainer.start_episode` draws), drawn with
  :attr:`~robocup97.learning.plus.PlusSettings.start_weights`, and lasts ``anywhere_steps`` (60 s: a lost
  ball must be found, as in a match) or ``set_steps`` (15 s, the paper's).

One env step is one *decision*: the primitive is held until the plus state changes or
for ``max_hold_steps`` world steps, the rule :func:`robocup97.learning.plus.learner.choose`
follows in evaluation and matches. Reward 1 for a goal (terminated), 0 for an own goal
(terminated) or a timeout (*truncated*). A finished world restarts in the same call.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from numba import njit

from robocup97 import jitcache
from robocup97.learning.plus import PlusSettings
from robocup97.learning.plus.learner import draw, place_start, sense
from robocup97.learning.plus.senses import BALL_PLUS, PLUS_STATES, fresh_memory
from robocup97.learning.qlearning import N_ACTIONS
from robocup97.learning.trainer import TARGET_SIGN, check_seed
from robocup97.learning.trainworld import GOAL_SCORED, PLAYING, TrainParams, train_params, world_step
from robocup97.rl.vector import primitive_ids
from robocup97.vision import geometry as g
from robocup97.vision.states import GOAL_STATES

# The kernel inlines the training world's, the vision's and the plus senses' kernels.
jitcache.guard(__file__)

#: The observation (ball situation, goal substate) and action (the nine primitives) spaces.
OBSERVATION_SPACE = spaces.MultiDiscrete(np.array([BALL_PLUS, GOAL_STATES], dtype=np.int64))
ACTION_SPACE = spaces.Discrete(N_ACTIONS)


def observations(states: np.ndarray) -> np.ndarray:
    """Network observations ``(n, 2)`` (ball situation, goal substate) of plus state ids."""
    states = np.asarray(states, dtype=np.int64)
    return np.stack(np.divmod(states, GOAL_STATES), axis=1)


@njit(cache=True)
def _restart(robot, ball, blobs, memory, out, weights, set_steps, anywhere_steps, p, rng):
    """A fresh episode: (first plus state, its step limit)."""
    code = draw(weights, rng)  # index = set code: anywhere, S1, S2, S3
    limit = anywhere_steps if code == 0 else set_steps
    return place_start(robot, ball, blobs, memory, out, code, p, rng), limit


@njit(cache=True)
def plus_vector_step(
    robots, balls, memory, blobs, out, states, clocks, limits, actions, weights, set_steps, anywhere_steps,
    p: TrainParams, rng, max_hold, rewards, terminated, truncated, final_states, held,
):  # fmt: skip
    """One decision in every world: hold ``actions[i]`` until world i's plus state changes,
    its hold limit or its episode's end; restart the worlds that ended (their last state
    goes to ``final_states``). Returns the world steps taken in all."""
    total = 0
    for i in range(robots.shape[0]):
        robot, ball = robots[i], balls[i]
        s, a = states[i], actions[i]
        outcome, hold, timed_out = PLAYING, 0, False
        while True:
            outcome = world_step(robot, ball, a, TARGET_SIGN, p)
            hold += 1
            clocks[i] += 1
            if outcome != PLAYING:
                break
            s_next = sense(robot, ball, blobs[i], memory[i], out)
            if clocks[i] >= limits[i]:
                s, timed_out = s_next, True
                break
            if s_next != s or hold >= max_hold:
                s = s_next
                break
        total += hold
        held[i] = hold
        rewards[i] = 1.0 if outcome == GOAL_SCORED else 0.0
        terminated[i] = outcome != PLAYING
        truncated[i] = timed_out
        final_states[i] = s
        if outcome != PLAYING or timed_out:
            s, limits[i] = _restart(robot, ball, blobs[i], memory[i], out, weights, set_steps, anywhere_steps,
                                    p, rng)  # fmt: skip
            clocks[i] = 0
        states[i] = s
    return total


class PlusVector:
    """``n_envs`` training worlds playing the plus task, stepped together (module docstring).

    The interface of :class:`robocup97.rl.vector.ShootVector` (``reset(seed)``,
    ``step(actions) -> (observations, rewards, terminated, truncated, final)``,
    ``world_steps``, ``last_held``), so :func:`robocup97.rl.vector.sb3_vec_env` wraps it.
    """

    observation_space = OBSERVATION_SPACE
    action_space = ACTION_SPACE

    def __init__(self, n_envs: int = 16, settings: PlusSettings | None = None) -> None:
        if isinstance(n_envs, bool) or not isinstance(n_envs, int | np.integer) or n_envs < 1:
            raise ValueError(f"PlusVector: n_envs must be an int >= 1, got {n_envs!r}")
        self.n_envs = n = int(n_envs)
        self.settings = settings or PlusSettings()
        self._params = train_params()
        self._weights = np.array(self.settings.start_weights, dtype=np.float64)
        self._robots, self._balls = np.zeros((n, 6)), np.zeros((n, 4))
        self._memory = np.tile(fresh_memory(), (n, 1))
        self._blobs = np.zeros((n, 1, g.N_SLOTS, g.BLOB_SIZE))
        self._out = np.zeros(5, dtype=np.int64)
        self._states, self._clocks = np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64)
        self._limits = np.zeros(n, dtype=np.int64)
        self._rewards = np.zeros(n, dtype=np.float32)
        self._terminated, self._truncated = np.zeros(n, dtype=np.bool_), np.zeros(n, dtype=np.bool_)
        self._final = np.zeros(n, dtype=np.int64)
        self.last_held = np.zeros(n, dtype=np.int64)
        self._rng: np.random.Generator | None = None
        self.world_steps = 0

    def __repr__(self) -> str:
        return f"PlusVector(n_envs={self.n_envs}, start_weights={self.settings.start_weights})"

    def reset(self, seed: int | None = None) -> np.ndarray:
        """Every world at a fresh start; returns the observations ``(n_envs, 2)``."""
        if seed is not None or self._rng is None:
            self._rng = np.random.default_rng(None if seed is None else check_seed(seed))
        s = self.settings
        for i in range(self.n_envs):
            self._states[i], self._limits[i] = _restart(
                self._robots[i], self._balls[i], self._blobs[i], self._memory[i], self._out, self._weights,
                s.set_steps, s.anywhere_steps, self._params, self._rng,
            )  # fmt: skip
        self._clocks[:] = 0
        return observations(self._states)

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        if self._rng is None:
            raise RuntimeError("PlusVector: call reset() before step()")
        acts = primitive_ids("PlusVector", actions, self.n_envs)
        s = self.settings
        self.world_steps += plus_vector_step(
            self._robots, self._balls, self._memory, self._blobs, self._out, self._states, self._clocks,
            self._limits, acts, self._weights, s.set_steps, s.anywhere_steps, self._params,
            self._rng, s.max_hold_steps, self._rewards, self._terminated, self._truncated, self._final,
            self.last_held,
        )  # fmt: skip
        return (observations(self._states), self._rewards.copy(), self._terminated.copy(),
                self._truncated.copy(), observations(self._final))  # fmt: skip


#: Every plus state's observation, in state order (the rows of a policy table).
ALL_OBSERVATIONS = observations(np.arange(PLUS_STATES))
