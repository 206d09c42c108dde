"""trackies_plus's learner: its states from hand-built blobs, its held decisions, bit-for-bit PPO
training, its files, and a model learnt in the training world scoring in the full pymunk env."""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest

from robocup97 import Lineup, MatchRules, parallel_env
from robocup97.field import ATTACKER
from robocup97.learning.lem import S2
from robocup97.learning.plus import (
    DEFAULT_PLUS,
    SHIPPED_DECISIONS,
    SHIPPED_SEED,
    PlusModel,
    load_plus,
    play_plus,
    train_plus,
)
from robocup97.learning.plus.learner import CONTROL_SIZE, choose, decide, reset_control
from robocup97.learning.plus.senses import (
    BALL_PLUS,
    PLUS_STATES,
    SINCE_BINS,
    fresh_memory,
    pixel_blobs,
    plus_state,
    world_blobs,
)
from robocup97.learning.qtable import TableError
from robocup97.learning.trainer import start_episode
from robocup97.learning.trainworld import train_params
from robocup97.vision import geometry as g
from robocup97.world.drive import PWS_STOP
from tests.learning.test_transfer import EPISODE_STEPS, N_STARTS, _parking

MODEL = pytest.importorskip("robocup97_teams.trackies_plus").MODEL
#: Training is PPO (Stable-Baselines3 and torch): the ``rl`` extra, not the ``test`` one.
needs_rl = pytest.mark.skipif(
    importlib.util.find_spec("stable_baselines3") is None,
    reason='trains with PPO: needs the rl extra (pip install -e ".[rl]")',
)
GOAL_UNSEEN = 27
#: Ball substates of the paper: centre large = 1 * 3 + 2, left small = 0 * 3 + 0.
CENTRE_LARGE, LEFT_SMALL = 5, 0


def _frame(span: float | None, bearing: float = 0.0) -> np.ndarray:
    """Blobs of a frame with only the ball in view (``span`` pixels high), or nothing (None)."""
    blobs = np.zeros((g.N_SLOTS, g.BLOB_SIZE))
    if span is not None:
        blobs[g.SLOT_BALL, g.SEEN] = 1.0
        blobs[g.SLOT_BALL, g.BEARING] = bearing
        blobs[g.SLOT_BALL, g.SPAN] = span
    return blobs


def _states(frames) -> list[int]:
    memory, out = fresh_memory(), np.zeros(5, dtype=np.int64)
    return [int(plus_state(f, memory, out)) for f in frames]


def test_the_state_space_is_36_ball_situations_by_30_goal_substates():
    # 9 seen x {steady, receding} + {unseen, lost left, lost right} x 3 ages x {was large, not}.
    assert BALL_PLUS == 9 * 2 + 3 * 3 * 2 == 36
    assert PLUS_STATES == 36 * 30


def test_a_ball_shrinking_by_two_pixels_over_three_frames_is_receding():
    # A 50-pixel ball straight ahead is "centre, large" (50 / 40.3 px per rad > 0.6 rad).
    steady = (CENTRE_LARGE * 2) * 30 + GOAL_UNSEEN
    receding = (CENTRE_LARGE * 2 + 1) * 30 + GOAL_UNSEEN
    assert _states([_frame(50)] * 4) == [steady] * 4
    # One pixel of change over three frames is quantisation, two is a ball rolling off.
    assert _states([_frame(50)] * 3 + [_frame(49)]) == [steady] * 4
    assert _states([_frame(50)] * 3 + [_frame(48)]) == [steady] * 3 + [receding]
    # Growing (coming closer) is not receding.
    assert _states([_frame(44), _frame(46), _frame(48), _frame(50)]) == [steady] * 4


def test_an_unseen_ball_remembers_how_long_ago_and_whether_it_was_at_the_plate():
    def unseen(kind: int, age: int, was_large: int) -> int:
        return (18 + (kind * 3 + age) * 2 + was_large) * 30 + GOAL_UNSEEN

    short, long = SINCE_BINS
    states = _states([_frame(50)] + [_frame(None)] * long)
    # Frames since seen: 1 .. long; under 15 the first age, under 60 the second, then the third.
    assert states[1] == states[short - 1] == unseen(0, 0, 1)
    assert states[short] == states[long - 1] == unseen(0, 1, 1)
    assert states[long] == unseen(0, 2, 1)
    # A small ball lost to the left is "lost into left" (kind 1), not last seen large.
    states = _states([_frame(6, bearing=0.6), _frame(None)])
    assert states[0] == (LEFT_SMALL * 2) * 30 + GOAL_UNSEEN
    assert states[1] == unseen(1, 0, 0)
    # Never seen: unseen for a long time, not large.
    assert _states([_frame(None)])[0] == unseen(0, 2, 0)


def test_the_held_choice_keeps_a_primitive_until_the_state_changes_or_it_times_out():
    policy = np.full((3, 9), 0.05)
    policy[0, 7], policy[1, 3] = 0.6, 0.6
    control, rng = np.zeros(CONTROL_SIZE, dtype=np.int64), np.random.default_rng(0)
    reset_control(control)
    assert choose(policy, 0, control, 5, False, rng) == (7, True)
    assert [choose(policy, 0, control, 5, False, rng) for _ in range(4)] == [(7, False)] * 4
    # Held 5 steps in state 0: decided afresh (the most likely primitive again).
    assert choose(policy, 0, control, 5, False, rng) == (7, True)
    # A new state is a new decision at once.
    assert choose(policy, 1, control, 5, False, rng) == (3, True)
    assert choose(policy, 1, control, 5, False, rng) == (3, False)


def test_a_sampled_decision_follows_the_probabilities_and_argmax_breaks_ties_at_random():
    rng = np.random.default_rng(1)
    row = np.zeros(9)
    row[2], row[5] = 0.25, 0.75
    draws = np.array([decide(row, True, rng) for _ in range(4000)])
    assert set(draws.tolist()) == {2, 5}
    # Binomial(4000, 0.25): sd 27.4, so 1000 +- 110 is over four sd wide.
    assert abs((draws == 2).sum() - 1000) < 110
    assert {decide(row, False, rng) for _ in range(50)} == {5}
    tie = np.zeros(9)
    tie[1] = tie[8] = 0.5
    assert {decide(tie, False, rng) for _ in range(50)} == {1, 8}


GOLDEN_SHORT = "752cf2a1920c0825"
#: Where GOLDEN_SHORT was taken: torch's float kernels differ with its version and with the
#: CPU's vector instructions, so another pair may round PPO's updates differently.
GOLDEN_ON = ("2.13.0+cpu", "AVX2")


def _short_run(seed: int):
    return train_plus(seed, decisions=4_096)


@needs_rl
def test_training_is_bit_for_bit_from_its_seed():
    first, again = _short_run(5), _short_run(5)
    assert first.digest() == again.digest()
    assert np.array_equal(first.values, again.values)
    assert _short_run(6).digest() != first.digest()
    assert first.meta["decisions"] == 4_096 and first.meta["learner"].startswith("PPO")
    with pytest.raises(ValueError, match="decisions"):
        train_plus(1, decisions=0)


@needs_rl
def test_a_short_training_run_is_the_golden_one():
    import torch

    here = (torch.__version__, torch.backends.cpu.get_cpu_capability())
    if here != GOLDEN_ON:
        pytest.skip(f"the golden hash was taken with torch/CPU {GOLDEN_ON}, this is {here}")
    # The short version of `python -m robocup97.train plus --ship`: a changed state, world,
    # PPO setting or draw changes this hash.
    assert _short_run(5).digest()[:16] == GOLDEN_SHORT


def test_models_round_trip_and_bad_files_are_refused_with_the_reason(tmp_path):
    model = load_plus(MODEL)
    loaded = load_plus(model.save(tmp_path / "m.npz"))
    assert np.array_equal(loaded.values, model.values) and loaded.settings == DEFAULT_PLUS
    assert loaded.digest() == model.digest()
    with pytest.raises(TableError, match="no such"):
        load_plus(tmp_path / "missing.npz")
    paper = MODEL.parent / "trackies_shoot.npz"
    with pytest.raises(TableError, match="state space 'shooting', expected 'plus'"):
        load_plus(paper)
    with pytest.raises(TableError, match="values"):
        PlusModel(np.zeros((360, 9)))
    with pytest.raises(TableError, match="action probabilities"):
        PlusModel(np.zeros_like(model.values))


def test_the_shipped_model_is_the_documented_seed_and_budget():
    model = load_plus(MODEL)
    # PPO learns in whole rollouts of 16 worlds x 128 decisions.
    assert model.meta["seed"] == SHIPPED_SEED and 0 <= model.meta["decisions"] - SHIPPED_DECISIONS < 2_048
    assert model.settings == DEFAULT_PLUS


def test_the_team_reads_its_blobs_observation_as_the_training_world_makes_them():
    env = parallel_env(home=Lineup("h", (ATTACKER,) * 5, ("blobs",) * 5), noise="clean")
    env.reset(seed=3)
    env.physics.place_robot(0, 1.0, 0.4, 0.3)
    env.physics.place_ball(1.8, 0.6)
    env.physics.read()
    obs, *_ = env.step({agent: PWS_STOP for agent in env.agents})
    snap = env.snapshot()
    env.close()
    assert snap.attacks[0].sign == 1
    robot = np.array([*snap.robots[0, :3], 0.0, 0.0, 0.0])
    ball = np.array([*snap.ball[:2], 0.0, 0.0])
    made = np.zeros((1, g.N_SLOTS, g.BLOB_SIZE))
    world_blobs(robot, ball, 1.0, made)
    seen = pixel_blobs(obs["home_0"])
    # The ball: the same blob (float32 observation rounding aside); the attacked goal the
    # same bearing and height (the env's keeper in its mouth hides part of it, which the
    # training world, with no keeper, does not show).
    np.testing.assert_allclose(seen[g.SLOT_BALL], made[0, g.SLOT_BALL], atol=1e-3)
    fields = [g.SEEN, g.BEARING, g.SPAN]
    np.testing.assert_allclose(seen[g.SLOT_TARGET, fields], made[0, g.SLOT_TARGET, fields], atol=1e-3)
    with pytest.raises(ValueError, match="78 values"):
        pixel_blobs(np.zeros(5))


def _scoring_starts(model: PlusModel, code: int, n: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Starts of set ``code`` (attacking half) from which the model scores in the training world."""
    p, starts = train_params(), []
    robot, ball, memory = np.zeros(6), np.zeros(4), np.zeros(2, dtype=np.int64)
    for k in range(2000):
        start_episode(robot, ball, memory, code, p, np.random.default_rng(k))
        if ball[0] < 0.5 or robot[0] < 0.5:
            continue  # keep the play away from the parked robots
        # play_loop draws its one start from a generator seeded alike: the same placement.
        scored, _ = play_plus(model, code, 1, 0, episode_steps=EPISODE_STEPS, start_seed=k)
        if scored[0]:
            starts.append((robot.copy(), ball.copy()))
        if len(starts) == n:
            break
    return starts


def _goals_in_env(model: PlusModel, starts, seed: int) -> int:
    from robocup97_teams.trackies_plus import PlusAttacker

    home = Lineup("learners", (ATTACKER,) * 5, ("blobs",) + ("truth",) * 4)
    away = Lineup("bystanders", (ATTACKER,) * 5, ("truth",) * 5)
    env = parallel_env(home=home, away=away, rules=MatchRules(), noise="clean")
    goals = 0
    for k, (robot, ball) in enumerate(starts):
        env.reset(seed=seed + k)
        for i, (x, y, h) in enumerate(_parking()):
            env.physics.place_robot(1 + i, x, y, h)
        env.physics.place_robot(0, float(robot[0]), float(robot[1]), float(robot[2]))
        env.physics.place_ball(float(ball[0]), float(ball[1]))
        env.physics.read()
        attacker = PlusAttacker(model)
        attacker.rng = np.random.default_rng(k)
        actions = {agent: PWS_STOP for agent in env.agents}
        obs, *_ = env.step(actions)  # one frame so the camera sees the new placement
        for _ in range(EPISODE_STEPS):
            actions["home_0"] = attacker.act(obs["home_0"], {})
            obs, rewards, *_ = env.step(actions)
            if rewards["home_0"] != 0:
                goals += rewards["home_0"] > 0
                break
    env.close()
    return goals


def test_a_model_learnt_in_the_training_world_scores_in_the_full_env():
    model = load_plus(MODEL)  # learnt in the numba training world only
    starts = _scoring_starts(model, S2, N_STARTS)
    assert len(starts) == N_STARTS
    goals = _goals_in_env(model, starts, seed=5)
    # The same starts with a uniform model: every decision a random primitive.
    uniform = np.full_like(model.values, 1.0 / model.values.shape[1])
    untrained = _goals_in_env(PlusModel(uniform, model.meta), starts, seed=5)
    print(f"plus: {goals}/{N_STARTS}, untrained: {untrained}/{N_STARTS}")
    assert goals >= N_STARTS // 2
    assert goals > untrained


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["plus", "--ship", "--seed", "3"], "--ship trains the shipped seed"),
        (["plus", "--out", "model.txt"], "must name a writable .npz file"),
        (["plus", "--runs", "0"], "--runs must be >= 1"),
    ],
)
def test_the_plus_command_refuses_bad_options_before_training(argv, message, capsys, tmp_path, monkeypatch):
    from robocup97.train import main

    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    assert message in capsys.readouterr().err
