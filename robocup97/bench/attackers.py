"""Attackers benchmark: do the learned Trackies attackers score in a full match?

The Trackies (four learned attackers and their goalie) play ten-minute matches on a
clean link against the Lone Keeper (one rule-based goalie, the other four robots
standing still at their kick-off spots), one match per seed; the figure is the
Trackies' goals a match, mean and 95 % t-interval over the seeds, beside the own goals
and the goals against, for the team as shipped, with shooting only, and with the
shooting table alone (no search reflex: what the shipped table was selected on), and
``trackies_plus`` (attackers that play only what they learnt, :mod:`robocup97.learning.plus`;
target: its interval's lower end >= 2 goals a match too). This is an
example command with a target (at least 3 goals a match on average over 10 seeds), not
a speed benchmark and not a test.
``python -m robocup97.bench attackers [--quick]``.
"""

from __future__ import annotations

import math
import statistics
import time
from typing import TYPE_CHECKING

from robocup97.learning.evaluate import t95
from robocup97.match import play_match

if TYPE_CHECKING:
    from robocup97.learning.qtable import QTable
    from robocup97.teams import Team

#: Seeds of the benchmark's matches (never used to train, select or calibrate anything).
SEEDS = tuple(range(1000, 1010))
#: Seeds of the matches that select the shipped shooter (``python -m robocup97.train ship``).
VALIDATION_SEEDS = tuple(range(500, 504))
TARGET_GOALS = 3.0


def attacker_goals(
    seeds: tuple[int, ...] = SEEDS,
    match_seconds: float | None = None,
    trackies: str | Team = "trackies",
) -> list[dict]:
    """One row per match: seed, Trackies goals (their own scoring), own goals for them, goals against.

    ``trackies``: the home side (a registry name or a :class:`~robocup97.teams.Team`).
    """
    from robocup97.referee import MatchRules

    rules = MatchRules() if match_seconds is None else MatchRules(match_seconds=match_seconds)
    rows = []
    for seed in seeds:
        result = play_match(trackies, "lone_keeper", seed=seed, noise="clean", rules=rules)
        goals = [e for e in result.events if e.kind == "goal"]
        rows.append(
            {
                "seed": seed,
                "scored": sum(e.team == "home" and not e.own_goal for e in goals),
                "own_goals_for": sum(e.team == "home" and e.own_goal for e in goals),
                "against": sum(e.team == "away" for e in goals),
                "scorers": sorted({e.robot for e in goals if e.team == "home" and not e.own_goal}),
                "wall_s": result.wall_time,
            }
        )
    return rows


def match_score(table: QTable, seeds: tuple[int, ...] = VALIDATION_SEEDS) -> float:
    """Mean goals a match of four attackers shooting with ``table`` (a shooting
    :class:`~robocup97.learning.qtable.QTable`), in this benchmark's matches on ``seeds``."""
    import tempfile
    from pathlib import Path

    from robocup97_teams.trackies import SHOOT_TABLE, Trackies

    from robocup97.learning.qtable import save_table

    with tempfile.TemporaryDirectory(prefix="robocup97-select-") as folder:
        save_table(table, Path(folder) / SHOOT_TABLE)
        # The table alone, as it was learnt: no avoiding table and no search reflex.
        team = Trackies(data=folder, avoid_table=None, search_after=None)
    return statistics.fmean(row["scored"] for row in attacker_goals(seeds, trackies=team))


def goals_summary(rows: list[dict]) -> tuple[float, float, float]:
    """Mean goals scored a match over ``rows`` (of :func:`attacker_goals`) and its 95 % t interval."""
    scored = [row["scored"] for row in rows]
    mean, n = statistics.fmean(scored), len(scored)
    half = t95(n) * statistics.stdev(scored) / math.sqrt(n) if n > 1 else math.nan
    return mean, mean - half, mean + half


def run(quick: bool = False) -> None:
    from robocup97_teams.trackies import Trackies

    seeds = SEEDS[:2] if quick else SEEDS
    minutes = (120.0 if quick else 600.0) / 60.0
    # The 1997 configuration (shooting, and shoot-and-avoid while a robot is in view), then
    # section 4's shooter alone: the standing robots are "opponents" to the avoiding table.
    configurations = (
        ("trackies_plus: learned attackers, no reflex", "trackies_plus"),
        ("as shipped", "trackies"),
        ("shooting only", Trackies(avoid_table=None)),
        ("the shooting table alone, no search", Trackies(avoid_table=None, search_after=None)),
    )
    for label, team in configurations:
        start = time.perf_counter()
        rows = attacker_goals(seeds, match_seconds=60.0 * minutes, trackies=team)
        for row in rows:
            print(
                f"  seed {row['seed']}: Trackies scored {row['scored']} "
                f"(own goals for {row['own_goals_for']}, against {row['against']}), "
                f"scorers {', '.join(row['scorers']) or '-'}"
            )
        mean, lo, hi = goals_summary(rows)
        print(
            f"Trackies ({label}) v Lone Keeper, clean link, {len(rows)} matches of {minutes:g} min: "
            f"{mean:.2f} goals a match [95 % CI {lo:.2f}, {hi:.2f}] "
            f"(target >= {TARGET_GOALS:g} a 10-min match); {time.perf_counter() - start:.0f} s"
        )
