"""The figures docs/teams.md gives a team author (so that nothing is left to guess), measured."""

from __future__ import annotations

import math

import numpy as np
import pytest

import robocup97
from robocup97 import Lineup
from robocup97.field import ATTACKER, GOALIE, WORLD, Side
from robocup97.vision import geometry as g
from robocup97.vision.noise import LinkNoise, NoiseProfile, register
from robocup97.vision.sight import Sight
from robocup97.world.snapshot import Snapshot

LINEUP = (GOALIE,) + (ATTACKER,) * 4


def _blob(observation, slot):
    return observation[slot * g.BLOB_SIZE : (slot + 1) * g.BLOB_SIZE]


def test_the_slot_names_the_doc_gives():
    assert (g.SLOT_BALL, g.SLOT_TARGET, g.SLOT_OWN, g.SLOT_ROBOTS, g.N_SLOTS) == (0, 1, 2, 3, 6)


def test_the_goalies_bearings_at_kickoff():
    blobs = Lineup("doc", LINEUP, ("blobs",) * 5)
    env = robocup97.parallel_env(home=blobs, away=blobs, info_mode="rich")
    observations, infos = env.reset(seed=0)
    for agent in ("home_0", "away_0"):
        o = observations[agent]
        target, own = _blob(o, g.SLOT_TARGET), _blob(o, g.SLOT_OWN)
        assert target[g.BEARING] == pytest.approx(math.pi / 2, abs=0.11)  # to its left: the field
        assert own[g.BEARING] == pytest.approx(-math.pi / 2, abs=0.11)
    assert _blob(observations["home_0"], g.SLOT_BALL)[g.SEEN] == 0.0  # its kicker stands in the way
    assert _blob(observations["away_0"], g.SLOT_BALL)[g.BEARING] == pytest.approx(math.pi / 2, abs=0.11)
    # The infos say which side kicks off, by side name: the home side in the first half.
    (kickoff,) = infos["away_0"]["events"]
    assert (kickoff.kind, kickoff.team) == ("kickoff", "home")


def _sees_ball(spec, distance: float, path: str) -> bool:
    sight = Sight((spec,), [0], WORLD, "clean", path)
    sight.reset(np.random.default_rng(0))
    robots = np.array([[-3.9, 0.0, 0.0, 0.0, 0.0, 0.0]])  # facing the far goal, the ball ahead
    ball = np.array([-3.9 + distance, 0.0, 0.0, 0.0])
    sight.step(
        Snapshot(0, 0.0, ball, robots, np.zeros(1, np.int64), (spec,), (Side.YELLOW, Side.BLUE), 0.0, WORLD)
    )
    return bool(sight.blobs[0, g.SLOT_BALL, g.SEEN] > 0.5)


@pytest.mark.parametrize("path", ["geometric", "pixels"])
def test_the_mirror_sees_the_ball_from_15_cm_to_57_m(path):
    assert not _sees_ball(GOALIE, 0.10, path) and _sees_ball(GOALIE, 0.15, path)
    assert _sees_ball(GOALIE, 5.7, path) and not _sees_ball(GOALIE, 5.8, path)
    assert _sees_ball(ATTACKER, 7.65, path)  # the wide lens: all the field ahead


def _spoilt(kind: str):
    """An env whose remote robots get every frame spoilt one way (after the first, clean)."""
    mix = {"black_and_white": 0.0, "snow": 0.0, "repeat": 0.0} | {kind: 1.0}
    name = register(NoiseProfile(f"doc-{kind}", LinkNoise(p_bad=1.0, p_good=1e-9, **mix)))
    blobs = Lineup("doc", LINEUP, ("blobs",) * 5)
    return robocup97.parallel_env(home=blobs, away=blobs, noise=name, info_mode="rich")


def test_a_black_and_white_frame_loses_the_ball_and_goals_and_keeps_the_robots():
    env = _spoilt("black_and_white")
    env.reset(seed=1)
    observations, _, _, _, infos = env.step({a: 4 for a in env.agents})
    o = observations["away_0"]  # the mirror: every slot would be in view on a clean frame
    assert infos["away_0"]["frame_noise"] == "black_and_white"
    for slot in (g.SLOT_BALL, g.SLOT_TARGET, g.SLOT_OWN):
        assert not _blob(o, slot).any()
    assert _blob(o, g.SLOT_ROBOTS)[g.SEEN] == 1.0


def test_a_repeated_frame_is_the_last_observation_again_and_snow_thins_the_blobs():
    env = _spoilt("repeat")
    first, _ = env.reset(seed=1)
    observations, _, _, _, infos = env.step({a: 8 for a in env.agents})  # everybody drives
    assert infos["away_1"]["frame_noise"] == "repeat"
    assert np.array_equal(observations["away_1"], first["away_1"])
    clean = robocup97.parallel_env(
        home=Lineup("doc", LINEUP, ("blobs",) * 5), away=Lineup("d", LINEUP, ("blobs",) * 5)
    )
    snow = _spoilt("snow")
    a, _ = clean.reset(seed=1)
    b, _ = snow.reset(seed=1)
    a = clean.step({x: 4 for x in clean.agents})[0]["away_0"]
    b = snow.step({x: 4 for x in snow.agents})[0]["away_0"]
    area = g.AREA
    assert _blob(b, g.SLOT_TARGET)[area] < _blob(a, g.SLOT_TARGET)[area]
