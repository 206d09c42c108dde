"""The evaluation runners share one episode loop: run_outcomes agrees with run_episodes,
keeps starts apart from the policy's draws, and records first settled shots and paths."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from robocup97.learning.lem import S1, S2
from robocup97.learning.policy import load_table
from robocup97.learning.trainer import (
    DEFAULT_SETTINGS,
    GREEDY,
    PATH_COLUMNS,
    RANDOM,
    SHOOTING_SPACE,
    TARGET_SIGN,
    run_episodes,
    run_outcomes,
    train_shooting,
)
from robocup97.learning.trainworld import shot_decided, train_params
from robocup97.train import SHIPPED_DIR

P = train_params()
HOLD, STEPS = DEFAULT_SETTINGS.max_hold_steps, DEFAULT_SETTINGS.episode_steps
NO_PATH = np.zeros((0, PATH_COLUMNS))


@pytest.fixture(scope="module")
def shipped() -> np.ndarray:
    return load_table(Path(SHIPPED_DIR) / "trackies_shoot.npz", state_space=SHOOTING_SPACE).values


@pytest.fixture(scope="module")
def tiny() -> np.ndarray:
    return train_shooting(200_000, 3, "lem").table.values


def _outcomes(q, code, n, start_rng, rng, policy=GREEDY, record=-1, path=NO_PATH):
    return run_outcomes(q, P, start_rng, rng, code, n, policy, HOLD, STEPS, record, path)


@pytest.mark.parametrize("policy", [GREEDY, RANDOM])
def test_run_outcomes_with_one_generator_is_run_episodes(shipped, policy):
    scored, steps = run_episodes(shipped, P, np.random.default_rng(5), S2, 60, policy, HOLD, STEPS)
    rng = np.random.default_rng(5)
    got = _outcomes(shipped, S2, 60, rng, rng, policy)
    np.testing.assert_array_equal(got[0], scored)
    np.testing.assert_array_equal(got[1], steps)
    if policy == GREEDY:
        assert scored.sum() > 0  # the comparison covers goals, not only time-outs


def test_separate_generators_give_every_table_the_same_starts(shipped, tiny):
    def starts(q, shared):
        start_rng = np.random.default_rng(9)
        rng = start_rng if shared else np.random.default_rng(10)
        return _outcomes(q, S1, 40, start_rng, rng)[4]

    np.testing.assert_array_equal(starts(shipped, False), starts(tiny, False))
    # One shared stream: the tables' tie-breaks shift the later starts.
    assert not np.array_equal(starts(shipped, True), starts(tiny, True))


def test_first_shot_is_the_first_settled_frame_and_nan_exactly_without_one(shipped):
    _, steps, shot_step, shot_distance, _ = _outcomes(
        shipped, S2, 120, np.random.default_rng(1), np.random.default_rng(2)
    )
    settled = shot_step >= 0
    np.testing.assert_array_equal(np.isnan(shot_distance), ~settled)
    assert settled.sum() > 0
    assert np.all(shot_step[settled] <= steps[settled])
    assert np.all(shot_distance[settled] > 0.0)
    # Replay one settled episode with its path: the shot is the first frame shot_decided holds.
    e = int(np.flatnonzero(settled)[0])
    path = np.zeros((STEPS + 1, PATH_COLUMNS))
    again = _outcomes(
        shipped, S2, e + 1, np.random.default_rng(1), np.random.default_rng(2), record=e, path=path
    )
    assert again[1][e] == steps[e] and again[2][e] == shot_step[e]
    decided = [shot_decided(row[:6].copy(), row[6:].copy(), TARGET_SIGN, P) for row in path[1 : steps[e]]]
    assert decided.index(True) + 1 == shot_step[e]
    ball = path[shot_step[e], 6:8]
    assert math.isclose(shot_distance[e], math.hypot(ball[0] - TARGET_SIGN * P.half_length, ball[1]))


def test_the_recorded_path_starts_at_the_start_and_is_the_episode_played(shipped):
    path = np.zeros((STEPS + 1, PATH_COLUMNS))
    scored, steps, _, _, starts = _outcomes(
        shipped, S1, 8, np.random.default_rng(4), np.random.default_rng(6), record=7, path=path
    )
    np.testing.assert_array_equal(path[0], starts[7])
    moved = np.any(path[1:] != 0.0, axis=1)
    assert moved[: steps[7]].all() and not moved[steps[7] :].any()
    if scored[7]:
        assert path[steps[7], 6] > P.half_length  # the ball's centre is in the goal mouth


def test_snapshots_do_not_change_the_run_and_start_from_the_given_values(tiny):
    run = train_shooting(200_000, 3, "lem", snapshot_every=100_000)
    # Ending chunks at the snapshots changes nothing: the same table as the plain run.
    assert np.array_equal(run.table.values, tiny)
    assert [step for step, _ in run.snapshots] == [0, 100_000, 200_000]
    assert not run.snapshots[0][1].any() and np.array_equal(run.snapshots[-1][1], tiny)
    assert "initial" not in run.table.meta  # the shipped tables' metadata is unchanged
    start = np.full_like(tiny, 0.5)
    given = train_shooting(50_000, 3, "lem", initial=start, snapshot_every=50_000)
    assert np.array_equal(given.snapshots[0][1], start) and (start == 0.5).all()  # copied, not changed
    assert given.table.meta["initial"] == "given"


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"snapshot_every": 70_000}, "snapshot_every must be a multiple of 50000"),
        ({"snapshot_every": 0}, "snapshot_every must be a multiple"),
        ({"initial": np.zeros((10, 9))}, "initial values must be finite, of shape (360, 9)"),
        ({"initial": np.full((360, 9), np.nan)}, "initial values must be finite"),
    ],
)
def test_bad_snapshots_and_initial_values_are_refused(options, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        train_shooting(50_000, 1, "lem", **options)
