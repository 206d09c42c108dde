"""The vision observation modes in the env: exact spaces, PettingZoo API, seeds, infos, views."""

from __future__ import annotations

import numpy as np
import pytest
from pettingzoo.test import api_test, parallel_api_test
from pettingzoo.utils import parallel_to_aec

import robocup97
from robocup97 import Lineup
from robocup97.referee import MatchRules
from robocup97.vision import geometry as g
from robocup97.vision.camera import ATTACKER_CAMERA
from robocup97.vision.sight import Sight

SHORT = MatchRules(match_seconds=4.0)
MODES = [
    ("state", "geometric"),
    ("state", "pixels"),
    ("blobs", "geometric"),
    ("blobs", "pixels"),
    ("pixels", None),
]


def make(mode, path=None, noise="robocup97", away_mode=None, **kw):
    options = {"vision_path": path} if path else {}
    return robocup97.parallel_env(
        home=Lineup.uniform("home", observation=mode),
        away=Lineup.uniform("away", observation=away_mode or mode),
        rules=SHORT, noise=noise, observation_options=options, **kw,
    )  # fmt: skip


@pytest.mark.parametrize(("mode", "path"), MODES)
def test_pettingzoo_api_in_every_mode(mode, path):
    parallel_api_test(make(mode, path), num_cycles=40)
    api_test(parallel_to_aec(make(mode, path)), num_cycles=10)


@pytest.mark.parametrize(("mode", "path"), MODES)
def test_observations_are_in_their_exact_spaces_and_infos_report_corruption(mode, path):
    env = make(mode, path)
    obs, infos = env.reset(seed=3)
    rng = np.random.default_rng(0)
    corrupted = 0
    for _ in range(60):
        for agent, o in obs.items():
            space = env.observation_space(agent)
            assert space.contains(o), (agent, o)
            assert o.dtype == space.dtype
        obs, _, _, _, infos = env.step({a: int(rng.integers(9)) for a in env.agents})
        corrupted += sum(infos[a]["frame_corrupted"] for a in env.agents)
        assert all(isinstance(infos[a]["frame_corrupted"], bool) for a in env.agents)
    assert corrupted > 0
    assert infos["home_1"]["corrupted_frames"] >= int(infos["home_1"]["frame_corrupted"])


def test_pixels_spaces_per_camera():
    env = make("pixels")
    assert env.observation_space("home_0").shape == (96, 96, 3)  # the goalie's mirror
    assert env.observation_space("home_1").shape == (72, 96, 3)  # an attacker's wide lens


@pytest.mark.parametrize(("mode", "path"), [("state", "geometric"), ("blobs", "pixels")])
def test_same_seed_same_observations_and_corruption(mode, path):
    runs = []
    for _ in range(2):
        env = make(mode, path)
        obs, _ = env.reset(seed=7)
        rng = np.random.default_rng(1)
        trace = [np.stack([obs[a] for a in env.possible_agents])]
        for _ in range(90):
            obs, _, _, _, infos = env.step({a: int(rng.integers(9)) for a in env.agents})
            trace.append(np.stack([obs[a] for a in env.possible_agents]))
            trace.append(np.array([infos[a]["frame_corrupted"] for a in env.possible_agents]))
        runs.append(trace)
    for a, b in zip(*runs):
        assert np.array_equal(a, b)


def test_reset_forgets_tracker_memory():
    env = make("state", noise="clean")
    first, _ = env.reset(seed=4)
    rng = np.random.default_rng(2)
    for _ in range(60):
        env.step({a: int(rng.integers(9)) for a in env.agents})
    again, _ = env.reset(seed=4)
    for agent in env.possible_agents:
        assert np.array_equal(first[agent], again[agent])


def test_teams_choose_modes_and_a_bad_vision_path_is_named():
    env = make("state", away_mode="blobs", noise="clean")
    obs, _ = env.reset(seed=0)
    assert obs["home_1"].shape == (5,) and obs["away_1"].shape == (78,)
    with pytest.raises(ValueError, match="vision_path"):
        make("state", "rays")
    with pytest.raises(ValueError, match="unknown noise profile"):
        make("state", noise="loud")


def test_state_and_blobs_modes_share_one_sight_and_each_robot_gets_its_own_row():
    env = make("state", away_mode="blobs", noise="clean")
    state_mode, blobs_mode = env.modes
    assert state_mode.shared is blobs_mode.shared  # one camera pass a step for all ten
    obs, _ = env.reset(seed=3)
    rng = np.random.default_rng(3)
    for _ in range(20):
        obs, *_ = env.step({a: int(rng.integers(9)) for a in env.agents})
    # The same frames seen by a sight of one robot alone give that robot's observation.
    sight = state_mode.sight
    for robot, agent, mode in ((2, "home_2", state_mode), (7, "away_2", blobs_mode)):
        alone = Sight(sight.specs, [robot], sight.world, "clean")
        alone.reset(np.random.default_rng(0))
        alone.memory[:] = sight.memory[sight.robots.tolist().index(robot)]
        alone.prev_blobs[:] = sight.prev_blobs[sight.robots.tolist().index(robot)]
        snapshot = sight.snapshot
        alone.step(snapshot)
        if mode is state_mode:
            assert np.array_equal(obs[agent], alone.states[0])
        else:  # the first slot (the ball): seen flag, centre x over width, area over pixels
            cam = ATTACKER_CAMERA
            ball = alone.blobs[0, g.SLOT_BALL]
            expected = (ball[g.SEEN], ball[g.CX] / cam.width, ball[g.AREA] / (cam.width * cam.height))
            assert np.allclose(obs[agent][[g.SEEN, g.CX, g.AREA]], expected, atol=1e-6)


def test_state_mode_skips_the_own_goal_no_state_reads_and_keeps_every_state():
    env = make("state", away_mode="blobs", noise="clean")
    env.reset(seed=5)
    sight = env.modes[0].sight
    full = Sight(sight.specs, sight.robots.tolist(), sight.world, "clean")  # every blob
    full.reset(np.random.default_rng(0))
    full.step(sight.snapshot)  # the kick-off frame: states hold (hysteresis) from it on
    home = [k for k, r in enumerate(sight.robots) if r in sight.states_only]
    assert sight.states_only == frozenset(range(5)) and len(home) == 5
    rng = np.random.default_rng(5)
    own_seen = 0
    for _ in range(80):
        env.step({a: int(rng.integers(9)) for a in env.agents})
        full.step(sight.snapshot)
        assert np.array_equal(sight.states, full.states)
        assert not sight.blobs[home, g.SLOT_OWN].any()  # left empty for state-only robots
        away = [k for k in range(10) if k not in home]
        assert np.array_equal(sight.blobs[away], full.blobs[away])
        own_seen += int(full.blobs[home, g.SLOT_OWN, g.SEEN].sum())
    assert own_seen > 0  # the full sight did see their own goal


def test_render_shows_the_cameras_after_noise():
    env = make("state", render_mode="rgb_array")
    env.reset(seed=0)
    env.step({a: 8 for a in env.agents})
    views = [v for mode in env.modes for v in mode.views()]
    assert len(views) == 10 and views[1][1].shape == (72, 96, 3)
    frame = env.render()
    assert frame.ndim == 3 and frame.dtype == np.uint8
