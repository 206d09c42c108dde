"""The RL libraries people use, on the env as they would use it (skipped without the ``rl`` extra).

Run with ``python -m pip install -e ".[rl]"`` then ``python -m pytest tests/rl``.
"""

from __future__ import annotations

import numpy as np
import pytest

import robocup97
from robocup97 import Lineup, MatchRules
from robocup97.field import ATTACKER, GOALIE
from robocup97.rl import role_group_map, scenario_env

SHORT = MatchRules(match_seconds=4.0)
ROBOTS = (GOALIE,) + (ATTACKER,) * 4


def _env(mode: str, **kw):
    lineup = Lineup("t", ROBOTS, (mode,) * 5)
    return robocup97.parallel_env(home=lineup, away=lineup, rules=SHORT, noise="robocup97", **kw)


def test_role_group_map():
    env = _env("pixels")
    groups = role_group_map(env)
    assert groups == {
        "home_goalie": ["home_0"],
        "home_attacker": ["home_1", "home_2", "home_3", "home_4"],
        "away_goalie": ["away_0"],
        "away_attacker": ["away_1", "away_2", "away_3", "away_4"],
    }
    for agents in groups.values():
        assert len({env.observation_space(a).shape for a in agents}) == 1
    mixed = robocup97.parallel_env(home=Lineup("m", ROBOTS, ("truth", "state", "state", "blobs", "blobs")))
    assert role_group_map(mixed)["home_attacker_blobs"] == ["home_3", "home_4"]
    assert role_group_map(scenario_env("small_sided")) == {
        "home_goalie": ["home_0"],
        "home_attacker": ["home_1", "home_2"],
    }


@pytest.mark.parametrize("mode", ["truth", "state", "blobs", "pixels"])
def test_torchrl_wrapper_checks_specs_and_rolls_out(mode):
    pytest.importorskip("torchrl")
    from torchrl.envs.libs.pettingzoo import PettingZooWrapper
    from torchrl.envs.utils import check_env_specs

    env = _env(mode)
    # pixels: goalie and attackers see images of two sizes, so group them by role
    group_map = role_group_map(env) if mode == "pixels" else None
    wrapped = PettingZooWrapper(env=env, group_map=group_map, seed=0)
    check_env_specs(wrapped)
    rollout = wrapped.rollout(60)
    group = "home_attacker" if mode == "pixels" else "home"
    assert rollout.batch_size[0] == 60
    info = rollout.get(("next", group, "info"))
    expected = {"step", "goals_for"} | (set() if mode == "truth" else {"frame_kind", "frame_corrupted"})
    assert expected <= set(info.keys())
    assert rollout.get(("next", group, "info", "step"))[-1].max().item() == 60


def test_supersuit_vector_env_pickles_the_env_into_worker_processes():
    ss = pytest.importorskip("supersuit")
    env = scenario_env("small_sided", seconds=3.0)
    env.reset(seed=0)
    vec = ss.pettingzoo_env_to_vec_env_v1(env)
    vec = ss.concat_vec_envs_v1(vec, 2, num_cpus=2, base_class="stable_baselines3")
    try:
        obs = vec.reset()
        assert obs.shape == (6, 48)
        rng = np.random.default_rng(0)
        dones = 0
        for _ in range(200):
            obs, _, done, _ = vec.step(rng.integers(0, 9, size=6))
            dones += int(done.sum())
        assert dones >= 6  # 90-step episodes end and restart in the workers
    finally:
        vec.close()


def test_sb3_ppo_learns_a_few_steps_on_shoot():
    pytest.importorskip("stable_baselines3")
    ss = pytest.importorskip("supersuit")
    from stable_baselines3 import PPO

    env = scenario_env("shoot")
    env.reset(seed=1)
    vec = ss.concat_vec_envs_v1(
        ss.pettingzoo_env_to_vec_env_v1(env), 2, num_cpus=0, base_class="stable_baselines3"
    )
    model = PPO("MlpPolicy", vec, n_steps=64, batch_size=64, n_epochs=1, device="cpu")
    model.learn(total_timesteps=128)
    action, _ = model.predict(np.zeros(48, dtype=np.float32), deterministic=True)
    assert 0 <= int(action) < 9
    vec.close()
