"""The world benchmark's truth step by stage: every stage of the env's step is charged."""

from __future__ import annotations

from robocup97.bench import world
from robocup97.env import RoboCup97Env
from robocup97.world.physics import Physics


def test_a_truth_step_by_stage_charges_the_envs_own_stages_and_records_no_motion():
    original = Physics.__dict__["step"], RoboCup97Env.__dict__["_observe"]
    staged = world.truth_stages(30, seed=2)
    assert (Physics.__dict__["step"], RoboCup97Env.__dict__["_observe"]) == original
    # A truth env has no cameras and no teams: only the env's own stages hold time.
    assert set(staged) == {"observations", "physics", "actions", "snapshot", "referee", "loop"}
    assert all(us > 0 for us in staged.values()), staged
