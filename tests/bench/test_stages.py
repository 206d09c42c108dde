"""The stage benchmark times every stage of a real match and replays that match's own motion."""

from __future__ import annotations

import numpy as np

from robocup97.bench import stages
from robocup97.field import STEP_SECONDS
from robocup97.world.physics import Physics


def test_a_timed_match_charges_every_stage_and_leaves_the_classes_as_they_were():
    original = Physics.__dict__["step"]
    totals, motion = stages.fixture_stages("usc_dreamteam", 1.0, seed=3)
    assert Physics.__dict__["step"] is original  # the counters are gone again
    assert set(totals) == {stage for stage, *_ in stages.TIMED} | {"loop"}
    assert all(ns > 0 for ns in totals.values()), totals
    steps = round(1.0 / STEP_SECONDS)
    assert isinstance(motion[0], Physics) and len(motion) == 1 + steps


def test_the_bare_replay_moves_the_bodies_as_the_match_did():
    _, motion = stages.fixture_stages("rmit_raiders", 1.0, seed=5)
    recorded = motion[0]
    bare = Physics(recorded.specs, recorded.world)
    assert stages.bare_replay(motion, bare) > 0.0
    bare.read()
    np.testing.assert_array_equal(bare.robots, recorded.robots)
    np.testing.assert_array_equal(bare.ball, recorded.ball)
