"""A match task's seed and its record."""

from __future__ import annotations

from types import SimpleNamespace

import fakeplay
import numpy as np

from robocup97.referee import Event
from robocup97.tournament import MatchTask, match_seed, play_task, run


def test_match_seeds_come_from_seedsequence_keyed_by_fixture_and_replay():
    expected = np.random.SeedSequence(5, spawn_key=(3, 2)).generate_state(1, dtype=np.uint64)[0] >> np.uint64(
        1
    )
    assert match_seed(5, 3, 2) == int(expected)
    seeds = {match_seed(5, f, r) for f in range(5) for r in range(20)}
    assert len(seeds) == 100 and all(0 <= s < 2**63 for s in seeds)


def _goal(step, team, robot, own_goal):
    return Event(
        step, step / 30, "goal", team, robot, own_goal, last_touch=robot, last_touch_own_goal=own_goal
    )


def test_a_record_credits_own_goals_to_the_side_they_count_for(short_schedule):
    events = [
        _goal(10, "home", "away_2", True),  # away_2 put it into the away goal: a home goal
        _goal(20, "home", "home_1", False),
        _goal(30, "away", "away_3", False),
    ]
    result = SimpleNamespace(
        home="A", away="B", home_goals=2, away_goals=1, home_status="OK", away_status="OK", forfeit=None,
        error=None, events=events, robots=[], steps=90, wall_time=0.1, log=None,
    )  # fmt: skip
    task = MatchTask(0, 0, 7, "a", "b", short_schedule.settings)
    rec = play_task(task, play=lambda t: result)
    assert (rec["home_own_goals"], rec["away_own_goals"]) == (1, 0)
    assert (rec["home"], rec["home_name"], rec["away"], rec["away_name"]) == ("a", "A", "b", "B")


def test_own_goal_columns_agree_with_the_goal_events(short_schedule):
    res = run(short_schedule, replays=12, seed=3, play=fakeplay.fake_play)
    own = res.events[res.events["own_goal"]].groupby(["fixture", "replay", "side"], observed=True).size()
    assert own.sum() > 5  # the fake player scores own goals one time in five
    for row in res.matches.itertuples():
        for side in ("home", "away"):
            assert getattr(row, f"{side}_own_goals") == own.get((row.fixture, row.replay, side), 0)
