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

import time

from robocup97_teams.trackies import Trackies

from robocup97.study.attackers import SEEDS, attacker_goals, goals_summary

TARGET_GOALS = 3.0


def run(quick: bool = False) -> None:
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
