"""What every vectorised training-world env promises (``rl.vector.ShootVector``'s interface,
which ``learning.plus.vector.PlusVector`` follows), checked for a given class."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest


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
