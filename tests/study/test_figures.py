"""The fidelity report's figures: the score grid each panel draws."""

from __future__ import annotations

import pandas as pd
import pytest

from robocup97.study import figures


def test_the_score_grid_sums_to_one_and_caps_big_scores():
    # Fixture 0's three matches: 0-0, 7-1 (drawn in the last row, MAX_GOALS+), 1-1.
    m = pd.DataFrame({"fixture": [0, 0, 0, 1], "home_goals": [0, 7, 1, 0], "away_goals": [0, 1, 1, 0]})
    grid = figures.score_grid(m, 0)
    assert grid.sum() == pytest.approx(1.0) and grid[figures.MAX_GOALS, 1] == pytest.approx(1 / 3)
    assert grid[0, 0] == pytest.approx(1 / 3) and grid[1, 1] == pytest.approx(1 / 3)
