"""One robot learns: the Gymnasium env, its registered ids, its checks and its copies."""

from __future__ import annotations

import copy
import pickle

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import robocup97.rl
from robocup97 import MatchRules
from robocup97.rl import SingleRobotEnv, match_env
from tests.test_env import assert_same


@pytest.mark.parametrize("env_id", sorted(robocup97.rl.registration.ENVS))
def test_registered_ids_make_envs_that_pass_gymnasiums_checker(env_id):
    short = {"seconds": 3.0} if "Shoot" in env_id else {"rules": MatchRules(match_seconds=3.0)}
    env = gym.make(env_id, **short)
    check_env(env.unwrapped)
    assert isinstance(env.unwrapped, SingleRobotEnv)
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs) and "step" in info


def test_make_by_module_path_imports_the_package():
    env = gym.make("robocup97.rl:robocup97/Shoot-v0")
    assert env.unwrapped.agent == "home_1"


def test_one_robot_among_shipped_teammates():
    env = match_env("away_2", teammates="usc_dreamteam", opponents="trackies", observation="blobs")
    obs, info = env.reset(seed=2)
    assert env.agent == "away_2" and obs.shape == (78,) and env.observation_space.contains(obs)
    rng = np.random.default_rng(0)
    total = 0.0
    for _ in range(100):
        obs, reward, terminated, truncated, info = env.step(int(rng.integers(9)))
        total += reward
        assert not terminated and not truncated and info["team_fault"] is False
    assert (
        env.unwrapped.driven.teams[0].name == "Trackies"
        and env.unwrapped.driven.teams[1].name == "USC Dreamteam"
    )


def test_only_one_learner():
    with pytest.raises(ValueError, match="drives one robot"):
        SingleRobotEnv(away="trackies")
    with pytest.raises(ValueError, match="agent name"):
        match_env("goalie")


@pytest.mark.parametrize("copier", [copy.deepcopy, lambda e: pickle.loads(pickle.dumps(e))])
def test_a_copy_continues_exactly_and_keeps_its_spec(copier):
    env = gym.make("robocup97/Match-v0", observation="state", noise="robocup97")
    env.reset(seed=9)
    rng = np.random.default_rng(1)
    for _ in range(150):
        env.step(int(rng.integers(9)))
    twin = copier(env)
    assert twin.unwrapped.spec.id == "robocup97/Match-v0"
    for _ in range(150):
        action = int(rng.integers(9))
        assert_same(env.step(action), twin.step(action))
    assert twin.unwrapped.state_hash() == env.unwrapped.state_hash()


def test_every_id_gives_the_same_info_keys():
    keys = set()
    for env_id in ("robocup97/Match-v0", "robocup97/Shoot-v0", "robocup97/ShootKeeper-v0"):
        env = gym.make(env_id)
        _, info = env.reset(seed=0)
        _, *_, step_info = env.step(env.action_space.sample())
        assert set(info) == set(step_info)
        keys.add(frozenset(info))
        env.close()
    assert keys == {frozenset({"step", "half", "kickoff", "goals_for", "goals_against", "frame_corrupted",
                               "frame_kind", "corrupted_frames", "team_fault"})}  # fmt: skip


def test_match_v0_observes_the_paper_states_by_default():
    env = gym.make("robocup97/Match-v0")
    assert env.observation_space.nvec.tolist() == [360, 12, 30, 12, 2]
