"""How well a learned shooter plays: success rate and time-to-goal from S1, S2 and S3 starts.

Episodes are played in the training world (:mod:`robocup97.learning.trainworld`) with
the greedy held-primitive policy, from start states drawn exactly as in training
(rejection sampling on the goal's apparent size, ball in view). Each row reports the
success rate with a 95 % Wilson interval and the mean time-to-goal of the successful
episodes with a 95 % normal interval (seconds of match time).

:func:`train_selected` trains several learners from different seeds and keeps the one
that scores most from a *validation* draw of starts (start seeds :data:`VALIDATION_SEED`
on), never from the starts the evaluation reports (seed 0 on by default): one learner's
result varies a lot with its seed (docs/learning.md), and a robot team would field the
robot whose training went well, as the Trackies did. The validation adds, to the three
start sets' 15 s, starts *anywhere* (ball possibly out of view) with
:data:`VALIDATION_ANYWHERE_STEPS` to score: a match gives a robot minutes, not 15 s, and a
greedy policy caught in a loop of two states (turning to the ball, then to the goal,
then back) never scores in them.

Baselines: the *random* policy (a uniformly random primitive at every state change,
held like the learned ones) and a *same-steps no-LEM* table (trained from the same seed
for the same number of steps, starting anywhere). :func:`gamma_study` trains one table
per discount factor and compares their time-to-goal (the paper's Figure 6 b/c).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pandas as pd

from robocup97.field import STEP_SECONDS
from robocup97.learning.lem import ANYWHERE, S1, S2, S3, SET_NAMES
from robocup97.learning.qlearning import N_ACTIONS, LearningSettings
from robocup97.learning.qtable import QTable
from robocup97.learning.senses import SHOOTING_STATES
from robocup97.learning.trainer import (
    DEFAULT_SETTINGS,
    GREEDY,
    RANDOM,
    TrainingRun,
    check_seed,
    run_episodes,
    train_shooting,
)
from robocup97.learning.trainworld import train_params

#: z of a two-sided 95 % interval.
Z95 = 1.959963984540054


def t95(n: int) -> float:
    """Two-sided 95 % Student t quantile for the mean of ``n`` samples (n - 1 degrees of freedom)."""
    table = {2: 12.706, 3: 4.303, 4: 3.182, 5: 2.776, 6: 2.571, 7: 2.447, 8: 2.365, 9: 2.306, 10: 2.262}
    return table.get(n, 2.045 if n <= 30 else Z95)


def wilson_interval(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (well-behaved near 0 and 1)."""
    if n <= 0:
        return (math.nan, math.nan)
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return (max(0.0, centre - half), min(1.0, centre + half))


def mean_interval(values: np.ndarray, z: float = Z95) -> tuple[float, float, float]:
    """Mean and normal-approximation 95 % interval (nan where undefined)."""
    n = len(values)
    if n == 0:
        return (math.nan, math.nan, math.nan)
    mean = float(np.mean(values))
    if n == 1:
        return (mean, math.nan, math.nan)
    half = z * float(np.std(values, ddof=1)) / math.sqrt(n)
    return (mean, mean - half, mean + half)


def play(
    table: QTable | None,
    start_set: int,
    episodes: int,
    seed: int,
    settings: LearningSettings = DEFAULT_SETTINGS,
) -> tuple[np.ndarray, np.ndarray]:
    """(scored?, steps) of ``episodes`` episodes from ``start_set``; ``table=None`` plays at random."""
    seed = check_seed(seed)
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes!r}")
    # The random policy never reads the table, but the kernel is typed on one.
    q = table.values if table is not None else np.zeros((SHOOTING_STATES, N_ACTIONS))
    policy = GREEDY if table is not None else RANDOM
    rng = np.random.default_rng(seed)
    return run_episodes(
        q, train_params(), rng, start_set, episodes, policy, settings.max_hold_steps, settings.episode_steps
    )


def summarise(policy: str, start_set: int, scored: np.ndarray, steps: np.ndarray) -> dict:
    n, k = len(scored), int(scored.sum())
    lo, hi = wilson_interval(k, n)
    seconds = steps[scored] * STEP_SECONDS
    mean, mlo, mhi = mean_interval(seconds)
    mlo = max(mlo, 0.0) if not math.isnan(mlo) else mlo  # a duration is never negative
    return {
        "policy": policy,
        "start": SET_NAMES[start_set],
        "episodes": n,
        "goals": k,
        "success": k / n,
        "success_lo": lo,
        "success_hi": hi,
        "time_to_goal_s": mean,
        "time_lo": mlo,
        "time_hi": mhi,
    }


def evaluate_shooting(
    table: QTable,
    episodes: int = 200,
    seed: int = 0,
    baseline: QTable | None = None,
    settings: LearningSettings = DEFAULT_SETTINGS,
) -> pd.DataFrame:
    """The evaluation table: learned / random / same-steps no-LEM (``baseline``) from S1, S2, S3.

    Every policy meets the same start states (same seed per start set).
    """
    policies: list[tuple[str, QTable | None]] = [("learned", table), ("random", None)]
    if baseline is not None:
        policies.append(("no-LEM, same steps", baseline))
    rows = []
    for name, t in policies:
        for k, code in enumerate((S1, S2, S3)):
            scored, steps = play(t, code, episodes, seed + k, settings)
            rows.append(summarise(name, code, scored, steps))
    return pd.DataFrame(rows)


#: First start seed of the validation draw :func:`train_selected` chooses by (the evaluation
#: reports from seed 0 on, so the two draws never share a start).
VALIDATION_SEED: int = 100
#: Steps a validation episode from anywhere has (1800 = 60 s of match time).
VALIDATION_ANYWHERE_STEPS: int = 1800


def validation_success(table: QTable, episodes: int, settings: LearningSettings = DEFAULT_SETTINGS) -> float:
    """Mean success over the validation starts (``episodes`` each): S1, S2, S3 in the
    settings' episode length, and anywhere in :data:`VALIDATION_ANYWHERE_STEPS`."""
    sets = enumerate((S1, S2, S3))
    rates = [play(table, c, episodes, VALIDATION_SEED + k, settings)[0].mean() for k, c in sets]
    long = replace(settings, episode_steps=VALIDATION_ANYWHERE_STEPS)
    rates.append(play(table, ANYWHERE, episodes, VALIDATION_SEED + 3, long)[0].mean())
    return float(np.mean(rates))


def train_selected(
    steps: int,
    seeds: tuple[int, ...],
    schedule: str = "lem",
    settings: LearningSettings = DEFAULT_SETTINGS,
    episodes: int = 200,
    progress: bool = False,
    label: str = "",
) -> TrainingRun:
    """Train one learner per seed and keep the best on the validation starts.

    The kept table's ``meta["selection"]`` records every candidate's seed and validation
    success, so the choice can be checked and repeated (:func:`no_lem_baseline` repeats it).
    """
    if not seeds:
        raise ValueError("train_selected needs at least one seed")
    best, scores = None, {}
    for seed in seeds:
        name = f"{label} seed {seed}".strip()
        run = train_shooting(steps, seed, schedule, settings, progress=progress, label=name)
        scores[int(seed)] = round(validation_success(run.table, episodes, settings), 4)
        if best is None or scores[int(seed)] > scores[int(best.table.meta["seed"])]:
            best = run
    best.table.meta["selection"] = {
        "candidates": scores,
        "validation_seed": VALIDATION_SEED,
        "episodes_per_set": episodes,
    }
    return best


def no_lem_baseline(table: QTable, progress: bool = False) -> QTable:
    """A no-LEM table made as ``table`` was: same steps and settings, and the same seed, or,
    for a selected table, the best of the same candidate seeds on the same validation."""
    meta = table.meta
    settings = LearningSettings(**meta["settings"]) if "settings" in meta else DEFAULT_SETTINGS
    selection = meta.get("selection")
    if selection:
        seeds = tuple(int(s) for s in selection["candidates"])
        episodes = int(selection["episodes_per_set"])
        return train_selected(int(meta["steps"]), seeds, "none", settings, episodes, progress).table
    return train_shooting(int(meta["steps"]), int(meta["seed"]), "none", settings, progress=progress).table


def gamma_study(
    gammas: tuple[float, ...] = (0.5, 0.8, 0.95),
    steps: int = 6_000_000,
    seed: int = 1997,
    episodes: int = 200,
    progress: bool = False,
) -> pd.DataFrame:
    """Train a LEM table per gamma (same seed and steps) and evaluate each from S1, S2, S3."""
    frames = []
    for gamma in gammas:
        settings = replace(DEFAULT_SETTINGS, gamma=gamma)
        run = train_shooting(steps, seed, "lem", settings, progress=progress, label=f"gamma {gamma}")
        frame = evaluate_shooting(run.table, episodes, seed, settings=settings)
        frame = frame[frame["policy"] == "learned"].copy()
        frame["policy"] = f"learned, gamma={gamma}"
        frame.insert(1, "gamma", gamma)
        frames.append(frame)
    return pd.concat(frames, ignore_index=True)


def format_table(frame: pd.DataFrame) -> str:
    """A plain-text table with intervals, for the terminal and the README."""
    lines = [
        f"{'policy':<26} {'start':<17} {'n':>4}  {'success [95% CI]':<22} {'time-to-goal s [95% CI]':<24}",
    ]
    for row in frame.itertuples():
        success = f"{row.success:5.1%} [{row.success_lo:5.1%}, {row.success_hi:5.1%}]"
        if math.isnan(row.time_to_goal_s):
            time = "-"
        elif math.isnan(row.time_lo):
            time = f"{row.time_to_goal_s:5.1f}"
        else:
            time = f"{row.time_to_goal_s:5.1f} [{row.time_lo:4.1f}, {row.time_hi:4.1f}]"
        lines.append(f"{row.policy:<26} {row.start:<17} {row.episodes:>4}  {success:<22} {time:<24}")
    return "\n".join(lines)
