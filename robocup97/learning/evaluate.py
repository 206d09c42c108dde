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
for the same number of steps, starting anywhere).

:func:`play_outcomes` also reports each episode's first settled shot and draws starts
and policy choices from separate streams, so different tables meet the same starts
(the gamma study of :mod:`robocup97.learning.figure6` compares them start by start).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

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
    PATH_COLUMNS,
    RANDOM,
    TrainingRun,
    check_seed,
    run_outcomes,
    train_shooting,
)
from robocup97.learning.trainworld import train_params

#: z of a two-sided 95 % interval.
Z95 = 1.959963984540054


def t95(n: int) -> float:
    """Two-sided 95 % Student t quantile for the mean of ``n`` samples (n - 1 degrees of freedom).

    Tabulated up to 9 degrees of freedom; beyond, the Cornish-Fisher series of Abramowitz
    and Stegun 26.7.5 (four terms, within 1e-5 of the exact quantile from 10 degrees of freedom on).
    """
    table = {
        2: 12.706205, 3: 4.302653, 4: 3.182446, 5: 2.776445, 6: 2.570582,
        7: 2.446912, 8: 2.364624, 9: 2.306004, 10: 2.262157,
    }  # fmt: skip
    if n in table:
        return table[n]
    if n < 2:
        raise ValueError(f"a t interval needs at least 2 samples, got {n!r}")
    z, nu = Z95, float(n - 1)
    g1 = (z**3 + z) / 4.0
    g2 = (5 * z**5 + 16 * z**3 + 3 * z) / 96.0
    g3 = (3 * z**7 + 19 * z**5 + 17 * z**3 - 15 * z) / 384.0
    g4 = (79 * z**9 + 776 * z**7 + 1482 * z**5 - 1920 * z**3 - 945 * z) / 92160.0
    return z + g1 / nu + g2 / nu**2 + g3 / nu**3 + g4 / nu**4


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


def paired_difference(a: np.ndarray, b: np.ndarray) -> tuple[float, float, float]:
    """Mean of ``a - b`` over pairs (the same starts) and its 95 % t interval (nan where undefined)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape or a.ndim != 1:
        raise ValueError(f"paired samples must be two 1-D arrays of one length, got {a.shape} and {b.shape}")
    return t_interval(a - b)


def t_interval(values: np.ndarray) -> tuple[float, float, float]:
    """Mean and 95 % Student t interval (nan where undefined): :func:`mean_interval` with t95."""
    n = len(values)
    return mean_interval(values, t95(n) if n > 1 else Z95)


def bootstrap_median_difference(
    a: np.ndarray, b: np.ndarray, rng: np.random.Generator, resamples: int = 10_000
) -> tuple[float, float, float]:
    """median(a) - median(b) of two independent samples and its 95 % percentile bootstrap interval.

    Each sample is resampled on its own (they need not be paired); ``rng`` makes the
    interval reproducible. nan where a sample is empty.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if len(a) == 0 or len(b) == 0:
        return (math.nan, math.nan, math.nan)
    estimate = float(np.median(a) - np.median(b))
    ra = np.median(a[rng.integers(0, len(a), size=(resamples, len(a)))], axis=1)
    rb = np.median(b[rng.integers(0, len(b), size=(resamples, len(b)))], axis=1)
    lo, hi = np.quantile(ra - rb, [0.025, 0.975])
    return (estimate, float(lo), float(hi))


def play(
    table: QTable | None,
    start_set: int,
    episodes: int,
    seed: int,
    settings: LearningSettings = DEFAULT_SETTINGS,
) -> tuple[np.ndarray, np.ndarray]:
    """(scored?, steps) of ``episodes`` episodes from ``start_set``; ``table=None`` plays at random.

    Starts and the policy's draws come from two streams spawned from ``seed`` (as in
    :func:`play_outcomes`), so every policy meets the same starts in the same order.
    """
    seed = check_seed(seed)
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes!r}")
    # The random policy never reads the table, but the kernel is typed on one.
    q = table.values if table is not None else np.zeros((SHOOTING_STATES, N_ACTIONS))
    policy = GREEDY if table is not None else RANDOM
    start_rng, policy_rng = (np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(2))
    scored, steps, *_ = run_outcomes(
        q, train_params(), start_rng, policy_rng, start_set, episodes, policy,
        settings.max_hold_steps, settings.episode_steps, -1, np.zeros((0, PATH_COLUMNS)),
    )  # fmt: skip
    return scored, steps


@dataclass
class Outcomes:
    """Per-episode results of :func:`play_outcomes` (arrays of one length, one entry per start)."""

    scored: np.ndarray
    #: Steps taken (to the goal, the own goal or the time limit).
    steps: np.ndarray
    #: Step of the first settled shot (trainworld.shot_decided), -1 where none was.
    shot_step: np.ndarray
    #: The ball's distance (m) to the centre of the attacked goal mouth at that step, nan where none.
    shot_distance: np.ndarray
    #: The starts, ``PATH_COLUMNS`` values each (robot state, then ball state).
    starts: np.ndarray
    #: Robot and ball after every step of the recorded episode (row 0: the start); empty if none.
    path: np.ndarray


def play_outcomes(
    table: QTable,
    start_set: int,
    episodes: int,
    seed: int,
    settings: LearningSettings = DEFAULT_SETTINGS,
    record: int | None = None,
) -> Outcomes:
    """Greedy episodes from ``start_set`` with their first settled shots; episode ``record`` is traced.

    The starts and the policy's draws come from two streams spawned from ``seed``, so
    every table meets the same starts in the same order (in :func:`play` one stream
    serves both, and a table's tie-breaks shift the later starts).
    """
    seed = check_seed(seed)
    if isinstance(episodes, bool) or not isinstance(episodes, int | np.integer) or episodes < 1:
        raise ValueError(f"episodes must be an int >= 1, got {episodes!r}")
    if record is not None and not 0 <= record < episodes:
        raise ValueError(f"record must be an episode index in [0, {episodes}), got {record!r}")
    start_stream, policy_stream = np.random.SeedSequence(seed).spawn(2)
    path = np.zeros((settings.episode_steps + 1 if record is not None else 0, PATH_COLUMNS))
    starts_rng, policy_rng = np.random.default_rng(start_stream), np.random.default_rng(policy_stream)
    scored, steps, shot_step, shot_distance, starts = run_outcomes(
        table.values, train_params(), starts_rng, policy_rng, start_set, episodes, GREEDY,
        settings.max_hold_steps, settings.episode_steps, -1 if record is None else record, path,
    )  # fmt: skip
    if record is not None:
        path = path[: steps[record] + 1]
    return Outcomes(scored, steps, shot_step, shot_distance, starts, path)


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
    match_score: Callable[[QTable], float] | None = None,
) -> TrainingRun:
    """Train one learner per seed and keep the best on the validation.

    The validation is the training world's starts (:func:`validation_success`) and, given
    ``match_score`` (a table's mean goals a match on validation match seeds, see
    :func:`robocup97.study.attackers.match_score`), matches first: a learner is kept for
    the job it is shipped for, and the training world's validation breaks ties. The kept
    table's ``meta["selection"]`` records every candidate's seed and scores, so the choice
    can be checked and repeated (:func:`no_lem_baseline` repeats it).
    """
    if not seeds:
        raise ValueError("train_selected needs at least one seed")
    best, best_key, scores, goals = None, None, {}, {}
    for seed in seeds:
        name = f"{label} seed {seed}".strip()
        run = train_shooting(steps, seed, schedule, settings, progress=progress, label=name)
        scores[int(seed)] = round(validation_success(run.table, episodes, settings), 4)
        if match_score is not None:
            goals[int(seed)] = round(float(match_score(run.table)), 4)
        key = (goals.get(int(seed), 0.0), scores[int(seed)])
        if best_key is None or key > best_key:
            best, best_key = run, key
    best.table.meta["selection"] = {
        "candidates": scores,
        "validation_seed": VALIDATION_SEED,
        "episodes_per_set": episodes,
    }
    if match_score is not None:
        best.table.meta["selection"]["match_goals"] = goals
    return best


def no_lem_baseline(
    table: QTable, progress: bool = False, match_score: Callable[[QTable], float] | None = None
) -> QTable:
    """A no-LEM table made as ``table`` was: same steps and settings, and the same seed, or,
    for a selected table, the best of the same candidate seeds on the same validation
    (``match_score`` is needed when the table was also selected in matches)."""
    meta = table.meta
    settings = LearningSettings(**meta["settings"]) if "settings" in meta else DEFAULT_SETTINGS
    selection = meta.get("selection")
    if selection:
        if "match_goals" in selection and match_score is None:
            raise ValueError("this table was selected in matches too: no_lem_baseline needs match_score")
        seeds = tuple(int(s) for s in selection["candidates"])
        episodes = int(selection["episodes_per_set"])
        scorer = match_score if "match_goals" in selection else None
        return train_selected(
            int(meta["steps"]), seeds, "none", settings, episodes, progress, match_score=scorer
        ).table
    return train_shooting(int(meta["steps"]), int(meta["seed"]), "none", settings, progress=progress).table


#: The training seeds :func:`compare_schedules` trains by default (``train schedules``' defaults).
METHOD_SEEDS: tuple[int, ...] = tuple(range(1997, 2017))


def compare_schedules(
    schedules: tuple[str, ...] = ("lem", "none"),
    seeds: tuple[int, ...] = METHOD_SEEDS,
    steps: int = 6_000_000,
    episodes: int = 400,
    eval_seed: int = 0,
    settings: LearningSettings = DEFAULT_SETTINGS,
    progress: bool = False,
) -> pd.DataFrame:
    """LEM against its alternatives as *methods*: one learner per (schedule, seed), no selection.

    A selected table is one draw from the best of several; the paper's point (LEM learns
    better than starting anywhere) is about what training gives, so every seed counts.
    Every table meets the same starts (start seed ``eval_seed + k`` for S1, S2, S3).
    Returns one row per schedule, seed and start set: ``schedule``, ``seed``, ``start``,
    ``episodes``, ``goals``, ``success``.
    """
    if not schedules or not seeds:
        raise ValueError("compare_schedules needs at least one schedule and one seed")
    seeds = tuple(check_seed(s) for s in seeds)
    eval_seed = check_seed(eval_seed)
    rows = []
    for name in schedules:
        for seed in seeds:
            run = train_shooting(steps, seed, name, settings, progress=progress, label=f"{name} seed {seed}")
            for k, code in enumerate((S1, S2, S3)):
                scored, _ = play(run.table, code, episodes, eval_seed + k, settings)
                rows.append(dict(schedule=name, seed=seed, start=SET_NAMES[code], episodes=len(scored),
                                 goals=int(scored.sum()), success=float(scored.mean())))  # fmt: skip
    return pd.DataFrame(rows)


def summarise_schedules(frame: pd.DataFrame) -> pd.DataFrame:
    """Per schedule and start set: mean success over the seeds with its 95 % t interval (over
    seeds: how much training runs differ), the range over seeds, and the pooled episodes'
    rate with its Wilson interval."""
    rows = []
    for (name, start), group in frame.groupby(["schedule", "start"], sort=False):
        rates = group["success"]
        mean, lo, hi = t_interval(rates.to_numpy())
        goals, n = int(group["goals"].sum()), int(group["episodes"].sum())
        plo, phi = wilson_interval(goals, n)
        rows.append(dict(schedule=name, start=start, seeds=len(group), mean=mean, lo=lo, hi=hi,
                         sd=rates.std(ddof=1), min=rates.min(), max=rates.max(),
                         pooled=goals / n, pooled_lo=plo, pooled_hi=phi))  # fmt: skip
    return pd.DataFrame(rows)


def welch_difference(
    mean_a: float, sd_a: float, n_a: int, mean_b: float, sd_b: float, n_b: int
) -> tuple[float, float, float]:
    """Difference of two means (a - b) with its 95 % Welch t interval (degrees of freedom by
    Welch-Satterthwaite, rounded down: a little wider than exact)."""
    va, vb = sd_a**2 / n_a, sd_b**2 / n_b
    diff = mean_a - mean_b
    if va + vb == 0.0:
        return diff, diff, diff
    df = (va + vb) ** 2 / (va**2 / (n_a - 1) + vb**2 / (n_b - 1))
    half = t95(max(int(df), 1) + 1) * math.sqrt(va + vb)
    return diff, diff - half, diff + half


def schedule_verdicts(summary: pd.DataFrame, better: str = "lem", worse: str = "none") -> list[str]:
    """Issue 11's target per start set: ``better`` above ``worse``, the intervals over seeds
    apart; with the difference of the means and its Welch interval beside it."""
    lines = []
    for start in summary["start"].unique():
        rows = summary[summary["start"] == start].set_index("schedule")
        if better not in rows.index or worse not in rows.index:
            continue
        a, b = rows.loc[better], rows.loc[worse]
        apart = a.lo > b.hi
        diff, lo, hi = welch_difference(a["mean"], a.sd, int(a.seeds), b["mean"], b.sd, int(b.seeds))
        lines.append(
            f"{start}: {better} {a['mean']:.1%} [{a.lo:.1%}, {a.hi:.1%}] vs {worse} {b['mean']:.1%} "
            f"[{b.lo:.1%}, {b.hi:.1%}] over {int(a.seeds)} / {int(b.seeds)} seeds: "
            f"{'above, intervals apart' if apart else 'intervals overlap'}; "
            f"difference {diff:+.1%} [{lo:+.1%}, {hi:+.1%}] (Welch)"
        )
    return lines


def format_schedules(summary: pd.DataFrame) -> str:
    """The terminal table of :func:`summarise_schedules`."""
    lines = [f"{'schedule':<8} {'start':<17} {'mean over seeds [95% t]':<26} {'range':<13} pooled [Wilson]"]
    for row in summary.itertuples():
        mean = f"{row.mean:6.1%} [{row.lo:6.1%}, {row.hi:6.1%}]"
        pooled = f"{row.pooled:5.1%} [{row.pooled_lo:5.1%}, {row.pooled_hi:5.1%}]"
        lines.append(f"{row.schedule:<8} {row.start:<17} {mean:<26} {row.min:5.1%}-{row.max:5.1%}  {pooled}")
    return "\n".join(lines)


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
