"""The PettingZoo contract, determinism over whole trajectories, and bad input."""

import contextlib
import io
import math
import warnings

import numpy as np
import pytest
from pettingzoo.test import api_test, max_cycles_test, parallel_api_test, render_test
from pettingzoo.utils import parallel_to_aec

import robocup97
from robocup97 import ActionError, Lineup, robocup97_v0
from robocup97.field import ATTACKER, GOALIE, WORLD, Drive, RobotSpec
from robocup97.referee import MatchRules
from robocup97.world.drive import PWS_PRIMITIVES

SHORT = MatchRules(match_seconds=10.0)


def test_parallel_api():
    parallel_api_test(robocup97.parallel_env(rules=SHORT), num_cycles=200)


def test_aec_api():
    api_test(parallel_to_aec(robocup97.parallel_env(rules=SHORT)), num_cycles=50)


def test_max_cycles():
    max_cycles_test(robocup97_v0)


def test_render_modes():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # matplotlib's Agg backend cannot show a window
        render_test(lambda render_mode=None: robocup97_v0.env(rules=SHORT, render_mode=render_mode))
    frame = robocup97.parallel_env(rules=SHORT, render_mode="rgb_array")
    frame.reset(seed=0)
    image = frame.render()
    assert image.dtype == np.uint8 and image.shape[2] == 3 and image.shape[1] > 600


def test_env_card_and_id():
    env = robocup97.parallel_env()
    assert env.metadata["name"] == robocup97.ENV_ID == "robocup97_v0"
    for heading in (
        "Agents",
        "Action space",
        "Observation space",
        "Rewards",
        "Episode end",
        "Version history",
    ):
        assert heading in robocup97.RoboCup97Env.__doc__
    assert env.possible_agents == [f"home_{k}" for k in range(5)] + [f"away_{k}" for k in range(5)]


def play(seed, steps, action_seed=123, rules=SHORT, lineups=None):
    env = robocup97.parallel_env(rules=rules, **(lineups or {}))
    obs, infos = env.reset(seed=seed)
    rng = np.random.default_rng(action_seed)
    trace = [(obs, infos)]
    for _ in range(steps):
        if not env.agents:
            obs, infos = env.reset()
        actions = {a: int(rng.integers(0, 9)) for a in env.possible_agents}
        trace.append(env.step(actions))
    return trace, env


def assert_same(a, b):
    if isinstance(a, dict):
        assert a.keys() == b.keys()
        for k in a:
            assert_same(a[k], b[k])
    elif isinstance(a, (tuple, list)):
        assert len(a) == len(b)
        for x, y in zip(a, b):
            assert_same(x, y)
    elif isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and np.array_equal(a, b)
    else:
        assert a == b


def test_whole_trajectory_is_deterministic():
    """Two envs, one seed, thousands of seeded steps: equal at every step (not just the first)."""
    rules = MatchRules(match_seconds=60.0, stuck_seconds=3.0)
    (t1, e1), (t2, e2) = play(7, 2500, rules=rules), play(7, 2500, rules=rules)
    for step, (x, y) in enumerate(zip(t1, t2)):
        assert_same(x, y), step
    assert e1.state_hash() == e2.state_hash()
    (_t3, e3) = play(8, 2500, rules=rules)
    assert e3.state_hash() != e1.state_hash()


def test_different_seed_different_kickoff():
    a, b = robocup97.parallel_env(), robocup97.parallel_env()
    a.reset(seed=1)
    b.reset(seed=2)
    assert not np.array_equal(a.state(), b.state())


@pytest.mark.parametrize("seed", [-1, "abc", 1.5, True, [1]])
def test_bad_seed_is_refused(seed):
    with pytest.raises(ValueError, match="seed"):
        robocup97.parallel_env().reset(seed=seed)


@pytest.mark.parametrize("bad", [9, -1, 256, 3.5, float("nan"), None, "4", True, np.array([1, 2])])
def test_bad_pws_action_names_robot_and_value(env, bad):
    actions = dict.fromkeys(env.possible_agents, 4)
    actions["away_3"] = bad
    with pytest.raises(ActionError) as info:
        env.step(actions)
    assert info.value.agent == "away_3" and "away_3" in str(info.value)


def test_plain_int_actions_set_each_robots_wheels_and_its_log_row(env):
    """The all-at-once path of plain ints: robot i's wheels are the table's row of its own
    primitive, and the action log's row holds the ten primitives in agent order (a swapped
    index, or the log written from another step's row, fails here)."""
    chosen = [0, 1, 2, 3, 5, 6, 7, 8, 4, 8]
    env.step(dict(zip(env.possible_agents, chosen)))
    for i, primitive in enumerate(chosen):
        assert np.array_equal(env._commands[i, :2], PWS_PRIMITIVES[primitive]), i
    assert env._log.steps == 1 and env._log.primitives[0].tolist() == chosen
    assert env._log.actions(0) == dict(zip(env.possible_agents, chosen))


def test_numpy_integer_actions_are_accepted(env):
    actions = {a: np.int64(8) for a in env.possible_agents}
    actions["home_1"] = np.array(2)
    actions["away_2"] = np.uint8(6)
    env.step(actions)
    commands = env._commands[:, :2]
    assert np.array_equal(commands[1], PWS_PRIMITIVES[2]) and np.array_equal(commands[7], PWS_PRIMITIVES[6])
    assert all(np.array_equal(commands[i], PWS_PRIMITIVES[8]) for i in (0, 2, 3, 4, 5, 6, 8, 9))
    # The same match as with plain ints, step by step.
    plain = robocup97.parallel_env(rules=env.rules)
    plain.reset(seed=0)
    plain.step({a: int(v) for a, v in actions.items()})
    assert plain.state_hash() == env.state_hash()


def test_missing_and_unknown_agents(env):
    actions = dict.fromkeys(env.possible_agents, 4)
    del actions["home_4"]
    with pytest.raises(ActionError, match="home_4"):
        env.step(actions)
    actions["home_4"], actions["referee"] = 4, 4
    with pytest.raises(ActionError, match="referee"):
        env.step(actions)
    # The right number of actions, one of them under a wrong name (and a bad action after
    # it): the name is what is wrong first, and nothing counts as a step.
    del actions["away_1"]
    actions["away_4"] = "fast"
    with pytest.raises(ActionError, match="referee"):
        env.step(actions)
    assert env._step == 0 and env._log.steps == 0


@pytest.mark.parametrize(
    "bad",
    [[0, 0, 2.0], [math.nan, 0, 0], (0.0, math.nan, 0.0), (0.0, 0.0, -math.inf), [1, 1], "fast", None],
)
def test_bad_holonomic_action(bad):
    holo = RobotSpec(drive=Drive.HOLONOMIC)
    env = robocup97.parallel_env(rules=SHORT, away=Lineup("omni", (holo,) * 5))
    env.reset(seed=0)
    actions = {a: 4 for a in env.possible_agents[:5]} | {a: np.zeros(3) for a in env.possible_agents[5:]}
    env.step(actions)
    actions["away_0"] = bad
    with pytest.raises(ActionError, match="away_0"):
        env.step(actions)


@pytest.mark.parametrize("good", [(0.5, -0.5, 1.0), [1, 0, -1], np.array([0.1, 0.2, 0.3], np.float32)])
def test_holonomic_actions_as_tuples_lists_and_arrays(good):
    holo = RobotSpec(drive=Drive.HOLONOMIC)
    env = robocup97.parallel_env(rules=SHORT, away=Lineup("omni", (holo,) * 5))
    env.reset(seed=0)
    actions = {a: 4 for a in env.possible_agents[:5]} | {a: good for a in env.possible_agents[5:]}
    env.step(actions)
    assert np.allclose(env._commands[5], np.asarray(good, dtype=np.float64))


def test_infos_carry_score_clock_and_events(env):
    *_, infos = env.step(dict.fromkeys(env.possible_agents, 4))
    info = infos["away_1"]
    assert info["step"] == 1 and math.isclose(info["time"], 1 / 30)
    assert info["score"] == {"home": 0, "away": 0} and info["half"] == 0 and info["events"] == ()


def test_default_infos_are_numbers_with_the_same_keys_for_every_agent():
    """What a tensor library stacks: numbers only, one key set; the rich objects stay on the env."""
    home = Lineup("h", (GOALIE,) + (ATTACKER,) * 4, ("blobs",) + ("state",) * 4)
    env = robocup97.parallel_env(rules=SHORT, home=home, noise="robocup97")
    _, infos = env.reset(seed=4)
    keys = {"step", "half", "kickoff", "goals_for", "goals_against"}
    keys |= {"frame_corrupted", "frame_kind", "corrupted_frames"}
    assert infos["home_0"]["kickoff"] and all(info.keys() == keys for info in infos.values())
    rng = np.random.default_rng(0)
    kinds = set()
    for _ in range(120):
        *_, infos = env.step({a: int(rng.integers(9)) for a in env.agents})
        for info in infos.values():
            assert info.keys() == keys and not info["kickoff"]
            assert all(isinstance(v, (bool, int, float)) for v in info.values())
        kinds |= {infos[a]["frame_kind"] for a in env.possible_agents[:5]}
        truth = infos["away_2"]  # a truth robot has no camera: neutral frame values
        assert truth["frame_kind"] == 0 and truth["corrupted_frames"] == 0 and not truth["frame_corrupted"]
    assert len(kinds) > 1  # the 1997 link corrupted some frames
    assert env.score == {"home": 0, "away": 0} and env.events[0].kind == "kickoff"


def test_goals_for_and_against_are_each_sides_own():
    numeric = robocup97.parallel_env(rules=SHORT)
    numeric.reset(seed=0)
    numeric.physics.place_ball(WORLD.field.half_length - 0.3, 0.0, 3.0, 0.0)  # into the yellow goal
    numeric.physics.place_robot(5, 0.0, -2.0, 0.0)  # the away goalie steps aside
    for _ in range(30):
        *_, infos = numeric.step(dict.fromkeys(numeric.possible_agents, 4))
        if numeric.score["home"]:
            break
    assert numeric.score == {"home": 1, "away": 0}
    assert (infos["home_3"]["goals_for"], infos["home_3"]["goals_against"]) == (1, 0)
    assert (infos["away_3"]["goals_for"], infos["away_3"]["goals_against"]) == (0, 1)
    assert infos["home_3"]["kickoff"]


def test_info_mode_is_checked():
    with pytest.raises(ValueError, match="info_mode"):
        robocup97.parallel_env(info_mode="tensors")


def test_spaces_name_their_elements():
    home = Lineup("h", (GOALIE,) + (ATTACKER,) * 4, ("pixels", "state", "blobs", "truth", "truth"))
    env = robocup97.parallel_env(home=home, away=Lineup("o", (RobotSpec(drive=Drive.HOLONOMIC),) * 5))
    assert env.observation_space("home_1").labels[0] == "shooting_state"
    assert len(env.observation_space("home_2").labels) == env.observation_space("home_2").shape[0] == 78
    assert env.observation_space("home_2").labels[13] == "target_goal.seen"
    truth = env.observation_space("home_3")
    assert len(truth.labels) == truth.shape[0] == 48 and truth.labels[-1] == "half_fraction"
    assert env.observation_space("home_0").shape == (96, 96, 3)  # the goalie's mirror
    assert env.action_space("home_1").labels[4] == "left-stop/right-stop"
    assert env.action_space("away_0").labels == ("forward", "leftward", "turn")


def test_help_of_parallel_env_shows_the_card():
    for heading in ("Agents", "Action space", "Observation space", "Infos", "Copies", "Arguments"):
        assert f"**{heading}" in robocup97.parallel_env.__doc__


def test_truth_observation_is_in_attacking_frame():
    env = robocup97.parallel_env(
        rules=SHORT, home=Lineup("a", (ATTACKER,) * 5), away=Lineup("b", (ATTACKER,) * 5)
    )
    obs, _ = env.reset(seed=0)
    snap = env.snapshot()
    for agent, i in (("home_0", 0), ("away_0", 5)):
        sign = snap.attacks[snap.team[i]].sign
        x, y, cos, _sin = obs[agent][:4]
        assert np.isclose(x, sign * snap.robots[i, 0], atol=1e-5) and np.isclose(
            y, sign * snap.robots[i, 1], atol=1e-5
        )
        assert cos > 0.9  # every kicker faces the goal it attacks, in its own frame
    assert env.observation_space("home_0").contains(obs["home_0"])


def test_level_steps_hand_out_fresh_reward_and_end_dicts():
    """A step without a goal rewards 0.0 a robot (-0.0 for the away side, the -diff of the
    old formula: the results' bytes keep it), and its dicts are new each step: a caller that
    writes into one does not change the next. Catches the env's per-step templates handed
    out without their ``.copy()``, or a template of plain 0.0."""
    env = robocup97.parallel_env(max_cycles=3)
    env.reset(seed=0)
    still = dict.fromkeys(env.possible_agents, 4)
    _, rewards, terminations, truncations, _ = env.step(still)
    assert list(rewards) == env.possible_agents and set(rewards.values()) == {0.0}
    assert [math.copysign(1.0, rewards[a]) for a in ("home_0", "away_0")] == [1.0, -1.0]
    assert not any(terminations.values()) and not any(truncations.values())
    rewards["home_0"], terminations["home_1"], truncations["away_2"] = 7.0, True, True
    _, again, terminations2, truncations2, _ = env.step(still)
    assert again is not rewards and again["home_0"] == 0.0
    assert not terminations2["home_1"] and not truncations2["away_2"]
    _, _, terminations3, truncations3, _ = env.step(still)  # full time
    assert all(truncations3.values()) and not any(terminations3.values())
    assert not truncations2["away_0"]  # the last step's dicts are new ones too


def test_step_after_full_time_is_refused():
    env = robocup97.parallel_env(max_cycles=3)
    env.reset(seed=0)
    for _ in range(3):
        env.step(dict.fromkeys(env.possible_agents, 4))
    assert env.agents == []
    with pytest.raises(RuntimeError, match="reset"):
        env.step(dict.fromkeys(env.possible_agents, 4))


#: A mixed line-up with the 1997 link noise: four observation modes, each with its own
#: noise stream, so any process-dependent order of the modes (``hash()``, set order)
#: changes the observations.
MATCH_SCRIPT = """
import hashlib, numpy as np, robocup97
from robocup97 import Lineup
home = Lineup("mixed", observations=("pixels", "state", "blobs", "truth", "state"))
away = Lineup("mixed", observations=("state", "pixels", "truth", "blobs", "pixels"))
env = robocup97.parallel_env(home=home, away=away, noise="robocup97", max_cycles=300)
observations, infos = env.reset(seed=21)
rng = np.random.default_rng(5)
digest, corrupted = hashlib.blake2b(digest_size=16), 0
while env.agents:
    observations, rewards, _, _, infos = env.step({a: int(rng.integers(0, 9)) for a in env.possible_agents})
    for agent in env.possible_agents:
        digest.update(np.ascontiguousarray(observations[agent]).tobytes())
        digest.update(repr((rewards[agent], infos[agent].get("frame_noise"))).encode())
        corrupted += bool(infos[agent].get("frame_corrupted"))
print(digest.hexdigest(), env.state_hash(), corrupted)
"""


def test_same_seed_same_observations_in_fresh_processes_whatever_their_hash_seed():
    """Bit-identical observations in other interpreters (fresh pymunk, numba cache and a
    different ``PYTHONHASHSEED`` each), for a mixed line-up with link noise on."""
    import os
    import subprocess
    import sys

    outputs = []
    for hash_seed in ("1", "2"):
        environment = {**os.environ, "PYTHONHASHSEED": hash_seed}
        done = subprocess.run(
            [sys.executable, "-c", MATCH_SCRIPT], capture_output=True, text=True, env=environment, timeout=600
        )
        assert done.returncode == 0, done.stderr
        outputs.append(done.stdout.split())
    local = io.StringIO()
    with contextlib.redirect_stdout(local):
        exec(MATCH_SCRIPT, {})
    outputs.append(local.getvalue().split())
    assert outputs[0] == outputs[1] == outputs[2]
    assert int(outputs[0][2]) > 50  # the link did corrupt frames: the noise streams were used
