"""Copies and pickles of the env continue exactly as the original, in every observation mode."""

from __future__ import annotations

import copy
import pickle
import subprocess
import sys

import numpy as np
import pytest

import robocup97
from robocup97 import Lineup, MatchRules
from robocup97.field import ATTACKER, GOALIE, Drive, RobotSpec
from tests.test_env import assert_same

MODES = ("truth", "state", "blobs", "pixels")
RULES = MatchRules(match_seconds=40.0, stuck_seconds=3.0)


def _copiers() -> dict:
    copiers = {"pickle": lambda e: pickle.loads(pickle.dumps(e)), "deepcopy": copy.deepcopy}
    try:
        import cloudpickle
    except ImportError:  # an optional extra (.[rl]); pickle and deepcopy still run
        return copiers
    copiers["cloudpickle"] = lambda e: cloudpickle.loads(cloudpickle.dumps(e))
    return copiers


def make(mode: str, **kw) -> robocup97.RoboCup97Env:
    """Home sees in ``mode`` over the 1997 link; away are holonomic (both action kinds logged)."""
    home = Lineup("h", (GOALIE,) + (ATTACKER,) * 4, (mode,) * 5)
    away = Lineup("a", (GOALIE,) + (RobotSpec(drive=Drive.HOLONOMIC),) * 4, ("truth",) * 5)
    return robocup97.parallel_env(home=home, away=away, rules=RULES, noise="robocup97", **kw)


def actions(env, rng: np.random.Generator, charge: bool = False) -> dict:
    """Random actions; ``charge``: every PWS robot drives flat out (so bodies meet)."""
    out = {}
    for agent in env.possible_agents:
        space = env.action_space(agent)
        if hasattr(space, "n"):
            out[agent] = 8 if charge else int(rng.integers(9))
        else:
            out[agent] = rng.uniform(-1, 1, 3) if not charge else np.array([1.0, 0.0, 0.0])
    return out


def in_contact(env) -> int:
    contacts = []
    for body in [*env.physics.bodies, env.physics.ball_body]:
        body.each_arbiter(lambda arbiter: contacts.append(arbiter))
    return len(contacts)


def continue_both(original, copies: dict, steps: int, seed: int) -> None:
    """Step the original and every copy with the same actions; every output equal at every step."""
    rng = np.random.default_rng(seed)
    for step in range(steps):
        if not original.agents:
            assert all(not c.agents for c in copies.values())
            return
        act = actions(original, rng)
        expected = original.step(act)
        for name, other in copies.items():
            got = other.step({a: (v.copy() if isinstance(v, np.ndarray) else v) for a, v in act.items()})
            assert_same(expected, got)
            assert other.state_hash() == original.state_hash(), (name, step)


@pytest.mark.parametrize("mode", MODES)
def test_a_mid_match_copy_continues_exactly(mode):
    env = make(mode)
    env.reset(seed=11)
    rng = np.random.default_rng(1)
    for k in range(200):
        env.step(actions(env, rng, charge=k < 90))
    assert in_contact(env) > 0  # where pymunk's own copy would lose the cached contacts
    copies = {name: fn(env) for name, fn in _copiers().items()}
    continue_both(env, copies, 250, seed=2)


def test_fresh_and_just_reset_envs_copy():
    fresh = make("state")
    copies = {name: fn(fresh) for name, fn in _copiers().items()}
    assert all(c.agents == [] and c.physics is None for c in copies.values())
    first = fresh.reset(seed=5)
    for c in copies.values():
        assert_same(first, c.reset(seed=5))
    continue_both(fresh, copies, 60, seed=3)
    # Reset (no step yet) with seed=None from a generator that has run on: a copy must
    # start the same episode, not a freshly seeded one.
    fresh.reset()
    again = {name: fn(fresh) for name, fn in _copiers().items()}
    continue_both(fresh, again, 60, seed=4)
    fresh.reset()  # and the next episode after that, too
    for c in again.values():
        c.reset()
    continue_both(fresh, again, 30, seed=5)


def test_a_finished_match_copies_and_a_copy_of_a_copy():
    env = make("blobs", max_cycles=45)
    env.reset(seed=8)
    rng = np.random.default_rng(0)
    while env.agents:
        env.step(actions(env, rng))
    finished = pickle.loads(pickle.dumps(env))
    assert finished.agents == [] and finished.state_hash() == env.state_hash()
    env.reset(seed=9)
    for _ in range(20):
        env.step(actions(env, rng))
    twice = copy.deepcopy(pickle.loads(pickle.dumps(env)))
    continue_both(env, {"twice": twice}, 30, seed=6)


def test_the_copy_is_checked_against_the_original():
    env = make("truth")
    env.reset(seed=0)
    env.step(actions(env, np.random.default_rng(0)))
    env.physics.place_ball(1.0, 1.0)  # moved by hand: no replay can get here
    with pytest.raises(RuntimeError, match="did not reach the original's state"):
        pickle.loads(pickle.dumps(env))


def test_a_pickle_is_small_and_holds_no_physics():
    env = make("truth")
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(300):
        env.step(actions(env, rng))
    data = pickle.dumps(env)
    assert len(data) < 40_000  # constructor args, a generator and a 300-step action log
    assert b"pymunk" not in data


UNPICKLE_AND_GO = """
import pickle, sys
import numpy as np
sys.path.insert(0, {root!r})
from tests.test_copying import actions
env = pickle.load(sys.stdin.buffer)
rng = np.random.default_rng(7)
for _ in range(100):
    env.step(actions(env, rng))
print(env.state_hash())
"""


def test_a_pickle_continues_the_same_in_another_process():
    from pathlib import Path

    env = make("state")
    env.reset(seed=3)
    rng = np.random.default_rng(0)
    for k in range(150):
        env.step(actions(env, rng, charge=k < 60))
    data = pickle.dumps(env)
    rng = np.random.default_rng(7)
    for _ in range(100):
        env.step(actions(env, rng))
    root = str(Path(__file__).resolve().parents[1])
    other = subprocess.run(
        [sys.executable, "-c", UNPICKLE_AND_GO.format(root=root)],
        input=data,
        capture_output=True,
        check=True,
    )
    assert other.stdout.decode().strip() == env.state_hash()


def test_draws_from_the_generator_by_a_wrapper_are_kept():
    """SuperSuit's frame skip draws from ``unwrapped.np_random`` between resets: a copy keeps them."""
    env = make("truth")
    env.reset(seed=2)
    rng = np.random.default_rng(0)
    for _ in range(30):
        env.np_random.integers(4, 5)  # what frame_skip_v0 does every step
        env.step(actions(env, rng))
    twin = pickle.loads(pickle.dumps(env))
    assert_same(env.reset(), twin.reset())  # the next episode, drawn from the generator as it is now
    continue_both(env, {"twin": twin}, 30, seed=1)
