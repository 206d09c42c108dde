"""The results figure: per fixture, the home team's W/D/L shares and the goals for and against
over the replays, beside the 1997 result (matplotlib)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from robocup97.tournament.views import RESULT_WORDS, TournamentResult, result_of_score


def plot(res: TournamentResult, path: str | Path | None = None) -> Any:
    """A figure of the replays beside 1997 (matplotlib): per fixture, the home team's W/D/L
    shares and the goals for and against (means with 95% intervals, the 1997 score marked).

    Returns the matplotlib figure; with ``path`` it is also saved there (PNG).
    """
    import matplotlib

    if path is not None:
        matplotlib.use("Agg")  # a file needs no screen
    import matplotlib.pyplot as plt

    s = res.summary()
    labels = [
        f"{d}, {st}\n{t} v {o}" if d else f"{st}\n{t} v {o}"
        for d, st, t, o in zip(s["date"], s["stage"], s["team"], s["opponent"], strict=True)
    ]
    y = np.arange(len(s))[::-1]
    fig, (ax_res, ax_goals) = plt.subplots(1, 2, figsize=(11, 1.1 * len(s) + 1.6), sharey=True)
    left = np.zeros(len(s))
    for column, colour, word in (
        ("win %", "#2e8b57", "win"),
        ("draw %", "#b0b0b0", "draw"),
        ("loss %", "#c0392b", "loss"),
    ):
        ax_res.barh(y, s[column], left=left, color=colour, label=word, height=0.6)
        left += s[column].to_numpy()
    for yk, score_1997 in zip(y, s["1997"], strict=True):
        if score_1997:
            word = RESULT_WORDS[result_of_score(score_1997)]
            ax_res.text(101, yk, f"1997: {score_1997} {word}", va="center", fontsize=9)
    ax_res.set_xlim(0, 135)
    ax_res.set_xlabel(f"share of {int(s['replays'].max())} replays (%), home team's result")
    ax_res.set_yticks(y, labels)
    ax_res.legend(loc="lower right", fontsize=8, ncols=3)
    for offset, (mean, lo, hi, colour, word) in zip(
        (0.12, -0.12),
        (
            ("goals for", "gf lo95", "gf hi95", "#1f77b4", "goals for"),
            ("goals against", "ga lo95", "ga hi95", "#ff7f0e", "goals against"),
        ),
        strict=True,
    ):
        err = np.vstack([s[mean] - s[lo], s[hi] - s[mean]]).clip(min=0)
        ax_goals.errorbar(
            s[mean], y + offset, xerr=np.nan_to_num(err), fmt="o", color=colour, label=f"{word} (95%)"
        )
    for yk, f in zip(y, res.schedule.fixtures, strict=True):
        if f.played_1997:
            ax_goals.plot([f.played_1997.home_goals], [yk + 0.12], marker="x", color="#1f77b4", ms=9)
            ax_goals.plot([f.played_1997.away_goals], [yk - 0.12], marker="x", color="#ff7f0e", ms=9)
    ax_goals.plot([], [], "kx", label="1997")
    ax_goals.set_xlabel("goals per match (mean of replays; x = 1997)")
    ax_goals.legend(loc="lower right", fontsize=8)
    ax_goals.grid(axis="x", alpha=0.3)
    settings = res.schedule.settings
    fig.suptitle(
        f"{res.schedule.name}: {int(s['replays'].max())} seeded replays, "
        f"{settings.match_seconds:g} s matches, noise {settings.noise!r}, vision {settings.vision!r}",
        fontsize=10,
    )
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=110)
        plt.close(fig)
    return fig
