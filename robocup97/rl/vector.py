"""The ``shoot`` task as a vectorised env on the numba training world: many worlds a compiled call.

The pymunk ``shoot`` scenario gives a learner tens of thousands of 33 ms steps a second
at best; a neural learner such as PPO wants millions. :class:`ShootVector` runs ``n``
copies of the Q-learning trainer's world (:mod:`robocup97.learning.trainworld`: the same
field, robot, ball and vision definitions as matches) and steps all of them in one
compiled call.

One env step is one *decision*, as in the paper: the chosen primitive is held until the
robot's shooting state changes or for ``max_hold_steps`` world steps
(:class:`~robocup97.learning.qlearning.LearningSettings`), exactly the rule the Q-learning
trainer and the evaluation follow. Each episode starts from one of LEM's start sets drawn
uniformly from ``start_sets`` (the trainer's own :func:`~robocup97.learning.trainer.start_episode`)
and ends at a goal (reward 1, *terminated*), an own goal (0, terminated) or after
``episode_steps`` world steps (*truncated*). A finished world restarts in the same call.

Observations are the pymunk env's ``state`` mode, ``MultiDiscrete([360, 12, 30, 12, 2])``
(shooting state, ball, goal, opponent, occluded): alone on the field the opponent substate
is always 9 (unseen) and occluded 0, so a policy learnt here plays unchanged on
``state`` observations in the full env (``tests/rl/test_vector.py`` checks that one scores
there). What is approximate is the training world's (its docstring): a capsule robot
without a constraint solver, a ball without spin.

:func:`sb3_vec_env` wraps it as a Stable-Baselines3 ``VecEnv`` (SB3 is imported only
there); ``python -m robocup97.bench rl`` measures its speed.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from numba import njit

from robocup97 import jitcache
from robocup97.learning.lem import S1, S2, S3, SET_NAMES
from robocup97.learning.qlearning import N_ACTIONS, LearningSettings
from robocup97.learning.trainer import TARGET_SIGN, check_seed, observe, start_episode
from robocup97.learning.trainworld import GOAL_SCORED, PLAYING, TrainParams, train_params, world_step
from robocup97.observations import labelled
from robocup97.vision import states as st
from robocup97.vision.observe import StateObservation

# The kernels inline the training world's and the vision's: drop our cache when they change.
jitcache.guard(__file__)

#: The observation space (the env's ``state`` mode) and the action space (the nine primitives).
OBSERVATION_SPACE = labelled(
    spaces.MultiDiscrete(np.array(StateObservation.NVEC, dtype=np.int64)), st.STATE_FIELDS
)
ACTION_SPACE = spaces.Discrete(N_ACTIONS)


@njit(cache=True)
def _restart(robot, ball, memory, sets, p, rng) -> int:
    code = sets[int(rng.random() * sets.shape[0])]
    return start_episode(robot, ball, memory, code, p, rng)


@njit(cache=True)
def vector_step(
    robots: np.ndarray,
    balls: np.ndarray,
    memory: np.ndarray,
    states: np.ndarray,
    clocks: np.ndarray,
    actions: np.ndarray,
    sets: np.ndarray,
    p: TrainParams,
    rng: np.random.Generator,
    max_hold: int,
    episode_steps: int,
    rewards: np.ndarray,
    terminated: np.ndarray,
    truncated: np.ndarray,
    final_states: np.ndarray,
    held: np.ndarray,
) -> int:
    """One decision in every world: hold ``actions[i]`` until world i's state changes, its
    hold limit or its episode's end; restart the worlds that ended (their last state goes
    to ``final_states``). Returns the world steps taken in all."""
    total = 0
    for i in range(robots.shape[0]):
        robot, ball, mem = robots[i], balls[i], memory[i]
        s, a = states[i], actions[i]
        outcome, hold, timed_out = PLAYING, 0, False
        while True:
            outcome = world_step(robot, ball, a, TARGET_SIGN, p)
            hold += 1
            clocks[i] += 1
            if outcome != PLAYING:
                break
            s_next = observe(robot, ball, mem)
            if clocks[i] >= episode_steps:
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
            s = _restart(robot, ball, mem, sets, p, rng)
            clocks[i] = 0
        states[i] = s
    return total


def primitive_ids(owner: str, actions: Any, n_envs: int) -> np.ndarray:
    """``actions`` as ``n_envs`` int64 primitive ids (ValueError naming ``owner`` otherwise)."""
    acts = np.asarray(actions).reshape(-1)
    if acts.shape[0] != n_envs or not np.issubdtype(acts.dtype, np.integer):
        raise ValueError(f"{owner}: actions must be {n_envs} primitive ids, got {actions!r}")
    if acts.min() < 0 or acts.max() >= N_ACTIONS:
        raise ValueError(f"{owner}: a primitive id must be in [0, {N_ACTIONS}), got {acts.tolist()}")
    return acts.astype(np.int64)


def observations(states: np.ndarray) -> np.ndarray:
    """``state``-mode observations ``(n, 5)`` of shooting-state ids: alone on the field,
    nobody is in view (opponent unseen) and nothing is occluded."""
    states = np.asarray(states, dtype=np.int64)
    out = np.empty((len(states), 5), dtype=np.int64)
    out[:, 0] = states
    out[:, 1], out[:, 2] = np.divmod(states, st.GOAL_STATES)
    out[:, 3] = st.OPP_UNSEEN
    out[:, 4] = 0
    return out


class ShootVector:
    """``n_envs`` training worlds playing the ``shoot`` task, stepped together (module docstring).

    ``reset(seed)`` seeds the one generator every world draws its starts from;
    ``step(actions)`` returns ``(observations, rewards, terminated, truncated, final)``,
    arrays over the worlds, ``final`` the observation an ended episode ended on (the
    returned observation is already the next episode's first). ``world_steps`` counts the
    33 ms steps taken since construction, ``last_held`` those of each world's last decision.
    """

    observation_space = OBSERVATION_SPACE
    action_space = ACTION_SPACE

    def __init__(
        self,
        n_envs: int = 64,
        start_sets: Sequence[int] = (S1, S2, S3),
        settings: LearningSettings | None = None,
    ) -> None:
        if isinstance(n_envs, bool) or not isinstance(n_envs, int | np.integer) or n_envs < 1:
            raise ValueError(f"ShootVector: n_envs must be an int >= 1, got {n_envs!r}")
        sets = tuple(start_sets)
        if not sets or any(s not in (S1, S2, S3) for s in sets):
            raise ValueError(
                f"ShootVector: start_sets must be some of {S1, S2, S3} (S1-S3), got {start_sets!r}"
            )
        self.n_envs = int(n_envs)
        self.start_sets = sets
        self.settings = settings or LearningSettings()
        self._params = train_params()
        self._sets = np.array(sets, dtype=np.int64)
        n = self.n_envs
        self._robots, self._balls = np.zeros((n, 6)), np.zeros((n, 4))
        self._memory = np.zeros((n, 2), dtype=np.int64)
        self._states = np.zeros(n, dtype=np.int64)
        self._clocks = np.zeros(n, dtype=np.int64)
        self._rewards = np.zeros(n, dtype=np.float32)
        self._terminated, self._truncated = np.zeros(n, dtype=np.bool_), np.zeros(n, dtype=np.bool_)
        self._final = np.zeros(n, dtype=np.int64)
        self.last_held = np.zeros(n, dtype=np.int64)
        self._rng: np.random.Generator | None = None
        self.world_steps = 0

    def __repr__(self) -> str:
        sets = "/".join(SET_NAMES[s].split()[0] for s in self.start_sets)
        return f"ShootVector(n_envs={self.n_envs}, start_sets={sets})"

    def reset(self, seed: int | None = None) -> np.ndarray:
        """Every world at a fresh start; returns the observations ``(n_envs, 5)``."""
        if seed is not None or self._rng is None:
            self._rng = np.random.default_rng(None if seed is None else check_seed(seed))
        for i in range(self.n_envs):
            self._states[i] = _restart(self._robots[i], self._balls[i], self._memory[i], self._sets,
                                       self._params, self._rng)  # fmt: skip
        self._clocks[:] = 0
        return observations(self._states)

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        if self._rng is None:
            raise RuntimeError("ShootVector: call reset() before step()")
        acts = primitive_ids("ShootVector", actions, self.n_envs)
        s = self.settings
        self.world_steps += vector_step(
            self._robots, self._balls, self._memory, self._states, self._clocks, acts,
            self._sets, self._params, self._rng, s.max_hold_steps, s.episode_steps, self._rewards,
            self._terminated, self._truncated, self._final, self.last_held,
        )  # fmt: skip
        return (observations(self._states), self._rewards.copy(), self._terminated.copy(),
                self._truncated.copy(), observations(self._final))  # fmt: skip


def sb3_vec_env(vector: ShootVector, seed: int = 0) -> Any:
    """``vector`` as a Stable-Baselines3 ``VecEnv`` (needs the ``rl`` extra). An ended
    episode's info has ``terminal_observation`` and, when time ran out,
    ``TimeLimit.truncated`` (SB3 bootstraps those), and ``is_success`` (a goal)."""
    from stable_baselines3.common.vec_env import VecEnv

    class ShootVecEnv(VecEnv):
        render_mode = None

        def __init__(self) -> None:
            self.vector, self._seed, self._actions = vector, seed, None
            super().__init__(vector.n_envs, vector.observation_space, vector.action_space)

        def reset(self) -> np.ndarray:
            seed = self._seeds[0] if self._seeds[0] is not None else self._seed
            self._reset_seeds()
            return self.vector.reset(seed)

        def step_async(self, actions: np.ndarray) -> None:
            self._actions = actions

        def step_wait(self):
            obs, rewards, terminated, truncated, final = self.vector.step(self._actions)
            infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
            for i in np.flatnonzero(terminated | truncated):
                infos[i] = {"terminal_observation": final[i], "TimeLimit.truncated": bool(truncated[i]),
                            "is_success": bool(rewards[i] > 0.0)}  # fmt: skip
            return obs, rewards, terminated | truncated, infos

        def close(self) -> None:
            pass

        def get_attr(self, attr_name: str, indices=None) -> list[Any]:
            return [getattr(self, attr_name)] * len(self._indices(indices))

        def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
            setattr(self, attr_name, value)

        def env_method(self, method_name: str, *args, indices=None, **kwargs) -> list[Any]:
            raise AttributeError(f"ShootVecEnv has no per-world method {method_name!r}")

        def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
            return [False] * len(self._indices(indices))

        def _indices(self, indices) -> list[int]:
            if indices is None:
                return list(range(self.num_envs))
            return [indices] if isinstance(indices, int) else list(indices)

    return ShootVecEnv()
