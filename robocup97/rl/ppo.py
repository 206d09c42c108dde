"""Stable-Baselines3 PPO on the paper's states: the ``ppo`` entrants of the baselines table.

Two envs, one learner and one set of settings (:data:`PPO_SETTINGS`):

* :func:`train_ppo_vector`: the numba training world, many worlds a compiled call
  (:class:`robocup97.rl.vector.ShootVector`); one step is one decision, the primitive held
  until the state changes (the paper's action rule);
* :func:`train_ppo_pymunk`: the full pymunk ``shoot`` scenario (``state`` observations,
  goal rewards only) through PettingZoo's SuperSuit recipe, each primitive held
  :data:`PYMUNK_HOLD` frames.

Alone on the field the ``state`` observation is a function of the shooting state, so a
trained policy *is* a table over the 360 shooting states: :func:`policy_table` writes its
action probabilities as a :class:`~robocup97.learning.qtable.QTable`, whose greedy action is
the policy's most likely one. The table then plays every task of the baselines table
through the same code as the paper's tables (the training world's evaluation, the keeper,
matches through the Trackies' table-playing attackers). Needs the ``rl`` extra.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from robocup97.learning.qlearning import N_ACTIONS
from robocup97.learning.qtable import QTable, make_meta
from robocup97.learning.trainer import SHOOTING_SPACE, check_seed
from robocup97.vision import states as st

#: PPO's settings for both envs (SB3's defaults but for the rollout, the batch and a little entropy).
PPO_SETTINGS: dict[str, Any] = {
    "learning_rate": 3e-4, "n_steps": 128, "batch_size": 256, "n_epochs": 4, "gamma": 0.99,
    "ent_coef": 0.01, "device": "cpu",
}  # fmt: skip
#: Worlds of the vectorised env.
VECTOR_WORLDS = 16
#: Frames a primitive is held in the pymunk env (SuperSuit's frame skip), and its worker envs.
PYMUNK_HOLD, PYMUNK_ENVS = 4, 8


@dataclass
class PpoRun:
    """A trained PPO shooter: its policy as a table, and what training cost."""

    table: QTable
    #: Decisions (PPO's timesteps) and 33 ms world steps trained.
    decisions: int
    env_steps: int
    wall_seconds: float
    cpu_seconds: float


def action_probabilities(model: Any, obs: np.ndarray) -> np.ndarray:
    """The policy's action probabilities (float64, one row an observation) for ``obs``."""
    import torch

    with torch.no_grad():
        tensor, _ = model.policy.obs_to_tensor(obs)
        probs = model.policy.get_distribution(tensor).distribution.probs.cpu().numpy()
    return np.asarray(probs, dtype=np.float64).reshape(len(obs), N_ACTIONS)


def policy_table(model: Any, env: str, seed: int, decisions: int, env_steps: int) -> QTable:
    """The policy's action probabilities in each of the 360 shooting states, as a table."""
    from robocup97.rl.vector import observations

    values = action_probabilities(model, observations(np.arange(st.SHOOTING_STATES)))
    meta = make_meta(SHOOTING_SPACE, values, gamma=PPO_SETTINGS["gamma"], steps=env_steps, seed=seed,
                     task="shoot", policy="ppo", env=env, decisions=decisions)  # fmt: skip
    return QTable(values, meta)


def make_ppo(env: Any, seed: int, *, env_seeded: bool = False) -> Any:
    """SB3 PPO with :data:`PPO_SETTINGS` on ``env``, seeded, on one deterministic torch thread
    (the same seed and env give the same learner bit for bit; the machine is shared).

    ``env_seeded``: the env was reset with its seed already and cannot be seeded again
    (SuperSuit's concatenated envs have no ``seed``); SB3's seeding is then done here, the
    same as SB3 does it but for the env."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.utils import set_random_seed

    torch.set_num_threads(1)
    torch.use_deterministic_algorithms(True)
    if not env_seeded:
        return PPO("MlpPolicy", env, seed=seed, verbose=0, **PPO_SETTINGS)
    set_random_seed(seed)
    model = PPO("MlpPolicy", env, verbose=0, **PPO_SETTINGS)
    model.seed = seed
    model.action_space.seed(seed)
    return model


def train_ppo_vector(seed: int, decisions: int) -> PpoRun:
    """PPO for ``decisions`` decisions on :class:`~robocup97.rl.vector.ShootVector` (S1/S2/S3)."""
    from robocup97.rl.vector import ShootVector, sb3_vec_env

    seed = check_seed(seed)
    vector = ShootVector(VECTOR_WORLDS)
    wall, cpu = time.perf_counter(), time.process_time()
    model = make_ppo(sb3_vec_env(vector, seed), seed).learn(decisions)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    table = policy_table(model, "vector training world", seed, model.num_timesteps, vector.world_steps)
    return PpoRun(table, model.num_timesteps, vector.world_steps, wall, cpu)


def train_ppo_pymunk(seed: int, decisions: int) -> PpoRun:
    """PPO for ``decisions`` decisions of :data:`PYMUNK_HOLD` frames on the pymunk ``shoot``
    scenario, ``state`` observations, :data:`PYMUNK_ENVS` envs in this process (SuperSuit)."""
    import supersuit as ss
    from stable_baselines3.common.vec_env import VecMonitor

    from robocup97.rl.scenarios import scenario_env

    seed = check_seed(seed)
    env = ss.frame_skip_v0(scenario_env("shoot", observation="state"), PYMUNK_HOLD)
    env.reset(seed=seed)
    env = ss.pettingzoo_env_to_vec_env_v1(env)
    # In this process: on two shared cores the worker processes' pipes cost more than they
    # give (docs/rl.md, "Throughput for learners").
    env = VecMonitor(ss.concat_vec_envs_v1(env, PYMUNK_ENVS, num_cpus=0, base_class="stable_baselines3"))
    wall, cpu = time.perf_counter(), time.process_time()
    model = make_ppo(env, seed, env_seeded=True).learn(decisions)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    env.close()
    steps = model.num_timesteps * PYMUNK_HOLD
    table = policy_table(model, "pymunk shoot", seed, model.num_timesteps, steps)
    return PpoRun(table, model.num_timesteps, steps, wall, cpu)
