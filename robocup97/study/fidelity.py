"""``python -m robocup97.study.fidelity``: how well the calibrated release replays RoboCup-97 (unseen seeds).

It measures, with the shipped calibration (:mod:`robocup97.calibration`), on a root seed
other than the calibration's:

1. **Table 1 targets** over ``--replays`` (>= 200 for the record) replays: per fixture
   P(1997 result) >= 25 %, the 1997 goal difference inside the simulated central 80 %,
   P(1997 score) >= 8 %; over a Table 1 (five matches) all goals 5.5-8.5, own goals
   20-38 % of all goals, the Trackies' own goals for 1.5-3 and the Trackies goalie's own
   goals at most 0.3. Own goals are counted as the referee credits them, as football does
   (:mod:`robocup97.referee`: a deflected shot that was going in is the shooter's goal);
   the last-touch count is reported beside them. 1997's own record ("two of four goals
   were own goals by USC") was a human's call of who put the ball in, which is the
   football rule; nothing says a keeper's touch of a shot was counted against it.
2. **The paper's cause** (never fitted): the same replays with a clean link give the
   Trackies at least 1.5 times as many goals for, the low end of the 95 % paired bootstrap
   interval of the ratio at least 1.2.
3. **The rest of 1997** (never fitted): the shipped round robin (``--round-robin-replays``,
   >= 100 for the record): RMIT Raiders win at most 15 % of their matches, USC Dreamteam
   lose at most 20 % of theirs (95 % bootstrap intervals over replays), and the Trackies
   and USC (1997's joint champions) are the top two on points.
4. **Styles**: ``--style-replays`` replays of Table 1 are logged and re-simulated
   (:mod:`robocup97.study.forensics`): touches, metres driven and where on the field each
   position spends its time, checked against what each team's docstring says it does
   (:data:`STYLE_CHECKS`).

With ``--before`` the Table 1 replays are also played with every knob at its prior (the
hand-set values before calibration) for the before/after figures (``--before-replays N``
plays N replays of them instead, fewer when time is short); ``--before-from DIR``
draws a Table 1 results folder beside them (an earlier release's, say). ``--docs DIR`` draws
one figure per fixture into ``DIR/fidelity/`` and rewrites the generated part of
``DIR/fidelity.md`` (between its ``fidelity:begin``/``fidelity:end`` markers); ``--plot
PNG`` draws the calibrated Table 1 summary (as ``python -m robocup97.tournament --plot``).
Everything is seeded: the same command gives the same numbers.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from robocup97 import calibration
from robocup97.atomic import atomic_write_text
from robocup97.study import forensics
from robocup97.study.calibrate import TARGETS, SettingsPlay
from robocup97.study.figures import draw_figures
from robocup97.tournament import format_frame, run
from robocup97.tournament import plot as plot_summary
from robocup97.tournament.store import read_tables

#: The root seed of the report (the calibration fits with :data:`robocup97.study.calibrate.FIT_SEED`;
#: 1997 was the report seed of the release before the goal-credit rule, and the seed the
#: mechanism work looked at is 2024, so the record uses a seed neither saw).
REPORT_SEED = 2027
#: Per-fixture targets: P(1997 result) and P(1997 score) at least these, and the 1997 goal
#: difference inside this central share of the simulated ones.
P_RESULT, P_SCORE, CENTRAL = 0.25, 0.08, 0.80
#: The Trackies goalie's own goals per Table 1 (five matches) at most this (1997: none known).
GOALIE_OWN_GOALS = 0.3
#: The paper's cause: clean link / 1997 link goals for at least this, the interval's low end
#: at least :data:`CLEAN_LOW`.
CLEAN_RATIO, CLEAN_LOW = 1.5, 1.2
#: The round robin: RMIT win at most, USC lose at most this share of their matches; these
#: teams are the top two on points.
RMIT_WIN, USC_LOSE = 0.15, 0.20
TOP_TWO = ("Trackies", "USC Dreamteam")
#: Bootstrap resamples of every interval.
RESAMPLES = 2000
#: The markers of the generated part of docs/fidelity.md.
BEGIN, END = "<!-- fidelity:begin -->", "<!-- fidelity:end -->"


# --- checks ---------------------------------------------------------------------------------


@dataclass
class Check:
    """One measured target: what, the value, its interval (if any), the target, passed."""

    name: str
    value: float
    target: str
    passed: bool
    low: float = math.nan
    high: float = math.nan
    fmt: str = "{:.2f}"

    def as_dict(self) -> dict[str, Any]:
        """Plain Python values (numpy's bools and floats are not JSON)."""
        return {
            "name": self.name,
            "value": float(self.value),
            "target": self.target,
            "passed": bool(self.passed),
            "low": float(self.low),
            "high": float(self.high),
        }

    def row(self) -> dict[str, str]:
        interval = (
            "" if math.isnan(self.low) else f" [{self.fmt.format(self.low)}, {self.fmt.format(self.high)}]"
        )
        return {
            "check": self.name,
            "measured": self.fmt.format(self.value) + interval,
            "target": self.target,
            "met": "yes" if self.passed else "**no**",
        }


def _rng(seed: int, stream: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(2**31 + stream,)))


def _bootstrap(values: np.ndarray, statistic: Callable[[np.ndarray], float], rng: np.random.Generator):
    """95 % percentile-bootstrap interval of ``statistic`` over the rows of ``values``."""
    n = len(values)
    stats = np.array([statistic(values[rng.integers(0, n, n)]) for _ in range(RESAMPLES)])
    stats = stats[np.isfinite(stats)]
    lo, hi = np.quantile(stats, [0.025, 0.975]) if len(stats) else (math.nan, math.nan)
    return float(lo), float(hi)


def fixture_checks(res: Any) -> tuple[list[Check], pd.DataFrame]:
    """Section 1's per-fixture and aggregate checks of a Table 1 run, and a per-fixture table."""
    checks, rows = [], []
    m = res.matches
    for f in res.schedule.fixtures:
        p = f.played_1997
        if p is None:
            continue
        fm = m[m["fixture"] == f.index]
        gf, ga = fm["home_goals"].to_numpy(int), fm["away_goals"].to_numpy(int)
        gd = gf - ga
        actual = p.home_goals - p.away_goals
        result = np.where(gd > 0, "W", np.where(gd < 0, "L", "D"))
        p_result = float((result == p.result).mean())
        p_score = float(((gf == p.home_goals) & (ga == p.away_goals)).mean())
        lo, hi = np.quantile(gd, [(1 - CENTRAL) / 2, (1 + CENTRAL) / 2])
        name = f"{f.away} ({p.score})"
        central = f"{100 * CENTRAL:.0f} %"
        checks += [
            Check(
                f"{name}: P(1997 result)",
                100 * p_result,
                f">= {100 * P_RESULT:.0f} %",
                p_result >= P_RESULT,
                fmt="{:.0f} %",
            ),
            Check(
                f"{name}: 1997 goal difference {actual:+d} in the central {central}",
                actual,
                f"[{lo:+.0f}, {hi:+.0f}]",
                lo <= actual <= hi,
                fmt="{:+.0f}",
            ),
            Check(
                f"{name}: P(1997 score)",
                100 * p_score,
                f">= {100 * P_SCORE:.0f} %",
                p_score >= P_SCORE,
                fmt="{:.0f} %",
            ),
        ]
        rows.append(
            {
                "fixture": f"{f.date:%d %b} {f.stage}" if f.date else f.stage,
                "opponent": str(fm["away_name"].iloc[0]) if len(fm) else f.away,
                "1997": p.score,
                "W/D/L %": "/".join(f"{100 * float((result == r).mean()):.0f}" for r in "WDL"),
                "goals for": f"{gf.mean():.2f}",
                "against": f"{ga.mean():.2f}",
                "P(1997 result) %": f"{100 * p_result:.0f}",
                "P(1997 score) %": f"{100 * p_score:.0f}",
                f"GD central {central}": f"[{lo:+.0f}, {hi:+.0f}]",
            }
        )
    return checks + aggregate_checks(res), pd.DataFrame(rows)


def goalie_own_goals(res: Any, column: str = "own_goal") -> pd.Series:
    """The home team's goalie's own goals per replay (``column``: ``own_goal``, the referee's
    credit, or ``last_touch_own_goal`` with the robot in ``last_touch``)."""
    robot = "robot" if column == "own_goal" else "last_touch"
    r, e = res.robots, res.events
    goalies = r.loc[(r["side"] == "home") & (r["role"] == "goalie")]
    keys = pd.MultiIndex.from_arrays([goalies["fixture"], goalies["replay"], goalies["robot"].astype(str)])
    goals = e.loc[(e["kind"] == "goal") & e[column].astype(bool)]
    mine = pd.MultiIndex.from_arrays([goals["fixture"], goals["replay"], goals[robot].astype(str)]).isin(keys)
    counts = goals.loc[mine].groupby("replay").size()
    return counts.reindex(sorted(res.matches["replay"].unique()), fill_value=0)


def aggregate_checks(res: Any) -> list[Check]:
    """The aggregates of a Table 1 (five matches), per replay then the mean over replays, with
    the calibration's bands (:data:`robocup97.study.calibrate.TARGETS`). Own goals are
    counted as the referee credits them (football's rule, :mod:`robocup97.referee`); the
    last-touch count is reported beside them, unjudged."""
    m = res.matches
    per = m.groupby("replay").agg(
        goals=("home_goals", "sum"),
        against=("away_goals", "sum"),
        own_for=("home_own_goals", "sum"),
        own_against=("away_own_goals", "sum"),
        touch_for=("home_own_goals_last_touch", "sum"),
        touch_against=("away_own_goals_last_touch", "sum"),
    )
    goals = (per["goals"] + per["against"]).to_numpy(float)
    rng = _rng(res.root_seed, 1)

    def share_of(own: np.ndarray) -> tuple[float, float, float]:
        both = np.stack([own, goals], axis=1)
        lo, hi = _bootstrap(both, lambda v: v[:, 0].sum() / v[:, 1].sum() if v[:, 1].sum() else math.nan, rng)
        return (own.sum() / goals.sum() if goals.sum() else math.nan), lo, hi

    def band(label: str, name: str, value: float, lo: float, hi: float, scale: float = 1.0) -> Check:
        low, high = TARGETS[name]
        target = f"{scale * low:g}-{scale * high:g}" + (" %" if scale != 1.0 else "")
        fmt = "{:.0f} %" if scale != 1.0 else "{:.2f}"
        return Check(label, scale * value, target, low <= value <= high, scale * lo, scale * hi, fmt)

    share, s_lo, s_hi = share_of((per["own_for"] + per["own_against"]).to_numpy(float))
    touch, t_lo, t_hi = share_of((per["touch_for"] + per["touch_against"]).to_numpy(float))
    own_for = per["own_for"].to_numpy(float)
    keeper = goalie_own_goals(res).to_numpy(float)
    keeper_touch = goalie_own_goals(res, "last_touch_own_goal").to_numpy(float)
    checks = [
        band("all goals, per five matches", "goals", goals.mean(), *_bootstrap(goals, np.mean, rng)),
        band("own goals, share of all goals (as credited)", "own goal share", share, s_lo, s_hi, 100.0),
        Check("own goal share by the last touch (not judged)", 100 * touch, "-", True, 100 * t_lo, 100 * t_hi,
              "{:.0f} %"),
        band("the Trackies' own goals for, per five matches", "Trackies own goals for", own_for.mean(),
             *_bootstrap(own_for, np.mean, rng)),
        Check(
            "the Trackies goalie's own goals, per five matches",
            keeper.mean(),
            f"<= {GOALIE_OWN_GOALS:g}",
            keeper.mean() <= GOALIE_OWN_GOALS,
            *_bootstrap(keeper, np.mean, rng),
        ),
        Check("the Trackies goalie's own goals by the last touch (not judged)", keeper_touch.mean(), "-",
              True, *_bootstrap(keeper_touch, np.mean, rng)),
    ]  # fmt: skip
    return checks


def clean_check(noisy: Any, clean: Any) -> Check:
    """Section 2: the Trackies' goals for with a clean link over a noisy one, paired by replay."""
    a = noisy.matches.groupby("replay")["home_goals"].sum()
    b = clean.matches.groupby("replay")["home_goals"].sum().reindex(a.index)
    pairs = np.stack([a.to_numpy(float), b.to_numpy(float)], axis=1)

    def ratio(v: np.ndarray) -> float:
        return v[:, 1].sum() / v[:, 0].sum() if v[:, 0].sum() else math.nan

    value = ratio(pairs)
    lo, hi = _bootstrap(pairs, ratio, _rng(noisy.root_seed, 2))
    return Check(
        "the paper's cause: Trackies' goals for, clean link / 1997 link",
        value,
        f">= {CLEAN_RATIO:g}, interval's low end >= {CLEAN_LOW:g}",
        value >= CLEAN_RATIO and lo >= CLEAN_LOW,
        lo,
        hi,
        "{:.2f}",
    )


def league_checks(res: Any) -> tuple[list[Check], pd.DataFrame]:
    """Section 3: RMIT's win share and USC's loss share over a round robin, by replay."""
    m = res.matches
    rows = []
    for side in ("home", "away"):
        won = np.where(side == "home", m["result"] == "W", m["result"] == "L")
        lost = np.where(side == "home", m["result"] == "L", m["result"] == "W")
        rows.append(
            pd.DataFrame(
                {"team": m[f"{side}_name"].astype(str), "replay": m["replay"], "won": won, "lost": lost}
            )
        )
    per_team = pd.concat(rows, ignore_index=True)
    checks = []
    rng = _rng(res.root_seed, 3)
    for team, what, limit in (("RMIT Raiders", "won", RMIT_WIN), ("USC Dreamteam", "lost", USC_LOSE)):
        t = per_team[per_team["team"] == team]
        if t.empty:
            continue
        by_replay = t.groupby("replay")[what].agg(["sum", "size"]).to_numpy(float)
        share = by_replay[:, 0].sum() / by_replay[:, 1].sum()
        lo, hi = _bootstrap(by_replay, lambda v: v[:, 0].sum() / v[:, 1].sum(), rng)
        checks.append(
            Check(
                f"{team}: share of their matches {what}",
                100 * share,
                f"<= {100 * limit:.0f} %",
                share <= limit,
                100 * lo,
                100 * hi,
                "{:.0f} %",
            )
        )
    table = res.standings()  # best first, one row a team, its name in the "team" column
    top = {str(t) for t in table["team"].iloc[:2]}
    checks.append(
        Check(
            f"{' and '.join(TOP_TWO)} in the top two on points",
            len(top & set(TOP_TWO)),
            "2 of 2",
            top == set(TOP_TWO),
            fmt="{:.0f} of 2",
        )
    )
    return checks, table


#: What each team's docstring says it does, as checks on :meth:`Forensics.style` (team,
#: position, column, low, high): the goalkeepers keep their goal area, the defenders their
#: half, the forwards play the ball.
STYLE_CHECKS: tuple[tuple[str, str, str, float, float], ...] = (
    ("Trackies", "goalie", "own goal area %", 80.0, 100.0),
    ("Trackies", "attacker", "touches", 10.0, math.inf),
    ("USC Dreamteam", "keeper", "own goal area %", 60.0, 100.0),
    ("USC Dreamteam", "forward", "touches", 30.0, math.inf),
    ("RMIT Raiders", "keeper", "own goal area %", 60.0, 100.0),
    ("RMIT Raiders", "swarmer", "touches", 30.0, math.inf),
    ("UTTORI United", "keeper", "own goal area %", 60.0, 100.0),
    ("UTTORI United", "defender", "opponents' half %", 0.0, 25.0),
    ("UTTORI United", "attacker", "touches", 30.0, math.inf),
    ("The Spirit of Bolivia", "forward", "touches", 30.0, math.inf),
)


def style_checks(style: pd.DataFrame) -> list[Check]:
    """:data:`STYLE_CHECKS` on a :meth:`robocup97.study.forensics.Forensics.style` table."""
    out = []
    for team, position, column, lo, hi in STYLE_CHECKS:
        if (team, position) not in style.index:
            continue
        v = float(style.loc[(team, position), column])
        target = f">= {lo:g}" if math.isinf(hi) else f"<= {hi:g}" if lo <= 0 else f"{lo:g}-{hi:g}"
        out.append(Check(f"{team} {position}: {column} per robot and match", v, target, lo <= v <= hi))
    return out


# --- the report --------------------------------------------------------------------------------


@dataclass
class Report:
    """Everything the command measured."""

    seed: int
    replays: int
    checks: dict[str, list[Check]] = field(default_factory=dict)
    tables: dict[str, pd.DataFrame] = field(default_factory=dict)
    figures: list[Path] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def markdown(self) -> str:
        parts = [f"Root seed {self.seed}; " + "; ".join(self.notes) + "."]
        for section, checks in self.checks.items():
            if not checks:
                continue
            parts.append(f"\n**{section}**\n")
            parts.append(format_frame(pd.DataFrame([c.row() for c in checks]), "markdown"))
        for name, table in self.tables.items():
            parts.append(f"\n**{name}**\n")
            shown = table if isinstance(table.index, pd.RangeIndex) else table.reset_index()
            parts.append(format_frame(shown, "markdown"))
        return "\n".join(parts) + "\n"

    def as_dict(self) -> dict[str, Any]:
        return {
            "seed": self.seed,
            "replays": self.replays,
            "notes": self.notes,
            "checks": {s: [c.as_dict() for c in cs] for s, cs in self.checks.items()},
        }


def measure(
    replays: int = 200,
    seed: int = REPORT_SEED,
    round_robin_replays: int = 100,
    style_replays: int = 2,
    before: bool = False,
    before_replays: int | None = None,
    before_from: str | Path | None = None,
    workers: int = 1,
    scheduler: Any = None,
    out: str | Path | None = None,
    match_seconds: float | None = None,
    docs: str | Path | None = None,
    plot: str | Path | None = None,
    progress: Callable[[str], None] | None = None,
) -> Report:
    """Run the report (module docstring); ``out``: a folder for the runs' results (resumable).

    ``before_replays``: replays of the priors' Table 1 (default ``replays``; given, it implies
    ``before``)."""
    if before_replays is not None and (
        isinstance(before_replays, bool) or not isinstance(before_replays, int) or before_replays < 1
    ):
        raise ValueError(f"before_replays must be an int >= 1, got {before_replays!r}")
    say = progress or (lambda text: None)
    fitted = calibration.read(calibration.data_path()) if calibration.data_path().is_file() else {}
    fit_seed = fitted.get("fit", {}).get("seed")
    if fit_seed is not None and int(fit_seed) == seed:
        raise ValueError(f"seed {seed} is the calibration's own root seed; report with another one")
    root = Path(out) if out else None
    common = {"workers": workers, "scheduler": scheduler, "match_seconds": match_seconds}

    def folder(name: str) -> Path | None:
        return None if root is None else root / name

    report = Report(seed, replays)
    report.notes.append(
        f"{replays} replays of Table 1"
        + (f" of {match_seconds:g} s matches" if match_seconds else "")
        + (
            f"; calibration fitted with root seed {fit_seed}"
            if fit_seed is not None
            else "; no calibration file"
        )
    )
    say(f"Table 1, {replays} replays")
    after = run("robocup97", replays=replays, seed=seed, out=folder("table1"), **common)
    checks, table = fixture_checks(after)
    report.checks["Table 1 (section 3 targets)"] = checks
    report.tables["Table 1, calibrated"] = table
    if plot is not None:
        plot_summary(after, plot)
    runs = {"after": after}
    if before or before_replays is not None:
        n_before = replays if before_replays is None else before_replays
        say(f"Table 1 with every knob at its prior, {n_before} replays")
        runs = {
            "before": run(
                "robocup97",
                replays=n_before,
                seed=seed,
                out=folder("table1-priors"),
                play=SettingsPlay.of(calibration.priors()),
                **common,
            ),
            **runs,
        }
        report.tables["Table 1, knobs at their priors"] = fixture_checks(runs["before"])[1]
        report.notes.append(f"'before': every knob at its prior (replays of Table 1: {n_before})")
    if before_from is not None:
        from types import SimpleNamespace

        earlier = read_tables(before_from)["matches"]
        label = f"before ({Path(before_from).name})"
        runs = {label: SimpleNamespace(matches=earlier), **runs}
        report.notes.append(f"'{label}': the Table 1 results folder {before_from}")
    say("Table 1 with a clean link")
    clean = run("robocup97", replays=replays, seed=seed, out=folder("table1-clean"), noise="clean", **common)
    report.checks["Checks the calibration never saw"] = [clean_check(after, clean)]
    if round_robin_replays:
        say(f"round robin, {round_robin_replays} replays")
        league = run(
            "round_robin", replays=round_robin_replays, seed=seed, out=folder("round-robin"), **common
        )
        checks, standings = league_checks(league)
        report.checks["Checks the calibration never saw"] += checks
        report.tables[f"Round robin standings ({round_robin_replays} replays)"] = standings
        report.notes.append(f"{round_robin_replays} replays of the round robin")
    if style_replays:
        say(f"styles: {style_replays} logged replays of Table 1")
        import tempfile

        logs = folder("style") or Path(tempfile.mkdtemp(prefix="robocup97-fidelity-"))
        run("robocup97", replays=style_replays, seed=seed, out=logs, logs=True, **common)
        style = forensics.analyse(logs, workers=workers).style()
        report.checks["Styles"] = style_checks(style)
        report.tables[f"Styles ({style_replays} replays of Table 1, per robot and match)"] = style
        report.notes.append(f"styles from {style_replays} logged replays")
    if docs is not None:
        report.figures = draw_figures(runs, Path(docs) / "fidelity")
    return report


def update_doc(doc: Path, report: Report) -> None:
    """Rewrite the generated part of ``doc`` (between :data:`BEGIN` and :data:`END`)."""
    text = doc.read_text(encoding="utf-8") if doc.is_file() else f"{BEGIN}\n{END}\n"
    if BEGIN not in text or END not in text:
        raise ValueError(f"{str(doc)!r}: no {BEGIN} ... {END} block to rewrite")
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    figures = "\n".join(f"![{p.stem}]({p.relative_to(doc.parent).as_posix()})" for p in report.figures)
    body = report.markdown() + ("\n" + figures + "\n" if figures else "")
    atomic_write_text(doc, head + BEGIN + "\n" + body + END + tail)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m robocup97.study.fidelity", description=__doc__.split("\n")[0])
    p.add_argument("--replays", type=int, default=200, help="replays of Table 1 (default 200)")
    p.add_argument("--seed", type=int, default=REPORT_SEED, help=f"root seed (default {REPORT_SEED})")
    p.add_argument(
        "--round-robin-replays", type=int, default=100, help="replays of the round robin (0: skip)"
    )
    p.add_argument(
        "--style-replays", type=int, default=2, help="logged replays for the style checks (0: skip)"
    )
    p.add_argument("--before", action="store_true", help="also play Table 1 with the knobs at their priors")
    p.add_argument(
        "--before-replays",
        type=int,
        metavar="N",
        help="replays of --before (default: --replays; implies --before)",
    )
    p.add_argument(
        "--before-from", metavar="DIR", help="also draw this Table 1 results folder (an earlier release, say)"
    )
    p.add_argument("--workers", type=int, default=2, help="local worker processes (default 2)")
    p.add_argument("--scheduler", help="a Dask scheduler address instead of local workers")
    p.add_argument("--out", help="folder for the runs' results (resumable)")
    p.add_argument("--match-seconds", type=float, help="shorter matches, for trying the command out")
    p.add_argument("--docs", help="draw the figures into DOCS/fidelity/ and rewrite DOCS/fidelity.md's block")
    p.add_argument("--json", help="also write the checks as JSON here")
    p.add_argument("--plot", help="also draw the calibrated Table 1 summary (the tournament's --plot) here")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        report = measure(
            replays=args.replays,
            seed=args.seed,
            round_robin_replays=args.round_robin_replays,
            style_replays=args.style_replays,
            before=args.before,
            before_replays=args.before_replays,
            before_from=args.before_from,
            workers=args.workers,
            scheduler=args.scheduler,
            out=args.out,
            match_seconds=args.match_seconds,
            docs=args.docs,
            plot=args.plot,
            progress=lambda text: print(text, file=sys.stderr, flush=True),
        )
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(report.markdown())
    if args.docs:
        update_doc(Path(args.docs) / "fidelity.md", report)
    if args.json:
        Path(args.json).write_text(json.dumps(report.as_dict(), indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
