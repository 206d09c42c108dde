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
    # The only reward is 1 for a goal and gamma < 1, so every value lies in [0, 1]; a table
    # that has learnt anything has values above 0 where it scored.
    assert table.values.min() >= 0.0 and 0.2 < table.values.max() <= 1.0
    # With the ball at the plate and the goal centred ahead, near (large) or medium and facing
    # it, a learnt shooter pushes straight on (PWS 8 = both motors forward).
    from robocup97.vision.states import describe_state

    ahead = [
        s
        for s in range(360)
        if describe_state(s).startswith(
            ("ball centre large, goal centre large", "ball centre large, goal centre medium frontal")
        )
    ]
    assert len(ahead) == 4 and all(int(np.argmax(table.values[s])) == 8 for s in ahead)
    # The controller drives the table's best primitive in every state with one best primitive.
    robot = HeldPrimitiveController(table)
    unique = [s for s in range(360) if np.sum(table.values[s] == table.values[s].max()) == 1]
    assert len(unique) > 150
    assert [robot.act(s) for s in unique] == [int(np.argmax(table.values[s])) for s in unique]


def test_shipped_shoot_and_avoid_table_is_the_documented_run():
    table = load_table(
        DATA / "trackies_avoid.npz", state_space=SHOOT_AVOID_SPACE, n_states=SHOOT_AVOID_STATES
    )
    assert table.meta["seed"] == SHIPPED_SEED
    assert table.meta["steps"] == SHIPPED_SHOOT_AVOID_STEPS
    assert table.meta["occluded_substates_found"] > 0
    # The controller drives the combined table's best primitive for the frame's combined state.
    robot = ShootAvoidController(table)
    frame = np.array([166, 5, 16, 4, 0])  # ball at the plate, goal ahead, an opponent in view
    state = ShootAvoidController(table).combined_state(frame)
    assert np.sum(table.values[state] == table.values[state].max()) == 1
    assert robot.act(frame) == int(np.argmax(table.values[state]))
    # The avoiding subtask pays only penalties (a collision), so its values lie in [-1, 0]
    # and, learnt, are below 0 somewhere.
    subtask = load_table(DATA / "trackies_avoid_subtask.npz", state_space="avoid", n_states=12)
    assert subtask.values.max() <= 0.0 and -1.0 <= subtask.values.min() < 0.0
