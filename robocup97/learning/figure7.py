"""Figure 7 of the paper, reproduced: LEM against plain Q-learning, and LEM with partial knowledge.

Three learners start from the same seed and the same all-zero table: ``lem``
(S1 -> S2 -> S3 on the Delta-Q criterion), ``partial`` (S1 only) and ``none`` (starts
anywhere). The figure plots, against time steps in millions (with the real-robot hours
on a second axis: one step is one 33 ms video frame), the sum over the states of
S1+S2+S3 of max_a Q, and for LEM its Delta Q (sum of |Q updates| to those states per
window), with arrows where LEM switched sets. The CSV holds every curve in long form.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from robocup97.field import STEP_SECONDS
from robocup97.learning.lem import LemCriterion
from robocup97.learning.qlearning import LearningSettings
from robocup97.learning.trainer import DEFAULT_CRITERION, DEFAULT_SETTINGS, TrainingRun, train_shooting

#: The curves of the figure, in drawing order.
CURVES: tuple[str, ...] = ("lem", "partial", "none")
#: The paper's switch steps, for the caption and the README comparison.
PAPER_SWITCHES = (1_500_000, 4_700_000)


@dataclass
class Figure7:
    runs: dict[str, TrainingRun]
    curves: pd.DataFrame
    wall_seconds: float


def run_figure7(
    steps: int = 6_000_000,
    seed: int = 1997,
    settings: LearningSettings = DEFAULT_SETTINGS,
    criterion: LemCriterion = DEFAULT_CRITERION,
    progress: bool = False,
) -> Figure7:
    """Train the three learners and collect their curves."""
    start = time.perf_counter()
    runs = {
        name: train_shooting(
            steps, seed, name, settings, criterion, progress=progress, label=f"figure7 {name}"
        )
        for name in CURVES
    }
    frames = []
    for name, run in runs.items():
        frame = run.curve.copy()
        frame.insert(0, "curve", name)
        frame["robot_hours"] = frame["step"] * STEP_SECONDS / 3600.0
        frame["switched_here"] = frame["step"].isin(run.switches)
        frames.append(frame)
    return Figure7(runs, pd.concat(frames, ignore_index=True), time.perf_counter() - start)


def plot_figure7(figure: Figure7, path: str | Path) -> Path:
    """Draw the figure to ``path`` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    styles = {
        "lem": dict(color="black", linestyle="-", label="with LEM (S1 → S2 → S3)"),
        "partial": dict(color="tab:blue", linestyle=":", label="LEM, partial knowledge (S1 only)"),
        "none": dict(color="tab:red", linestyle="--", label="without LEM (start anywhere)"),
    }
    fig, ax = plt.subplots(figsize=(8.0, 4.8), dpi=120)
    curves = figure.curves
    for name in CURVES:
        part = curves[curves["curve"] == name]
        ax.plot(part["step"] / 1e6, part["sum_max_q"], **styles[name])
    ax.set_xlabel("time step (M = 10$^6$ steps of 33 ms)")
    ax.set_ylabel(r"$\Sigma_{s \in S_1+S_2+S_3} \max_a Q(s, a)$")
    ax.grid(alpha=0.3)
    right = ax.twinx()
    lem = curves[curves["curve"] == "lem"]
    right.plot(lem["step"] / 1e6, lem["delta_q"], color="grey", linestyle="--", marker="x", markersize=3,
               linewidth=0.8, label=r"$\Delta Q$ (LEM)")  # fmt: skip
    right.set_ylabel(r"$\Delta Q$ per window (sum of |updates|)")
    top = ax.secondary_xaxis(
        "top",
        functions=(lambda m: m * 1e6 * STEP_SECONDS / 3600.0, lambda h: h * 3600.0 / STEP_SECONDS / 1e6),
    )
    top.set_xlabel("equivalent real-robot time (hours)")
    for k, step in enumerate(figure.runs["lem"].switches):
        y = float(lem.loc[lem["step"] == step, "sum_max_q"].iloc[0])
        ax.annotate(
            f"S{k + 1}→S{k + 2}\n{step / 1e6:.2f} M",
            xy=(step / 1e6, y),
            xytext=(step / 1e6, y + 0.25 * max(curves["sum_max_q"].max(), 1e-9)),
            arrowprops=dict(arrowstyle="->"),
            ha="center",
            fontsize=8,
        )
    lines = ax.get_legend_handles_labels()
    extra = right.get_legend_handles_labels()
    ax.legend(lines[0] + extra[0], lines[1] + extra[1], loc="upper left", fontsize=8)
    ax.set_title("Figure 7 reproduced: sum of Q-values with and without LEM", fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path


def write_figure7(figure: Figure7, out_dir: str | Path, stem: str = "figure7") -> tuple[Path, Path]:
    """Write ``<stem>.png`` and ``<stem>.csv`` into ``out_dir``."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    csv = out_dir / f"{stem}.csv"
    figure.curves.to_csv(csv, index=False, float_format="%.6g")
    return plot_figure7(figure, out_dir / f"{stem}.png"), csv
