"""PPO through the project's envs: both of the baselines table's PPO rows train, bit for bit
from their seed (the rows need the rl extra)."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")
pytest.importorskip("supersuit")

from robocup97.rl.ppo import PYMUNK_HOLD, train_ppo_pymunk


def test_ppo_in_the_pymunk_env_trains_from_its_seed_bit_for_bit():
    # SuperSuit's concatenated envs cannot be seeded a second time (no `seed`): a learner
    # seeded the way SB3 seeds, but for the env, must still repeat itself exactly.
    first, again = train_ppo_pymunk(1, 256), train_ppo_pymunk(1, 256)
    assert np.array_equal(first.table.values, again.table.values)
    assert not np.array_equal(first.table.values, train_ppo_pymunk(2, 256).table.values)
    rows = first.table.values
    assert rows.shape == (360, 9) and np.allclose(rows.sum(axis=1), 1.0)  # action probabilities
    assert first.table.meta["env"] == "pymunk shoot"
    assert first.env_steps == first.decisions * PYMUNK_HOLD
