"""The views of a run: Table 1, the summary over replays, the standings.

The runs play their fake matches in this process (``isolate=False``): the views, not the
match processes, are under test here.
"""

from __future__ import annotations

import fakeplay
import numpy as np
import pytest
from conftest import no_team_check

from robocup97.tournament import format_frame, run, schedule, summary_view


def test_table1_has_the_1997_column_and_marks_own_goals(short_schedule):
    res = run(short_schedule, seed=2, play=fakeplay.fake_play, isolate=False)
    t = res.table1()
    assert len(t) == 5
    assert t["1997"].tolist() == ["1-0", "2-2", "1-0", "0-0", "0-1"]
    assert t["date"].tolist()[0] == "25 August"
    assert t["1997 own goals"].tolist()[1] == "2 own goals by usc_dreamteam"  # fake teams keep their refs
    sims = [tuple(map(int, s.split("-"))) for s in t["simulated"]]
    assert sims == list(zip(res.matches["home_goals"], res.matches["away_goals"], strict=True))
    goals = res.events[res.events["kind"] == "goal"]
    assert sum(s.count("'") for s in t["simulated scorers"]) == len(goals)
    assert sum(s.count("(own goal)") for s in t["simulated scorers"]) == int(goals["own_goal"].sum())


def test_summary_over_replays(short_schedule):
    res = run(short_schedule, replays=12, seed=4, play=fakeplay.fake_play, isolate=False)
    s = res.summary()
    assert len(s) == 5 and (s["replays"] == 12).all()
    assert np.allclose(s["win %"] + s["draw %"] + s["loss %"], 100.0)
    assert (s["gf lo95"] <= s["goals for"]).all() and (s["goals for"] <= s["gf hi95"]).all()
    m = res.matches[res.matches["fixture"] == 1]
    assert s.loc[1, "goals for"] == pytest.approx(m["home_goals"].mean())
    assert s.loc[1, "p_1997_score"] == pytest.approx(((m["home_goals"] == 2) & (m["away_goals"] == 2)).mean())
    # The 1997 goal difference's mid-rank among the replays' (ties count half): from where it
    # would be inserted in the sorted differences, before and after its equals.
    for f, actual in enumerate([1, 0, 1, 0, -1]):  # 1997: 1-0, 2-2, 1-0, 0-0, 0-1
        fm = res.matches[res.matches["fixture"] == f]
        gd = np.sort((fm["home_goals"] - fm["away_goals"]).to_numpy())
        below, up_to = np.searchsorted(gd, actual, "left"), np.searchsorted(gd, actual, "right")
        assert s.loc[f, "gd_1997_percentile"] == pytest.approx(100 * (below + up_to) / 2 / len(gd)), f
    assert s["gd_1997_percentile"].nunique() > 1


def test_standings_apply_the_forfeit_rule_and_the_three_point_win():
    s = schedule.parse(
        '[tournament]\nname="t"\n[settings]\nmatch_seconds=2.0\n[round_robin]\nteams=["a","crasher","b"]\nlegs=2\n',
        team_check=no_team_check,
    )
    res = run(s, replays=3, seed=8, play=fakeplay.fake_play, isolate=False)
    table = res.standings().set_index("team")
    assert table.loc["crasher", "forfeits"] == 12 and table.loc["crasher", "lost"] == 12  # 4 fixtures x 3
    assert table.loc["crasher", "points"] == 0
    assert (table["played"] == 12).all()
    assert (table["won"] + table["drawn"] + table["lost"] == table["played"]).all()
    assert (table["points"] == 3 * table["won"] + table["drawn"]).all()
    m = res.matches
    a_goals = m.loc[m["home"] == "a", "home_goals"].sum() + m.loc[m["away"] == "a", "away_goals"].sum()
    assert table.loc["a", "goals_for"] == a_goals
    assert list(table["points"]) == sorted(table["points"], reverse=True)


def test_league_summaries_name_the_home_team_of_every_fixture():
    league = schedule.parse(
        '[tournament]\nname="t"\n[settings]\nmatch_seconds=2.0\n[round_robin]\nteams=["a","b","bolivia"]\n',
        team_check=no_team_check,
    )
    view = summary_view(run(league, replays=3, seed=1, play=fakeplay.fake_play, isolate=False).summary())
    pairs = [["a", "b"], ["a", "bolivia"], ["b", "bolivia"]]
    assert [list(p) for p in zip(view["team"], view["opponent"], strict=True)] == pairs
    text = format_frame(view, "text").splitlines()
    assert [line.split()[2:4] for line in text[1:]] == pairs  # "round robin" is two words
    markdown = format_frame(view, "markdown").splitlines()
    assert markdown[0].startswith("| stage | team | opponent | n |")
    assert [row.split(" | ")[1:3] for row in markdown[2:]] == pairs
