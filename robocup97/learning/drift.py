"""Does Q-learning keep a better policy once it has one? The greedy policy along training.

The hand-written rules (:mod:`robocup97.learning.baselines`) beat every learned table on the
same 360 states. :func:`learning_drift` trains LEM learners from zeros, as every shipped
learner, or from the rules' own policy, and plays the greedy policy of a snapshot every
``every`` steps on the same starts. On the paper's aliased states the answer is no: a
learner started from the rules leaves them within a million steps, and every learner's
greedy policy keeps moving between snapshots (docs/learning.md, *why learning stops short*).
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pandas as pd

from robocup97.atomic import atomic_write
from robocup97.learning.baselines import DRIFT_STARTS, RULES_MARGIN, hand_table
from robocup97.learning.evaluate import play
from robocup97.learning.lem import S1, S2, S3, SET_NAMES
from robocup97.learning.qlearning import LearningSettings
from robocup97.learning.qtable import QTable
from robocup97.learning.trainer import DEFAULT_SETTINGS, check_seed, train_shooting


def rules_agreement(values: np.ndarray) -> float:
    """Share of the 360 shooting states whose greedy primitive, unshared, is the rules' one."""
    rules = hand_table().values.argmax(axis=1)
    rows = np.arange(values.shape[0])
    lead = values[rows, rules]
    others = values.copy()
    others[rows, rules] = -np.inf
    return float((lead > others.max(axis=1)).mean())


def learning_drift(
    starts: tuple[str, ...] = DRIFT_STARTS,
    seeds: tuple[int, ...] = (1, 2, 3),
    steps: int = 6_000_000,
    every: int = 1_000_000,
    episodes: int = 400,
    eval_seed: int = 0,
    settings: LearningSettings = DEFAULT_SETTINGS,
    progress: bool = False,
) -> pd.DataFrame:
    """The greedy policy's success along training, for each start of ``starts`` and seed.

    Each learner (LEM, ``settings``) starts from zeros or from the hand-written rules
    (:data:`~robocup97.learning.baselines.DRIFT_STARTS`); every ``every`` steps, and at
    step 0, its greedy policy plays ``episodes`` starts of S1, S2 and S3 (start seeds
    ``eval_seed + k``, the same for every snapshot). Returns one row per start, seed, step
    and start set: ``start_from``, ``seed``, ``step``, ``start``, ``episodes``, ``goals``,
    ``success``, ``rules_agreement``.
    """
    unknown = [s for s in starts if s not in DRIFT_STARTS]
    if not starts or unknown:
        raise ValueError(f"starts must be some of {DRIFT_STARTS}, got {starts!r}")
    if not seeds:
        raise ValueError("learning_drift needs at least one seed")
    seeds = tuple(check_seed(s) for s in seeds)
    eval_seed = check_seed(eval_seed)
    rows = []
    for start in starts:
        initial = hand_table().values * RULES_MARGIN if start == "rules" else None
        for seed in seeds:
            label = f"from {start}, seed {seed}"
            run = train_shooting(steps, seed, "lem", settings, progress=progress, label=label,
                                 initial=initial, snapshot_every=every)  # fmt: skip
            for step, values in run.snapshots:
                snapshot = QTable(values, run.table.meta)
                agreement = rules_agreement(values)
                for k, code in enumerate((S1, S2, S3)):
                    scored, _ = play(snapshot, code, episodes, eval_seed + k, settings)
                    rows.append(dict(start_from=start, seed=seed, step=step, start=SET_NAMES[code],
                                     episodes=len(scored), goals=int(scored.sum()),
                                     success=float(scored.mean()), rules_agreement=agreement))  # fmt: skip
    return pd.DataFrame(rows)


def rules_success(
    episodes: int = 400, eval_seed: int = 0, settings: LearningSettings = DEFAULT_SETTINGS
) -> float:
    """The hand-written rules' mean success over S1-S3 on the starts :func:`learning_drift` uses."""
    table = hand_table()
    return float(np.mean([play(table, code, episodes, eval_seed + k, settings)[0].mean()
                          for k, code in enumerate((S1, S2, S3))]))  # fmt: skip


def mean_success(frame: pd.DataFrame) -> pd.DataFrame:
    """Mean success over S1, S2 and S3 per start, seed and step (one row each)."""
    return frame.groupby(["start_from", "seed", "step"], sort=False, as_index=False).agg(
        success=("success", "mean"), rules_agreement=("rules_agreement", "first")
    )


def format_drift(frame: pd.DataFrame) -> str:
    """One line per start, seed and snapshot: success from S1 / S2 / S3, their mean, rules' agreement."""
    lines = [f"{'from':<6} {'seed':>5} {'step':>10}  S1 / S2 / S3 success (mean)        rules' rows"]
    for (start, seed, step), group in frame.groupby(["start_from", "seed", "step"], sort=False):
        rates = group["success"].to_numpy()
        cells = " / ".join(f"{r:5.1%}" for r in rates)
        agreement = group["rules_agreement"].iloc[0]
        lines.append(f"{start:<6} {seed:>5} {step:>10}  {cells} ({rates.mean():5.1%})  {agreement:6.1%}")
    return "\n".join(lines)


def plot_drift(frame: pd.DataFrame, path: str | Path, rules: float | None = None) -> Path:
    """Mean success over S1-S3 against steps, one line per learner, to ``path`` (PNG).

    ``rules`` (the hand-written rules' mean success on the same starts) is drawn as a level.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    colours = {"zeros": "tab:blue", "rules": "tab:red"}
    fig, ax = plt.subplots(figsize=(8.0, 4.4), dpi=120)
    for (start, seed), part in mean_success(frame).groupby(["start_from", "seed"], sort=False):
        ax.plot(part["step"] / 1e6, 100 * part["success"], marker="o", markersize=3, linewidth=1.0,
                color=colours[start], label=f"from {start}, seed {seed}",
                linestyle=("-", "--", ":", "-.")[list(frame["seed"].unique()).index(seed) % 4])  # fmt: skip
    if rules is not None:
        ax.axhline(100 * rules, color="black", linewidth=1.0, linestyle="--", label="hand-written rules")
    ax.set_xlabel("training steps (M = 10$^6$ steps of 33 ms), LEM")
    ax.set_ylabel("greedy policy's success, mean of S1-S3 (%)")
    ax.set_ylim(0, 100)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2, loc="upper left")
    ax.set_title("Q(lambda) on the paper's states: the greedy policy along training", fontsize=10)
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    plt.close(fig)
    atomic_write(path, lambda tmp: tmp.write_bytes(buffer.getvalue()))
    return path
