"""A match task's seed and its record."""

from __future__ import annotations

import numpy as np

from robocup97.tournament import match_seed


def test_match_seeds_come_from_seedsequence_keyed_by_fixture_and_replay():
    expected = np.random.SeedSequence(5, spawn_key=(3, 2)).generate_state(1, dtype=np.uint64)[0] >> np.uint64(
        1
    )
    assert match_seed(5, 3, 2) == int(expected)
    seeds = {match_seed(5, f, r) for f in range(5) for r in range(20)}
    assert len(seeds) == 100 and all(0 <= s < 2**63 for s in seeds)
