"""The plus task's vectorised env (PPO's training ground): held decisions, episode limits and
start sets, its observations, determinism and refusals."""

from __future__ import annotations

import numpy as np
import pytest

from robocup97.learning.plus import PlusSettings
from robocup97.learning.plus.senses import BALL_SEEN_STATES, PLUS_STATES
from robocup97.learning.plus.vector import ALL_OBSERVATIONS, OBSERVATION_SPACE, PlusVector, observations
from robocup97.world.drive import PWS_STOP
from tests.rl.vector_contract import (
    check_bad_actions_and_sizes_are_named,
    check_standing_still_holds_to_the_limit_and_times_out,
    check_the_same_seed_gives_the_same_episodes,
)

S1_ONLY = PlusSettings(start_weights=(0.0, 1.0, 0.0, 0.0), max_hold_steps=30, set_steps=120)


def test_a_robot_standing_still_before_a_ball_holds_each_decision_to_the_limit_and_times_out():
    # An S1 start has the ball in view and at rest: standing still, the plus state never
    # changes, so each decision lasts max_hold steps and an episode set_steps / max_hold decisions.
    # (Seed 2: no start has the ball touching the robot, which would nudge it as it stops.)
    first = check_standing_still_holds_to_the_limit_and_times_out(PlusVector(3, S1_ONLY), seed=2)
    assert (first[:, 0] < 2 * BALL_SEEN_STATES).all()  # a seen ball


def test_an_episode_from_anywhere_lasts_its_own_limit():
    settings = PlusSettings(start_weights=(1.0, 0.0, 0.0, 0.0), max_hold_steps=50, anywhere_steps=200)
    vector = PlusVector(2, settings)
    vector.reset(seed=4)
    clock, ends = 0, []
    while not ends:
        _, _, terminated, truncated, _ = vector.step(np.full(2, PWS_STOP))
        clock += int(vector.last_held[0])
        if terminated[0] or truncated[0]:
            ends.append(clock)
    # Standing still nobody scores: world 0 runs out of time at exactly 200 steps.
    assert ends == [200]


def test_observations_split_a_plus_state_into_ball_situation_and_goal_substate():
    np.testing.assert_array_equal(
        observations(np.array([0, 31, PLUS_STATES - 1])), [[0, 0], [1, 1], [35, 29]]
    )
    assert ALL_OBSERVATIONS.shape == (PLUS_STATES, 2)
    assert all(OBSERVATION_SPACE.contains(o) for o in ALL_OBSERVATIONS)


def test_the_same_seed_gives_the_same_episodes():
    check_the_same_seed_gives_the_same_episodes(PlusVector)


def test_bad_actions_and_settings_are_named():
    check_bad_actions_and_sizes_are_named(PlusVector)
    with pytest.raises(ValueError, match="start_weights"):
        PlusSettings(start_weights=(0.0, 0.0, 0.0, 0.0))
