"""Why goals happen: every touch, goal and stuck-ball restart of logged matches, explained.

A match log (:class:`robocup97.match.MatchLog`, kept by ``python -m robocup97.tournament
--out DIR --logs``) holds every action, so the match can be re-simulated without its
teams (:func:`trace`: the robots' observation modes are switched to ``truth``, which
draws no random numbers and changes nothing physical; every state hash is checked).
From the trace come four tables, one row per

* **touch** (:data:`TOUCH_COLUMNS`): a robot starting to touch the ball, with where it
  happened in the toucher's attacking frame, how the robot came at the ball and where
  the ball went;
* **goal** (:data:`GOAL_COLUMNS`): the last toucher's last touch, how long before the
  goal, and its *cause*, with the scorer the referee credits beside it
  (:mod:`robocup97.referee`: a deflected shot is the shooter's goal);
* **restart** (:data:`RESTART_COLUMNS`): where the referee found the ball stuck and who
  was pinning it;
* **robot** (:func:`presence_of`): where on the field it spent the match, how far it drove.

A goal's cause is, first match wins:

* ``deflection`` (own goals only): the ball was already heading into the toucher's own
  goal (faster than :data:`HEADING_SPEED`) just before the touch, and another robot had
  touched it last: the toucher only deflected somebody else's shot;
* ``goal line``: the touch came with the ball on the goal line, within
  :data:`GOAL_LINE_DEPTH` of it in front of the mouth: whatever touches a ball there
  can knock it in;
* ``scramble``: at the touch at least :data:`SCRAMBLE_CROWD` other robots were within
  :data:`CROWD_RADIUS` of the ball, within :data:`SCRAMBLE_DISTANCE` of the goal: a
  goal-mouth scramble, real 1997 football;
* ``open``: anything else; for an own goal, the toucher drove the ball into its own
  goal in open play, which no real team did on purpose.

Each is judged at the start of the last toucher's last *possession* (:func:`possession`: its
last contact that began before the goal's step, and the contacts before it that followed
each other within a second with nobody else touching the ball), so a robot that dribbles
the ball from midfield into its own goal scores an ``open`` own goal, not a ``goal
line`` one. (The state recorded for the goal's step is the kick-off that follows it.)

``python -m robocup97.study.forensics DIR`` prints own goals per team, position and cause
per match, how the touches went and where the ball got stuck. All frames are plain
pandas; :func:`analyse` returns them.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import multiprocessing
import sys
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from robocup97.match import MatchLog
from robocup97.study.forensics.trace import (
    AFTER_STEPS,
    CAUSES,
    CROWD_RADIUS,
    GOAL_AREA,
    GOAL_COLUMNS,
    GOAL_LINE_DEPTH,
    HEADING_SPEED,
    POSSESSION_GAP,
    PRESENCE_COLUMNS,
    RESTART_COLUMNS,
    SCRAMBLE_CROWD,
    SCRAMBLE_DISTANCE,
    TOUCH_COLUMNS,
    WALL_MARGIN,
    ZONES,
    Trace,
    goal_table,
    goals_of,
    possession,
    presence_of,
    restarts_of,
    touches_of,
    trace,
)
from robocup97.teams import shipped_teams

__all__ = [
    "AFTER_STEPS", "CAUSES", "CROWD_RADIUS", "GOAL_AREA", "GOAL_COLUMNS", "GOAL_LINE_DEPTH", "HEADING_SPEED",
    "POSSESSION_GAP", "PRESENCE_COLUMNS", "RESTART_COLUMNS", "SCRAMBLE_CROWD", "SCRAMBLE_DISTANCE",
    "TOUCH_COLUMNS", "WALL_MARGIN", "ZONES", "Forensics", "Trace", "analyse", "analyse_log", "compare",
    "goal_table", "goals_of", "main", "possession", "presence_of", "restarts_of", "shipped_positions",
    "totals", "touches_of", "trace",
]  # fmt: skip


@dataclass
class Forensics:
    """The tables over many matches (each row also has ``fixture`` and ``replay``) and the
    matches they came from (``matches``: fixture, replay, home, away team names)."""

    matches: pd.DataFrame
    touches: pd.DataFrame
    goals: pd.DataFrame
    restarts: pd.DataFrame
    presence: pd.DataFrame

    def per_match(self, team_column: str = "team") -> pd.Series:
        """Matches played per team name."""
        return pd.concat([self.matches["home"], self.matches["away"]]).value_counts().rename("matches")

    def own_goals(self, column: str = "last_touch_own_goal") -> pd.DataFrame:
        """Own goals per match played, by team, position and cause (columns: causes and
        all). ``column`` names the convention: the last toucher's own goals (default: what
        physically happened, deflections included), or ``own_goal``, the referee's credit
        (a deflected shot is the shooter's goal), by the scorer's team and position. The
        cause is always the last touch's: what physically put the ball in."""
        own = self.goals.loc[self.goals[column].astype(bool)]
        if column == "own_goal":
            own = own.drop(columns=["team", "position"])
            own = own.rename(columns={"scorer_team": "team", "scorer_position": "position"})
        causes = list(CAUSES)
        table = (
            own.groupby(["team", "position", "cause"]).size().unstack("cause", fill_value=0)
            if len(own)
            else pd.DataFrame(index=pd.MultiIndex.from_tuples([], names=["team", "position"]))
        )
        table = table.reindex(columns=causes, fill_value=0)
        table["all"] = table.sum(axis=1)
        games = self.per_match()
        return table.div(games.reindex(table.index.get_level_values("team")).to_numpy(), axis=0).round(3)

    def goal_causes(self) -> pd.DataFrame:
        """All goals by cause and whether the last toucher defended the goal, as counts and per match."""
        t = self.goals.groupby(["last_touch_own_goal", "cause"]).size().rename("goals").to_frame()
        t["per match"] = (t["goals"] / len(self.matches)).round(3)
        return t

    def touch_summary(self) -> pd.DataFrame:
        """Per team and position: touches per match, and the shares of touches that sent the
        ball towards its own goal (``own %``, ``away from own goal`` not counted) or at the
        opponents' (``target %``), and whose robot came at the ball from the wrong side
        (``wrong side %``: approach angle under 60 degrees, i.e. pushing towards its own goal)."""
        t = self.touches
        g = t.assign(wrong=t["approach"] < 60.0).groupby(["team", "position"])
        games = self.per_match()
        out = pd.DataFrame(
            {
                "touches/match": g.size(),
                "own %": 100 * g["after_own"].mean(),
                "target %": 100 * g["after_target"].mean(),
                "wrong side %": 100 * g["wrong"].mean(),
            }
        )
        out["touches/match"] = (
            out["touches/match"] / games.reindex(out.index.get_level_values("team")).to_numpy()
        )
        return out.round(2)

    def style(self) -> pd.DataFrame:
        """Per team and position, the means per robot and match: touches, metres driven, the
        share of the match spent in each zone and the mean distance from its own goal line."""
        touches = self.touches.groupby(["fixture", "replay", "robot"]).size().rename("touches")
        p = self.presence.join(touches, on=["fixture", "replay", "robot"]).fillna({"touches": 0})
        columns = ["touches", "distance", *(f"{z} %" for z in ZONES), "line distance"]
        return p.groupby(["team", "position"])[columns].mean().round(2)

    def restart_summary(self) -> pd.DataFrame:
        """Stuck-ball restarts per match, by place."""
        t = self.restarts.groupby("place").size().rename("restarts").to_frame()
        t["per match"] = (t["restarts"] / len(self.matches)).round(2)
        t["mean robots near"] = (
            self.restarts.assign(n=self.restarts["home_near"] + self.restarts["away_near"])
            .groupby("place")["n"]
            .mean()
            .round(2)
        )
        return t

    def report(self) -> str:
        """The printed report of ``python -m robocup97.study.forensics``."""
        parts = [
            f"{len(self.matches)} matches, {len(self.goals)} goals "
            f"({int(self.goals['own_goal'].sum())} own goals as credited, "
            f"{int(self.goals['last_touch_own_goal'].sum())} by the last touch), "
            f"{len(self.restarts)} stuck-ball restarts",
            "\nown goals by the last touch, per match played, by team, position and cause:",
            self.own_goals().to_string(),
            "\nown goals as credited (football), per match played:",
            self.own_goals("own_goal").to_string(),
            "\nall goals by cause:",
            self.goal_causes().to_string(),
            "\ntouches by team and position:",
            self.touch_summary().to_string(),
            "\nstyle (per robot and match): touches, metres driven, where it spent the match:",
            self.style().to_string(),
            "\nstuck-ball restarts by place:",
            self.restart_summary().to_string(),
        ]
        return "\n".join(parts)


def shipped_positions() -> dict[str, tuple[str, ...]]:
    """Team name -> the ``positions`` of robots 0-4 of every shipped team that names them
    (a class attribute: no team is built)."""
    import importlib

    out = {}
    for reference in shipped_teams().values():
        module, attr = reference.split(":")
        cls = getattr(importlib.import_module(module), attr)
        if getattr(cls, "positions", None):
            out[cls.name] = tuple(cls.positions)
    return out


def analyse_log(path: str | Path, positions: dict[str, Sequence[str]] | None = None) -> dict[str, Any]:
    """The tables of one logged match, and its teams."""
    log = MatchLog.load(path)
    t = trace(log)
    names = positions if positions is not None else shipped_positions()
    touches = touches_of(t, names)
    return {
        "home": t.teams[0],
        "away": t.teams[1],
        "touches": touches,
        "goals": goals_of(t, touches),
        "restarts": restarts_of(t),
        "presence": presence_of(t, names),
    }


def _key(path: Path) -> tuple[int, int]:
    """(fixture, replay) of a tournament log file name ``fFFFF-rRRRRR.npz``."""
    f, r = path.stem.split("-")
    return int(f[1:]), int(r[1:])


def analyse(paths: str | Path | Iterable[str | Path], workers: int = 1) -> Forensics:
    """:class:`Forensics` of every log under a results folder (``DIR/logs/*.npz``) or of the given
    log files (named ``fFFFF-rRRRRR.npz`` as the tournament writes them, else numbered in order)."""
    if isinstance(paths, str | Path) and Path(paths).is_dir():
        root = Path(paths)
        files = sorted((root / "logs" if (root / "logs").is_dir() else root).glob("*.npz"))
        if not files:
            raise ValueError(
                f"{str(root)!r}: no match logs (*.npz); run the tournament with --out DIR --logs"
            )
    else:
        files = [Path(p) for p in ([paths] if isinstance(paths, str | Path) else paths)]
    keys = []
    for n, f in enumerate(files):
        try:
            keys.append(_key(f))
        except ValueError:
            keys.append((0, n))
    if workers > 1:
        ctx = multiprocessing.get_context("spawn")
        with cf.ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
            parts = list(pool.map(analyse_log, files))
    else:
        parts = [analyse_log(f) for f in files]
    frames: dict[str, list[pd.DataFrame]] = {"touches": [], "goals": [], "restarts": [], "presence": []}
    matches = []
    for (fixture, replay), part in zip(keys, parts, strict=True):
        matches.append({"fixture": fixture, "replay": replay, "home": part["home"], "away": part["away"]})
        for name, rows in frames.items():
            rows.append(part[name].assign(fixture=fixture, replay=replay))
    return Forensics(pd.DataFrame(matches), *(pd.concat(frames[n], ignore_index=True) for n in frames))


def totals(f: Forensics) -> dict[str, float]:
    """Per match: goals, own goals (by the last touch, and as credited), own goals from open
    play, stuck-ball restarts."""
    n = max(len(f.matches), 1)
    own = f.goals.loc[f.goals["last_touch_own_goal"].astype(bool)]
    return {
        "matches": len(f.matches),
        "goals/match": len(f.goals) / n,
        "own goals/match": len(own) / n,
        "credited own goals/match": float(f.goals["own_goal"].sum()) / n,
        "open own goals/match": float((own["cause"] == "open").sum()) / n,
        "restarts/match": len(f.restarts) / n,
    }


def compare(before: Forensics, after: Forensics) -> pd.DataFrame:
    """Own goals per match played, all and from open play, by team and position, side by
    side for two versions of the same matches (same seeds), with the totals per match."""
    columns = {}
    for name, f in (("before", before), ("after", after)):
        own = f.own_goals()
        columns[f"own goals {name}"] = own["all"]
        columns[f"open {name}"] = own["open"]
    table = pd.DataFrame(columns).fillna(0.0)
    t = {name: totals(f) for name, f in (("before", before), ("after", after))}
    for label, key in (("own goals per match", "own goals/match"), ("goals per match", "goals/match"),
                       ("credited own goals per match", "credited own goals/match"),
                       ("restarts per match", "restarts/match")):  # fmt: skip
        row = {f"own goals {n}": t[n][key] for n in t} | {f"open {n}": np.nan for n in t}
        if key == "own goals/match":
            row |= {f"open {n}": t[n]["open own goals/match"] for n in t}
        table.loc[("all matches", label), :] = pd.Series(row)
    return table.round(3)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m robocup97.study.forensics", description=__doc__.split("\n")[0]
    )
    parser.add_argument("folder", help="a results folder written with --out DIR --logs (or a folder of logs)")
    parser.add_argument("--workers", type=int, default=1, help="processes re-simulating the logs")
    parser.add_argument("--csv", metavar="DIR", help="also write touches.csv, goals.csv, restarts.csv here")
    parser.add_argument(
        "--before", metavar="DIR", help="a results folder of the same matches by other teams: compare with it"
    )
    args = parser.parse_args(argv)
    try:
        f = analyse(args.folder, workers=args.workers)
        earlier = analyse(args.before, workers=args.workers) if args.before else None
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f.report())
    if earlier is not None:
        print(f"\nbefore ({args.before}): own goals per match played, by team, position and cause:")
        print(earlier.own_goals().to_string())
        print(f"\nown goals per match played, {args.before} (before) and {args.folder} (after):")
        print(compare(earlier, f).to_string())
    if args.csv:
        out = Path(args.csv)
        out.mkdir(parents=True, exist_ok=True)
        for name in ("matches", "touches", "goals", "restarts", "presence"):
            getattr(f, name).to_csv(out / f"{name}.csv", index=False)
    return 0
