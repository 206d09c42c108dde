"""What every vectorised training-world env promises (``rl.vector.ShootVector``'s interface,
which ``learning.plus.vector.PlusVector`` follows), checked for a given class."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from robocup97.world.drive import PWS_STOP


def check_the_same_seed_gives_the_same_episodes(make: Callable[[int], object]) -> None:
    runs = []
    for _ in range(2):
        vector = make(4)
        trace = [vector.reset(seed=11)]
        for k in range(30):
            trace.append(vector.step(np.arange(4) + k % 5)[0])
        runs.append(np.stack(trace))
    np.testing.assert_array_equal(runs[0], runs[1])
    assert not np.array_equal(make(4).reset(seed=12), runs[0][0])


def check_standing_still_holds_to_the_limit_and_times_out(
    vector, seed: int, decisions: int = 4
) -> np.ndarray:
    """Three robots standing still in a world whose state never changes: each decision lasts
    30 world steps (max_hold), an episode ``decisions`` of them, then the next starts
    elsewhere. ``vector`` has 3 worlds, max_hold 30 and episodes of 30 * ``decisions``
    steps. Returns the first observations."""
    first = vector.reset(seed=seed)
    for decision in range(1, decisions + 1):
        obs, rewards, terminated, truncated, final = vector.step(np.full(3, PWS_STOP))
        assert (vector.last_held == 30).all()
        assert not terminated.any() and not rewards.any()
        assert truncated.all() == (decision == decisions)
    assert vector.world_steps == 3 * 30 * decisions
    np.testing.assert_array_equal(final, first)  # it ended where it started
    assert not np.array_equal(obs, first)  # and the next episode starts elsewhere
    return first


def check_bad_actions_and_sizes_are_named(make: Callable[[int], object]) -> None:
    vector = make(2)
    with pytest.raises(RuntimeError, match="reset"):
        vector.step([0, 0])
    vector.reset(seed=0)
    with pytest.raises(ValueError, match="2 primitive ids"):
        vector.step([0, 0, 0])
    with pytest.raises(ValueError, match=r"\[0, 9\)"):
        vector.step([0, 9])
    with pytest.raises(ValueError, match="n_envs"):
        make(0)
