"""Figure 6 (b)/(c) of the paper, measured: how the discount factor gamma changes the shooter.

The paper shows two learnt robots from one start: with a small discount (gamma near 1)
"the robot takes many steps in order to ensure the success of shooting", with a large
one (small gamma) it "tries to shoot a ball immediately". A comparison of mean
time-to-goal over each table's own successes cannot show that: each table scores from
a different, small subset of the starts (about 10 %), and which starts those are
dominates any difference in style. So this study

* trains LEM tables per gamma, one per training run (run r from seed ``seed + r``; the
  same seeds, steps and settings for every gamma): one run's table is one draw of what
  training gives, and the effect must hold over runs, not for one lucky seed;
* plays every table from the *same* starts (:func:`~robocup97.learning.evaluate.play_outcomes`
  draws starts from their own stream; start seeds ``eval_seed + k`` for S1, S2, S3);
* compares time to goal only on the starts *every* gamma of the same run scores from (the
  common successes, pooled over the runs), per start set and pooled over the three, with
  95 % t intervals, and for each pair of gammas the paired difference (mean over the
  common starts of the difference, t interval) and, with two runs or more, the t interval
  of the runs' own mean differences (how much the runs themselves vary);
* records the first shot of every episode: the ball's distance to the centre of the
  attacked goal mouth at the first frame the shot is settled
  (:func:`~robocup97.learning.trainworld.shot_decided`); median and quartiles per gamma
  over all episodes that settle one, and the difference of medians with a seeded
  bootstrap interval.

The figure shows robot and ball paths from one start for the smallest and the largest
gamma. The start is chosen by a fixed rule (:func:`figure_start`): by default, among the
starts both score from, the one whose time difference is the median of those
differences, a typical start rather than the most striking one (rule ``largest`` shows
the most striking one, and says so on the figure).
"""

from __future__ import annotations

import io
import itertools
import math
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pandas as pd

from robocup97.atomic import atomic_write
from robocup97.field import ATTACKER, STEP_SECONDS, WORLD, Colour, FieldSpec, RobotSpec, Side, World
from robocup97.learning.evaluate import (
    Outcomes,
    bootstrap_median_difference,
    mean_interval,
    paired_difference,
    play_outcomes,
    t_interval,
    wilson_interval,
)
from robocup97.learning.lem import S1, S2, S3, SET_NAMES
from robocup97.learning.qlearning import LearningSettings
from robocup97.learning.qtable import QTable
from robocup97.learning.trainer import DEFAULT_SETTINGS, check_seed, train_shooting

#: The paper's study: a small, the paper's own, and a near-1 discount.
DEFAULT_GAMMAS: tuple[float, ...] = (0.5, 0.8, 0.95)
#: The start sets played, in order (start seed ``eval_seed + k`` for the k-th).
SETS: tuple[int, ...] = (S1, S2, S3)
#: Name of the rows pooled over the three sets.
POOLED = "S1+S2+S3"
#: Bootstrap resamples of the first-shot median difference.
RESAMPLES = 10_000


def check_gammas(gammas: object) -> tuple[float, ...]:
    """At least two distinct discounts, each a number in [0, 1); returned in ascending order."""
    try:
        values = tuple(float(g) for g in gammas)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        raise ValueError(f"gammas must be numbers in [0, 1), got {gammas!r}") from None
    bad = [g for g in values if not 0.0 <= g < 1.0]
    if bad:
        raise ValueError(f"every gamma must be in [0, 1), got {bad}")
    if len(values) < 2 or len(set(values)) != len(values):
        raise ValueError(f"the gamma study needs at least two distinct gammas, got {list(values)}")
    return tuple(sorted(values))


@dataclass
class GammaStudy:
    """Tables per gamma (one per training run, in ``seeds`` order) and their outcomes from the
    shared starts. ``outcomes[gamma][set]`` holds the runs one after the other: entry
    ``r * episodes + e`` is start ``e`` played by run ``r``'s table."""

    gammas: tuple[float, ...]
    tables: dict[float, tuple[QTable, ...]]
    outcomes: dict[float, dict[int, Outcomes]]
    episodes: int
    eval_seed: int
    settings: LearningSettings
    wall_seconds: float
    #: The training seed of each run.
    seeds: tuple[int, ...] = (0,)

    def run_of(self, index: int) -> tuple[int, int]:
        """(run, episode within the run) of entry ``index`` of an ``outcomes`` array."""
        return divmod(int(index), self.episodes)


def run_gamma_study(
    gammas: tuple[float, ...] = DEFAULT_GAMMAS,
    steps: int = 6_000_000,
    seed: int = 1997,
    episodes: int = 400,
    eval_seed: int = 0,
    settings: LearningSettings = DEFAULT_SETTINGS,
    progress: bool = False,
    runs: int = 1,
) -> GammaStudy:
    """Train ``runs`` LEM tables per gamma (seeds ``seed``, ``seed + 1``, ...) and play each
    ``episodes`` times from every set.

    Only gamma differs between the tables of one run (``settings`` gives the rest).
    """
    gammas = check_gammas(gammas)
    eval_seed = check_seed(eval_seed)
    if isinstance(episodes, bool) or not isinstance(episodes, int | np.integer) or episodes < 2:
        raise ValueError(f"episodes must be an int >= 2 (an interval needs two), got {episodes!r}")
    if isinstance(runs, bool) or not isinstance(runs, int | np.integer) or runs < 1:
        raise ValueError(f"runs must be an int >= 1 (training runs per gamma), got {runs!r}")
    seeds = tuple(check_seed(seed) + r for r in range(runs))
    start = time.perf_counter()
    tables, outcomes = {}, {}
    for gamma in gammas:
        learn = replace(settings, gamma=gamma)
        trained = tuple(
            train_shooting(steps, s, "lem", learn, progress=progress, label=f"gamma {gamma}, seed {s}").table
            for s in seeds
        )
        tables[gamma] = trained
        outcomes[gamma] = {
            code: _concatenate([play_outcomes(t, code, episodes, eval_seed + k, learn) for t in trained])
            for k, code in enumerate(SETS)
        }
    wall = time.perf_counter() - start
    return GammaStudy(gammas, tables, outcomes, episodes, eval_seed, settings, wall, seeds)


def _concatenate(parts: list[Outcomes]) -> Outcomes:
    """The runs' outcomes one after the other (the recorded path is never kept here)."""
    fields = ("scored", "steps", "shot_step", "shot_distance", "starts")
    joined = {f: np.concatenate([getattr(o, f) for o in parts]) for f in fields}
    return Outcomes(**joined, path=parts[0].path[:0])


def _pooled(study: GammaStudy, gamma: float, codes: tuple[int, ...], field: str) -> np.ndarray:
    return np.concatenate([getattr(study.outcomes[gamma][c], field) for c in codes])


def _groups() -> list[tuple[str, tuple[int, ...]]]:
    return [(SET_NAMES[c], (c,)) for c in SETS] + [(POOLED, SETS)]


def summarise_study(study: GammaStudy, resamples: int = RESAMPLES) -> pd.DataFrame:
    """The study's figures in long form: one row per (start group, gamma[, versus], quantity).

    Columns: ``start``, ``gamma``, ``versus`` (the other gamma of a difference, else nan),
    ``quantity``, ``n`` (samples behind it), ``value``, ``lo``, ``hi`` and ``interval``
    (what lo/hi are: wilson95, normal95, t95, paired_t95, bootstrap95 or quartiles).
    Differences are ``gamma`` minus ``versus``, the larger gamma minus the smaller.
    """
    rng = np.random.default_rng(study.eval_seed)  # the bootstrap's draws, reproducible
    rows = []

    def add(start, gamma, quantity, n, value, lo, hi, interval, versus=math.nan):
        rows.append(dict(start=start, gamma=gamma, versus=versus, quantity=quantity, n=int(n),
                         value=value, lo=lo, hi=hi, interval=interval))  # fmt: skip

    for name, codes in _groups():
        scored = {g: _pooled(study, g, codes, "scored") for g in study.gammas}
        seconds = {g: _pooled(study, g, codes, "steps") * STEP_SECONDS for g in study.gammas}
        shots = {g: _pooled(study, g, codes, "shot_distance") for g in study.gammas}
        common = np.logical_and.reduce([scored[g] for g in study.gammas])
        for g in study.gammas:
            n, k = len(scored[g]), int(scored[g].sum())
            add(name, g, "success", n, k / n, *wilson_interval(k, n), "wilson95")
            add(name, g, "time_to_goal_own_successes_s", k, *mean_interval(seconds[g][scored[g]]), "normal95")
            add(name, g, "time_to_goal_common_s", common.sum(), *t_interval(seconds[g][common]), "t95")
            settled = shots[g][~np.isnan(shots[g])]
            m = len(settled)
            add(name, g, "first_shot_rate", n, m / n, *wilson_interval(m, n), "wilson95")
            q1, median, q3 = np.quantile(settled, [0.25, 0.5, 0.75]) if len(settled) else (math.nan,) * 3
            add(name, g, "first_shot_distance_median_m", len(settled), median, q1, q3, "quartiles")
            add(name, g, "first_shot_distance_mean_m", len(settled), *t_interval(settled), "t95")
        # Entry i of every array was played by run i // episodes (per set; pooled sets repeat it).
        run = np.concatenate([np.arange(len(study.seeds)).repeat(study.episodes) for _ in codes])
        for low, high in itertools.combinations(study.gammas, 2):
            gap = seconds[high] - seconds[low]
            diff = paired_difference(seconds[high][common], seconds[low][common])
            add(name, high, "time_to_goal_common_diff_s", common.sum(), *diff, "paired_t95", versus=low)
            per_run = np.array([gap[common & (run == r)].mean() for r in range(len(study.seeds))
                                if (common & (run == r)).any()])  # fmt: skip
            if len(per_run) >= 2:
                add(name, high, "time_to_goal_common_diff_over_runs_s", len(per_run), *t_interval(per_run),
                    "t95_over_runs", versus=low)  # fmt: skip
            a, b = shots[high][~np.isnan(shots[high])], shots[low][~np.isnan(shots[low])]
            diff = bootstrap_median_difference(a, b, rng, resamples)
            add(name, high, "first_shot_distance_median_diff_m", len(a) + len(b), *diff, "bootstrap95",
                versus=low)  # fmt: skip
    return pd.DataFrame(rows)


def _rows(frame: pd.DataFrame, start: str, gamma: float, quantity: str, versus: float | None = None):
    rows = frame[(frame["start"] == start) & (frame["gamma"] == gamma) & (frame["quantity"] == quantity)]
    if versus is not None:
        rows = rows[rows["versus"] == versus]
    return rows


def _value(frame: pd.DataFrame, start: str, gamma: float, quantity: str, versus: float | None = None):
    return _rows(frame, start, gamma, quantity, versus).iloc[0]


def _ci(row, digits: int = 1) -> str:
    if math.isnan(row.value):
        return "-"
    if math.isnan(row.lo):
        return f"{row.value:.{digits}f}"
    return f"{row.value:.{digits}f} [{row.lo:.{digits}f}, {row.hi:.{digits}f}]"


def target_verdicts(frame: pd.DataFrame, gammas: tuple[float, ...]) -> list[str]:
    """Issue 11's target per start group: with the largest gamma the robot takes longer to
    score (time to goal over the common successes) than with the smallest, 95 % intervals apart."""
    low, high = min(gammas), max(gammas)
    lines = []
    for name, _ in _groups():
        a = _value(frame, name, low, "time_to_goal_common_s")
        b = _value(frame, name, high, "time_to_goal_common_s")
        d = _value(frame, name, high, "time_to_goal_common_diff_s", versus=low)
        if a.n < 2:
            lines.append(f"{name}: {a.n} common successes, no interval: target not testable")
            continue
        met = b.lo > a.hi
        lines.append(
            f"{name}: gamma {high} {b.value:.2f} s [{b.lo:.2f}, {b.hi:.2f}] vs gamma {low} "
            f"{a.value:.2f} s [{a.lo:.2f}, {a.hi:.2f}] over {a.n} common starts; paired difference "
            f"{d.value:+.2f} s [{d.lo:+.2f}, {d.hi:+.2f}]: target {'MET' if met else 'not met'}"
        )
    return lines


def format_study(frame: pd.DataFrame, gammas: tuple[float, ...]) -> str:
    """The terminal table: per start group and gamma, then the paired differences."""
    head = (
        f"{'start':<17} {'gamma':>5}  {'success [95% CI]':<22} {'common':>6}  "
        f"{'time to goal, common s':<22} {'own successes s':<18} first shot: median [q1, q3] m (n)"
    )
    lines = [head]
    for name, _ in _groups():
        for g in gammas:
            s = _value(frame, name, g, "success")
            c = _value(frame, name, g, "time_to_goal_common_s")
            o = _value(frame, name, g, "time_to_goal_own_successes_s")
            d = _value(frame, name, g, "first_shot_distance_median_m")
            success = f"{s.value:5.1%} [{s.lo:5.1%}, {s.hi:5.1%}]"
            times = f"{_ci(c, 2):<22} {_ci(o, 2):<18}"
            lines.append(f"{name:<17} {g:>5}  {success:<22} {c.n:>6}  {times} {_ci(d, 2)} ({d.n})")
        for low, high in itertools.combinations(gammas, 2):
            t = _value(frame, name, high, "time_to_goal_common_diff_s", versus=low)
            m = _value(frame, name, high, "first_shot_distance_median_diff_m", versus=low)
            over = _rows(frame, name, high, "time_to_goal_common_diff_over_runs_s", low)
            runs = f"; over {over.iloc[0].n} runs {_ci(over.iloc[0], 2)} s" if len(over) else ""
            lines.append(
                f"{'':<17} gamma {high} - {low}: time to goal {_ci(t, 2)} s "
                f"(paired, {t.n} common starts{runs}); first-shot median {_ci(m, 2)} m (bootstrap)"
            )
    return "\n".join(lines)


#: Rules :func:`figure_start` can pick the figure's start by.
FIGURE_RULES: tuple[str, ...] = ("median", "largest")


def figure_start(study: GammaStudy, low: float, high: float, rule: str = "median") -> tuple[int, int]:
    """The start of the figure: (set, episode index).

    Among all starts of S1, S2, S3 that both ``low`` and ``high`` score from, rule
    ``median`` takes the one whose time difference (high minus low) is the median of those
    differences (the lower median for an even count): a typical start. Rule ``largest``
    takes the largest difference: the most striking start, not a typical one. Ties go to
    the earlier set, then the earlier episode.
    """
    if rule not in FIGURE_RULES:
        raise ValueError(f"figure rule must be one of {', '.join(FIGURE_RULES)}, got {rule!r}")
    candidates = []
    for code in SETS:
        a, b = study.outcomes[low][code], study.outcomes[high][code]
        for e in np.flatnonzero(a.scored & b.scored):
            candidates.append((int(b.steps[e] - a.steps[e]), code, int(e)))
    if not candidates:
        raise ValueError(f"no start is scored from by both gamma {low} and gamma {high}: no figure to draw")
    if rule == "largest":
        _, code, episode = min(candidates, key=lambda c: (-c[0], c[1], c[2]))
    else:
        candidates.sort()
        _, code, episode = candidates[(len(candidates) - 1) // 2]
    return code, episode


def record_path(study: GammaStudy, gamma: float, code: int, episode: int) -> Outcomes:
    """Replay entry ``episode`` of set ``code`` for ``gamma`` with its path recorded; the
    result holds that run's episodes only, up to it (index them by ``study.run_of(episode)[1]``).

    The same seeds replay the same episodes, so its steps must be the study's.
    """
    seed = study.eval_seed + SETS.index(code)
    settings = replace(study.settings, gamma=gamma)
    run, local = study.run_of(episode)
    replay = play_outcomes(study.tables[gamma][run], code, local + 1, seed, settings, record=local)
    expected = study.outcomes[gamma][code]
    if replay.steps[local] != expected.steps[episode] or replay.scored[local] != expected.scored[episode]:
        raise RuntimeError(f"gamma {gamma}: the replay of episode {episode} differs from the study's")
    return replay


def _draw_field(ax, field: FieldSpec) -> None:
    outline = np.array([*field.wall_outline(), field.wall_outline()[0]])
    ax.plot(outline[:, 0], outline[:, 1], color="black", linewidth=1.2)
    hw_goal = field.goal_width / 2.0
    for side in Side:
        x = field.goal_line_x(side)
        back = x + side.sign * field.goal_depth
        box = np.array([(x, -hw_goal), (back, -hw_goal), (back, hw_goal), (x, hw_goal)])
        ax.fill(box[:, 0], box[:, 1], color=np.array(side.colour.value) / 255.0, alpha=0.6, linewidth=0)
        depth, half = field.penalty_area_depth, field.penalty_area_width / 2.0
        inner = x - side.sign * depth
        ax.plot([x, inner, inner, x], [-half, -half, half, half], color="grey", linewidth=0.6)
    ax.plot([0.0, 0.0], [-field.half_width, field.half_width], color="grey", linewidth=0.6)
    circle = np.linspace(0.0, 2.0 * math.pi, 100)
    r = field.centre_circle_radius
    ax.plot(r * np.cos(circle), r * np.sin(circle), color="grey", linewidth=0.6)


def _draw_robot(ax, pose: np.ndarray, robot: RobotSpec, **style) -> None:
    hl, hw = robot.length / 2.0, robot.width / 2.0
    corners = np.array([(-hl, -hw), (hl, -hw), (hl, hw), (-hl, hw), (-hl, -hw)])
    c, s = math.cos(pose[2]), math.sin(pose[2])
    xy = corners @ np.array([[c, s], [-s, c]]) + pose[:2]
    ax.plot(xy[:, 0], xy[:, 1], **style)
    ax.plot([pose[0], pose[0] + hl * c], [pose[1], pose[1] + hl * s], **style)  # the heading


def plot_figure6(
    study: GammaStudy,
    path: str | Path,
    rule: str = "median",
    world: World = WORLD,
    robot: RobotSpec = ATTACKER,
) -> Path:
    """Draw the paths of the smallest and the largest gamma from the start :func:`figure_start`
    picks by ``rule`` to ``path`` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    low, high = min(study.gammas), max(study.gammas)
    code, episode = figure_start(study, low, high, rule)
    run, local = study.run_of(episode)
    field = world.field
    ball_colour = np.array(Colour.BALL.value) / 255.0
    fig, axes = plt.subplots(1, 2, figsize=(12.0, 4.2), dpi=120)
    # The paper's (b) is the near-1 gamma ("takes many steps"), (c) the small one.
    for ax, letter, gamma in zip(axes, "bc", (high, low)):
        replay = record_path(study, gamma, code, episode)
        trace = replay.path
        _draw_field(ax, field)
        ax.plot(trace[:, 0], trace[:, 1], color="black", linewidth=1.0, label="robot (centre)")
        ax.plot(trace[:, 6], trace[:, 7], color=ball_colour, linewidth=1.0, linestyle="--", label="ball")
        every = max(1, round(1.0 / STEP_SECONDS))  # the robot's outline once a second
        for row in trace[::every]:
            _draw_robot(ax, row[:6], robot, color="black", linewidth=0.5, alpha=0.35)
        _draw_robot(ax, trace[0, :6], robot, color="tab:blue", linewidth=1.2)
        ax.plot([], [], color="tab:blue", label="robot at the start (grey: once a second)")
        ax.plot(*trace[0, 6:8], "o", color=ball_colour, markersize=5, label="ball at the start")
        shot = int(replay.shot_step[local])
        seconds = replay.steps[local] * STEP_SECONDS
        if shot >= 0:
            ax.plot(*trace[shot, 6:8], "*", color="tab:orange", markersize=13, markeredgecolor="black",
                    label="ball and robot when the shot is settled")  # fmt: skip
            _draw_robot(ax, trace[shot, :6], robot, color="tab:orange", linewidth=1.2)
            distance = replay.shot_distance[local]
            shot_text = f"shot settled at {shot * STEP_SECONDS:.1f} s, {distance:.2f} m from the goal"
        else:
            shot_text = "no settled shot (dribbled in)"
        ax.set_title(f"({letter}) gamma = {gamma}: goal after {seconds:.1f} s\n{shot_text}", fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlim(-field.half_length - field.goal_depth - 0.1, field.half_length + field.goal_depth + 0.1)
        ax.set_ylim(-field.half_width - 0.1, field.half_width + 0.1)
        ax.set_xlabel("x (m), attacking the yellow goal at +x")
        ax.legend(loc="lower left", fontsize=7)
    axes[0].set_ylabel("y (m)")
    why = {
        "median": "the start with the median time difference among those both gammas score from",
        "largest": "the start with the largest time difference among those both gammas score from "
        "(the most striking, not a typical one)",
    }[rule]
    seed = study.eval_seed + SETS.index(code)
    fig.suptitle(
        f"Figure 6 (b)/(c) reproduced: one start for both gammas ({SET_NAMES[code]}, episode {local} "
        f"of start seed {seed}, tables of training seed {study.seeds[run]}),\n{why}",
        fontsize=9,
    )
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    plt.close(fig)
    atomic_write(path, lambda tmp: tmp.write_bytes(buffer.getvalue()))
    return path


def write_csv(frame: pd.DataFrame, path: str | Path) -> Path:
    """The summary as CSV, atomically (a failed write keeps the previous file)."""
    path = Path(path)
    atomic_write(path, lambda tmp: frame.to_csv(tmp, index=False, float_format="%.6g"))
    return path
