"""The tables shipped beside the Trackies team load, validate and drive the controllers."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from robocup97.learning.coordination import SHOOT_AVOID_SPACE, SHOOT_AVOID_STATES
from robocup97.learning.policy import HeldPrimitiveController, ShootAvoidController, load_table
from robocup97.learning.trainer import SHOOTING_SPACE
from robocup97.train import (
    SHIPPED_CANDIDATES,
    SHIPPED_DIR,
    SHIPPED_SEED,
    SHIPPED_SHOOT_AVOID_STEPS,
    SHIPPED_SHOOT_STEPS,
)

DATA = Path(SHIPPED_DIR)


def test_shipped_shooting_table_is_the_documented_run():
    table = load_table(DATA / "trackies_shoot.npz", state_space=SHOOTING_SPACE, n_states=360)
    # The best of the candidates in the validation matches, then on the validation starts.
    selection = table.meta["selection"]
    candidates = {int(s) for s in selection["candidates"]}
    assert candidates == set(range(SHIPPED_SEED, SHIPPED_SEED + SHIPPED_CANDIDATES))
    goals = {int(s): g for s, g in selection["match_goals"].items()}
    assert goals[table.meta["seed"]] == max(goals.values())
    assert table.meta["steps"] == SHIPPED_SHOOT_STEPS
    assert table.meta["schedule"] == "lem" and table.meta["gamma"] == 0.8
    assert table.values.max() > 0.0  # it has learnt something
    robot = HeldPrimitiveController(table)
    assert all(0 <= robot.act(s) < 9 for s in range(360))


def test_shipped_shoot_and_avoid_table_is_the_documented_run():
    table = load_table(
        DATA / "trackies_avoid.npz", state_space=SHOOT_AVOID_SPACE, n_states=SHOOT_AVOID_STATES
    )
    assert table.meta["seed"] == SHIPPED_SEED
    assert table.meta["steps"] == SHIPPED_SHOOT_AVOID_STEPS
    assert table.meta["occluded_substates_found"] > 0
    robot = ShootAvoidController(table)
    assert 0 <= robot.act(np.array([166, 5, 16, 4, 0])) < 9
    subtask = load_table(DATA / "trackies_avoid_subtask.npz", state_space="avoid", n_states=12)
    assert subtask.values.max() <= 0.0  # only penalties in the avoiding subtask
