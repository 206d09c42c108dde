"""The learned attackers' goals in full matches: the Trackies against the Lone Keeper.

The Trackies (four learned attackers and their goalie) play pymunk matches on a clean
link against the Lone Keeper (one rule-based goalie, the other four robots standing
still at their kick-off spots), one match per seed. Two tools read it:
``python -m robocup97.bench attackers`` (the goals a ten-minute match, against a target)
and ``python -m robocup97.train ship`` (:func:`match_score` selects the shipped shooter on
:data:`VALIDATION_SEEDS`, which the benchmark's :data:`SEEDS` never meet).
"""

from __future__ import annotations

import math
import statistics
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

from robocup97_teams.trackies import SHOOT_TABLE, Trackies

from robocup97.learning.evaluate import t95
from robocup97.learning.qtable import save_table
from robocup97.match import play_match
from robocup97.referee import MatchRules

if TYPE_CHECKING:
    from robocup97.learning.qtable import QTable
    from robocup97.teams import Team

#: Seeds of ``bench attackers``' matches (never used to train, select or calibrate anything).
SEEDS = tuple(range(1000, 1010))
#: Seeds of the matches that select the shipped shooter (``python -m robocup97.train ship``).
VALIDATION_SEEDS = tuple(range(500, 504))


def attacker_goals(
    seeds: tuple[int, ...] = SEEDS,
    match_seconds: float | None = None,
    trackies: str | Team = "trackies",
) -> list[dict]:
    """One row per match: seed, Trackies goals (their own scoring), own goals for them, goals against.

    ``trackies``: the home side (a registry name or a :class:`~robocup97.teams.Team`).
    """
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
    :class:`~robocup97.learning.qtable.QTable`), in these matches on ``seeds``."""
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
