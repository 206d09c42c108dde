"""A finished run and its views: :class:`TournamentResult`, the paper's Table 1 shape, the
per-fixture summary over replays, the league standings, and the text forms the command prints.
"""

from __future__ import annotations

import datetime as dt
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from robocup97.tournament.results import SIDES
from robocup97.tournament.schedule import Fixture, Schedule

#: Bootstrap resamples of each summary interval.
BOOTSTRAP_RESAMPLES = 2000
#: spawn_key component of the summary's bootstrap generator (apart from any match seed's replay index).
SUMMARY_STREAM = 2**32


@dataclass
class TournamentResult:
    """A finished run: the schedule, the three tables and the views printed by the CLI."""

    schedule: Schedule
    root_seed: int
    replays: int
    matches: pd.DataFrame
    events: pd.DataFrame
    robots: pd.DataFrame
    out: Path | None = None
    #: Matches played by this call (the rest came from the results folder).
    played: int = 0
    elapsed: float = 0.0
    extra: dict[str, Any] = field(default_factory=dict)

    def table1(self, replay: int = 0) -> pd.DataFrame:
        """One replay of the schedule in the shape of the paper's Table 1 (home team first)."""
        return table1(self, replay)

    def summary(self) -> pd.DataFrame:
        """Per fixture over all replays: W/D/L %, goals for/against with 95% intervals, own goals, 1997."""
        return summary(self)

    def standings(self) -> pd.DataFrame:
        """The league table over every match played: points, goals, forfeits per team."""
        return standings(self)


def _fixture(res: TournamentResult, index: int) -> Fixture:
    return res.schedule.fixtures[index]


def _date_text(d: dt.date | None) -> str:
    return f"{d.day} {d.strftime('%B')}" if d else ""


def scorers(events: pd.DataFrame, teams: tuple[str, str]) -> str:
    """Goal scorers of one match: ``12' Trackies 3`` per goal (minute, scorer's team, robot number).

    An own goal names the robot that put the ball into its own goal, marked ``(own goal)``.
    """
    parts = []
    for e in events[events["kind"] == "goal"].itertuples():
        robot = str(e.robot) if isinstance(e.robot, str) else "?"
        side, _, number = robot.partition("_")
        scorer_team = teams[SIDES.index(side)] if side in SIDES else "?"
        parts.append(f"{e.minute}' {scorer_team} {number}" + (" (own goal)" if e.own_goal else ""))
    return ", ".join(parts)


RESULT_WORDS = {"W": "win", "D": "draw", "L": "loss"}


def table1(res: TournamentResult, replay: int = 0) -> pd.DataFrame:
    """The paper's Table 1 shape, home team first: date, stage, opponent, simulated and 1997 scores
    and results, the simulated goal scorers (own goals marked) and any forfeit.

    Columns with nothing to show (no dates, no 1997 results in the schedule) are left out.
    """
    m = res.matches[res.matches["replay"] == replay]
    rows = []
    for row in m.itertuples():
        f = _fixture(res, int(row.fixture))
        ev = res.events[(res.events["fixture"] == row.fixture) & (res.events["replay"] == replay)]
        names = (str(row.home_name), str(row.away_name))
        p = f.played_1997
        own_1997 = []
        if p and p.home_own_goals:
            own_1997.append(f"{p.home_own_goals} own goal{'s' * (p.home_own_goals > 1)} by {names[1]}")
        if p and p.away_own_goals:
            own_1997.append(f"{p.away_own_goals} own goal{'s' * (p.away_own_goals > 1)} by {names[0]}")
        rows.append(
            {
                "date": _date_text(f.date),
                "stage": f.stage,
                "team": names[0],
                "opponent": names[1],
                "simulated": f"{row.home_goals}-{row.away_goals}",
                "result": RESULT_WORDS[row.result],
                "1997": p.score if p else "",
                "1997 result": RESULT_WORDS[p.result] if p else "",
                "1997 own goals": ", ".join(own_1997),
                "simulated scorers": scorers(ev, names) or "-",
                "forfeit": ""
                if row.forfeit == "none"
                else f"{row.forfeit} ({row.home_status}/{row.away_status})",
            }
        )
    table = pd.DataFrame(rows)
    keep = [
        c for c in table.columns if c in ("team", "opponent", "simulated", "result") or (table[c] != "").any()
    ]
    if any(f.played_1997 for f in res.schedule.fixtures):
        keep = [c for c in table.columns if c in keep or c.startswith("1997")]
    return table[keep]


def _interval(values: np.ndarray, rng: np.random.Generator) -> tuple[float, float, float]:
    """Mean and its 95% percentile-bootstrap interval (NaN bounds for fewer than two values).

    A bootstrap, not a normal interval: goal counts are small, skewed integers, and a
    normal interval of a mean of 0s and 1s would reach below zero.
    """
    n = len(values)
    mean = float(values.mean()) if n else math.nan
    if n < 2:
        return mean, math.nan, math.nan
    means = values[rng.integers(0, n, size=(BOOTSTRAP_RESAMPLES, n))].mean(axis=1)
    lo, hi = np.quantile(means, [0.025, 0.975])
    return mean, float(lo), float(hi)


def summary(res: TournamentResult) -> pd.DataFrame:
    """Per fixture over the replays, from the home team's side, and where the 1997 result falls.

    Columns: ``win %``/``draw %``/``loss %`` (after the forfeit rule); ``goals for`` and
    ``goals against`` (means) with ``gf lo95``/``gf hi95``, ``ga lo95``/``ga hi95`` (95%
    percentile-bootstrap intervals of the mean, resampled with a generator seeded from the
    root seed and the fixture, so a summary is reproducible); ``own-goal share`` (own goals
    over all goals of the fixture); ``forfeits`` (matches with a forfeit); and, for a
    fixture with a 1997 result, ``1997`` (its score), ``p_1997_result`` (share of replays
    with the 1997 W/D/L), ``p_1997_score`` (with the 1997 score) and ``gd_1997_percentile``
    (mid-rank percentile of the 1997 goal difference among the simulated ones: 50 = typical
    of the simulation, near 0 or 100 = rare in it, one way or the other).
    """
    rows = []
    for f in res.schedule.fixtures:
        m = res.matches[res.matches["fixture"] == f.index]
        rng = np.random.default_rng(
            np.random.SeedSequence(res.root_seed, spawn_key=(f.index, SUMMARY_STREAM))
        )
        gf = m["home_goals"].to_numpy(dtype=float)
        ga = m["away_goals"].to_numpy(dtype=float)
        n = len(m)
        gf_mean, gf_lo, gf_hi = _interval(gf, rng)
        ga_mean, ga_lo, ga_hi = _interval(ga, rng)
        goals = gf.sum() + ga.sum()
        own = float(m["home_own_goals"].sum() + m["away_own_goals"].sum())
        names = (str(m["home_name"].iloc[0]), str(m["away_name"].iloc[0])) if n else (f.home, f.away)
        row = {
            "fixture": f.index,
            "date": _date_text(f.date),
            "stage": f.stage,
            "team": names[0],
            "opponent": names[1],
            "replays": n,
            "win %": 100.0 * float((m["result"] == "W").mean()) if n else math.nan,
            "draw %": 100.0 * float((m["result"] == "D").mean()) if n else math.nan,
            "loss %": 100.0 * float((m["result"] == "L").mean()) if n else math.nan,
            "goals for": gf_mean,
            "gf lo95": gf_lo,
            "gf hi95": gf_hi,
            "goals against": ga_mean,
            "ga lo95": ga_lo,
            "ga hi95": ga_hi,
            "own-goal share": own / goals if goals else math.nan,
            "forfeits": int((m["forfeit"] != "none").sum()),
            "1997": "",
            "p_1997_result": math.nan,
            "p_1997_score": math.nan,
            "gd_1997_percentile": math.nan,
        }
        p = f.played_1997
        if p is not None and n:
            gd = gf - ga
            actual = p.home_goals - p.away_goals
            row |= {
                "1997": p.score,
                "p_1997_result": float((m["result"] == p.result).mean()),
                "p_1997_score": float(((gf == p.home_goals) & (ga == p.away_goals)).mean()),
                "gd_1997_percentile": 100.0 * float(((gd < actual).sum() + 0.5 * (gd == actual).sum()) / n),
            }
        rows.append(row)
    return pd.DataFrame(rows)


#: League points for a win and a draw (the three-point rule; FIFA's since 1994).
POINTS_WIN, POINTS_DRAW = 3, 1


def standings(res: TournamentResult) -> pd.DataFrame:
    """One row per team over every match of every replay, best first.

    ``played``, ``won``/``drawn``/``lost`` (after the forfeit rule), ``goals_for``,
    ``goals_against``, ``goal_diff``, ``points`` (3 a win, 1 a draw), ``points_per_match``,
    ``forfeits`` (matches the team forfeited). Sorted by points, goal difference, goals for,
    then name.
    """
    m = res.matches
    sides = []
    for side, other, win in (("home", "away", "W"), ("away", "home", "L")):
        lose = "L" if win == "W" else "W"
        sides.append(
            pd.DataFrame(
                {
                    "team": m[f"{side}_name"].astype(str).to_numpy(),
                    # A match both sides forfeit is lost by both (match room's forfeit rule).
                    "won": ((m["result"] == win) & (m["forfeit"] != "both")).to_numpy(),
                    "drawn": (m["result"] == "D").to_numpy(),
                    "lost": ((m["result"] == lose) | (m["forfeit"] == "both")).to_numpy(),
                    "goals_for": m[f"{side}_goals"].astype(int).to_numpy(),
                    "goals_against": m[f"{other}_goals"].astype(int).to_numpy(),
                    "forfeits": m["forfeit"].isin([side, "both"]).to_numpy(),
                }
            )
        )
    rows = pd.concat(sides, ignore_index=True)
    table = rows.groupby("team", sort=False).agg(
        played=("won", "size"),
        won=("won", "sum"),
        drawn=("drawn", "sum"),
        lost=("lost", "sum"),
        goals_for=("goals_for", "sum"),
        goals_against=("goals_against", "sum"),
        forfeits=("forfeits", "sum"),
    )
    table = table.astype("int64")
    table["goal_diff"] = table["goals_for"] - table["goals_against"]
    table["points"] = POINTS_WIN * table["won"] + POINTS_DRAW * table["drawn"]
    table["points_per_match"] = table["points"] / table["played"]
    table = table.reset_index().sort_values(
        ["points", "goal_diff", "goals_for", "team"], ascending=[False, False, False, True], kind="stable"
    )
    columns = [
        "team",
        "played",
        "won",
        "drawn",
        "lost",
        "goals_for",
        "goals_against",
        "goal_diff",
        "points",
        "points_per_match",
        "forfeits",
    ]
    return table[columns].reset_index(drop=True)


def summary_view(summary_frame: pd.DataFrame) -> pd.DataFrame:
    """The summary for reading: intervals as ``0.40 [0.20, 0.65]``, percentages rounded."""
    s = summary_frame

    def ci(mean: str, lo: str, hi: str) -> pd.Series:
        return pd.Series(
            [
                f"{m:.2f}" + ("" if pd.isna(a) else f" [{a:.2f}, {b:.2f}]")
                for m, a, b in zip(s[mean], s[lo], s[hi], strict=True)
            ]
        )

    view = pd.DataFrame(
        {
            "date": s["date"],
            "stage": s["stage"],
            "team": s["team"],  # the home team: in a league it changes from row to row
            "opponent": s["opponent"],
            "n": s["replays"],
            "W/D/L %": [
                f"{w:.0f}/{d:.0f}/{lo:.0f}"
                for w, d, lo in zip(s["win %"], s["draw %"], s["loss %"], strict=True)
            ],
            "goals for [95%]": ci("goals for", "gf lo95", "gf hi95"),
            "against [95%]": ci("goals against", "ga lo95", "ga hi95"),
            "own goals %": [("" if pd.isna(v) else f"{100 * v:.0f}") for v in s["own-goal share"]],
            "forfeits": s["forfeits"],
            "1997": s["1997"],
            "P(1997 result) %": [("" if pd.isna(v) else f"{100 * v:.0f}") for v in s["p_1997_result"]],
            "P(1997 score) %": [("" if pd.isna(v) else f"{100 * v:.0f}") for v in s["p_1997_score"]],
            "1997 GD percentile": [("" if pd.isna(v) else f"{v:.0f}") for v in s["gd_1997_percentile"]],
        }
    )
    keep = [c for c in view.columns if not (view[c].astype(str) == "").all()]
    return view[keep]


def result_of_score(score: str) -> str:
    """W / D / L of a ``"home-away"`` score, from the home team's side."""
    home, away = (int(g) for g in score.split("-"))
    return "W" if home > away else "L" if home < away else "D"


def format_frame(df: pd.DataFrame, fmt: str) -> str:
    """``text`` (aligned columns), ``markdown`` (a pipe table), ``csv`` or ``json`` (records)."""
    if fmt == "csv":
        return df.to_csv(index=False)
    if fmt == "json":
        return df.to_json(orient="records", indent=1)
    shown = df.copy()
    for col in shown.columns:
        if pd.api.types.is_float_dtype(shown[col]):
            shown[col] = shown[col].map(lambda v: "" if pd.isna(v) else f"{v:.2f}")
    if fmt == "markdown":
        cells = [
            [str(c) for c in shown.columns],
            *[[str(v) for v in r] for r in shown.itertuples(index=False)],
        ]
        head = "| " + " | ".join(cells[0]) + " |"
        rule = "|" + "|".join("---" for _ in cells[0]) + "|"
        body = ["| " + " | ".join(c.replace("|", "\\|") for c in r) + " |" for r in cells[1:]]
        return "\n".join([head, rule, *body])
    if fmt == "text":
        return shown.to_string(index=False)
    raise ValueError(f"unknown format {fmt!r}; expected one of text, markdown, csv, json")


FORMATS = ("text", "markdown", "csv", "json")
