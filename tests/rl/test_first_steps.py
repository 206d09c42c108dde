"""What a new RL user meets first: the observation choice of the plain env, PettingZoo's
``env_fn`` pattern, and the ``rl`` extra bringing the test tools the README runs next."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

import robocup97
from robocup97 import Lineup, robocup97_v0

PYPROJECT = Path(__file__).resolve().parents[2] / "pyproject.toml"


@pytest.mark.parametrize("mode, shape", [("state", (5,)), ("blobs", (78,)), ("truth", (48,))])
def test_parallel_env_takes_the_observation_mode_of_every_robot(mode, shape):
    env = robocup97.parallel_env(observation=mode)
    assert {env.observation_space(a).shape for a in env.possible_agents} == {shape}
    observations, _ = env.reset(seed=0)
    assert all(env.observation_space(a).contains(o) for a, o in observations.items())


def test_observation_and_a_lineup_together_are_refused():
    with pytest.raises(ValueError, match="observation= or a home Lineup"):
        robocup97.parallel_env(observation="state", home=Lineup("me"))


def test_help_shows_the_observation_choice():
    assert 'parallel_env(observation="state")' in robocup97.parallel_env.__doc__


def test_the_pettingzoo_tutorial_env_fn_is_robocup97_v0():
    # PettingZoo's tutorials take a module with env() and parallel_env(): robocup97_v0.
    aec = robocup97_v0.env(observation="state")
    aec.reset(seed=0)
    assert aec.observation_space("home_1").nvec.tolist() == [360, 12, 30, 12, 2]
    assert robocup97_v0.parallel_env(observation="blobs").observation_space("away_0").shape == (78,)


def _requirements(extra: str, extras: dict[str, list[str]]) -> set[str]:
    names = set()
    for requirement in extras[extra]:
        if requirement.startswith("robocup97["):
            for inner in requirement[len("robocup97[") : -1].split(","):
                names |= _requirements(inner.strip(), extras)
        else:
            names.add(requirement.split(">")[0].split("=")[0].split("<")[0].strip())
    return names


def test_the_rl_extra_brings_pytest_and_xdist():
    # pytest's addopts (-n auto) need pytest-xdist: `pip install -e ".[rl]"` then pytest must work.
    project = tomllib.loads(PYPROJECT.read_text())
    extras = project["project"]["optional-dependencies"]
    assert "-n auto" in project["tool"]["pytest"]["ini_options"]["addopts"]
    assert {"pytest", "pytest-xdist", "stable-baselines3", "torch"} <= _requirements("rl", extras)
