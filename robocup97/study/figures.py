"""The fidelity report's figures: one per Table 1 fixture, the simulated score distribution
of each run (before and after the calibration) with the 1997 score outlined."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

#: Figures' score grid: 0 .. MAX_GOALS goals a side (more are drawn in the last row/column).
MAX_GOALS = 5


def score_grid(matches: pd.DataFrame, fixture: int) -> np.ndarray:
    """P(home goals, away goals) of a fixture on a (MAX_GOALS + 1)^2 grid (more goals in the last cell)."""
    m = matches[matches["fixture"] == fixture]
    grid = np.zeros((MAX_GOALS + 1, MAX_GOALS + 1))
    for h, a in zip(
        m["home_goals"].clip(upper=MAX_GOALS), m["away_goals"].clip(upper=MAX_GOALS), strict=True
    ):
        grid[int(h), int(a)] += 1
    return grid / max(len(m), 1)


def draw_fixture(path: Path, title: str, score: tuple[int, int], grids: Mapping[str, np.ndarray]) -> Path:
    """One fixture's figure: a panel per run (``before``, ``after``) of its simulated score
    distribution (home goals down, away goals across), the 1997 score outlined."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    fig, axes = plt.subplots(1, len(grids), figsize=(3.2 * len(grids) + 0.6, 3.3), squeeze=False)
    top = max(float(g.max()) for g in grids.values()) or 1.0
    for ax, (name, grid) in zip(axes[0], grids.items(), strict=True):
        im = ax.imshow(grid, cmap="Blues", vmin=0.0, vmax=top, origin="upper")
        for (h, a), p in np.ndenumerate(grid):
            if p >= 0.005:
                ax.text(
                    a,
                    h,
                    f"{100 * p:.0f}",
                    ha="center",
                    va="center",
                    fontsize=7,
                    color="white" if p > 0.6 * top else "black",
                )
        h, a = min(score[0], MAX_GOALS), min(score[1], MAX_GOALS)
        ax.add_patch(Rectangle((a - 0.5, h - 0.5), 1, 1, fill=False, edgecolor="crimson", linewidth=2.5))
        labels = [str(k) for k in range(MAX_GOALS)] + [f"{MAX_GOALS}+"]
        ax.set_xticks(range(MAX_GOALS + 1), labels)
        ax.set_yticks(range(MAX_GOALS + 1), labels)
        ax.set_xlabel("opponent's goals")
        ax.set_ylabel("Trackies' goals")
        ax.set_title(f"{name}: P(1997 score) {100 * grid[h, a]:.0f} %", fontsize=9)
    fig.colorbar(im, ax=axes[0].tolist(), shrink=0.8, label="share of replays")
    fig.suptitle(f"{title} (1997: {score[0]}-{score[1]}, outlined)", fontsize=10)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def draw_figures(runs: Mapping[str, Any], folder: Path) -> list[Path]:
    """One figure per Table 1 fixture, a panel per run (``runs["after"]`` names the fixtures)."""
    after = runs["after"]
    paths = []
    for f in after.schedule.fixtures:
        if f.played_1997 is None:
            continue
        grids = {name: score_grid(r.matches, f.index) for name, r in runs.items()}
        m = after.matches[after.matches["fixture"] == f.index]
        opponent = str(m["away_name"].iloc[0]) if len(m) else f.away
        date = f"{f.date:%d %B} " if f.date else ""
        title = f"{date}{f.stage}: Trackies v {opponent}"
        score = (f.played_1997.home_goals, f.played_1997.away_goals)
        paths.append(draw_fixture(folder / f"fixture-{f.index}.png", title, score, grids))
    return paths
