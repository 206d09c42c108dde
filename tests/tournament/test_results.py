"""The results tables: typed, sorted, and their dtypes as documented."""

from __future__ import annotations

import re
from pathlib import Path

import pandas as pd
import pytest

from robocup97.tournament import results
from robocup97.tournament.store import ResultsFolder, read_tables


def make_record(fixture, replay, **kw):
    rec = {
        "format": results.RECORD_FORMAT,
        "fixture": fixture,
        "replay": replay,
        "seed": 7,
        "home": "a",
        "away": "b",
        "home_name": "A",
        "away_name": "B",
        "home_marks": [],
        "away_marks": ["truth"],
        "date": "1997-08-25",
        "stage": "final",
        "home_goals": 2,
        "away_goals": 1,
        "home_own_goals": 1,
        "away_own_goals": 0,
        "home_own_goals_last_touch": 1,
        "away_own_goals_last_touch": 0,
        "home_status": "OK",
        "away_status": "OK",
        "forfeit": "none",
        "error": None,
        "home_dropout": 0.1,
        "away_dropout": 0.0,
        "steps": 90,
        "wall_time": 0.5,
        "events": [
            {"step": 10, "time": 61.0, "kind": "goal", "team": "home", "robot": "away_2", "own_goal": True},
            {"step": 90, "time": 3.0, "kind": "full_time", "team": None, "robot": None, "own_goal": False},
        ],
        "robots": [
            {
                "robot": f"{s}_{k}",
                "role": "attacker",
                "distance": 1.0,
                "touches": 2,
                "shots": 0,
                "frames_corrupted": 9,
            }
            for s in ("home", "away")
            for k in range(5)
        ],
    }
    return rec | kw


def test_tables_are_typed_sorted_and_survive_parquet(tmp_path):
    recs = [
        make_record(1, 0),
        make_record(0, 1),
        make_record(0, 0, forfeit="away", away_status="ERROR", home_goals=0),
    ]
    t = results.tables(recs, teams=("a", "b", "c"), stages=("final",))
    m, e, r = t["matches"], t["events"], t["robots"]
    assert list(m.columns) == list(results.MATCH_COLUMNS)
    assert list(e.columns) == list(results.EVENT_COLUMNS)
    assert list(r.columns) == list(results.ROBOT_COLUMNS)
    assert list(zip(m["fixture"], m["replay"], strict=True)) == [(0, 0), (0, 1), (1, 0)]
    assert m["result"].tolist() == ["W", "W", "W"]  # the away forfeit wins it for home, 0-1 or not
    assert list(m["home"].cat.categories) == ["a", "b", "c"]
    assert str(m["home_goals"].dtype) == "int16" and str(m["seed"].dtype) == "int64"
    assert e.loc[e["kind"] == "goal", "minute"].tolist() == [2, 2, 2]
    assert e.loc[e["kind"] == "goal", "team"].tolist() == ["A"] * 3  # the team's own name
    assert e.loc[e["kind"] == "goal", "team_spec"].tolist() == ["a"] * 3  # its reference as written
    assert r["team"].tolist() == (["A"] * 5 + ["B"] * 5) * 3 and set(r["team_spec"]) == {"a", "b"}
    assert e["side"].isna().sum() == 3  # full time belongs to no team
    assert r["dropout"].iloc[0] == pytest.approx(0.1)
    assert len(r) == 30
    folder = ResultsFolder(tmp_path)
    folder.write_tables(t)
    back = read_tables(tmp_path)
    for name in t:
        pd.testing.assert_frame_equal(back[name], t[name])
        assert (tmp_path / f"{name}.csv").exists()


def test_every_column_has_its_documented_dtype():
    t = results.tables([make_record(0, 0), make_record(1, 0)], teams=("a", "b"), stages=("final",))
    empty = results.tables([], teams=("a", "b"), stages=("final",))
    for frames in (t, empty):
        for name, columns in results.TABLES.items():
            got = {c: str(frames[name][c].dtype) for c in frames[name].columns}
            assert got == {c: d for c, (d, _) in columns.items()}, name


def test_the_tables_reader_is_on_the_tournament_face_and_results_re_exports_nothing():
    # The results module is below the store (the store imports it); it names no store name.
    import robocup97.tournament
    from robocup97.tournament import store

    assert robocup97.tournament.read_tables is store.read_tables
    for moved in ("read_tables", "ResultsFolder", "atomic_write_text"):
        assert not hasattr(results, moved), moved


def test_home_and_away_names_share_one_category_set():
    t = results.tables(
        [make_record(0, 0), make_record(1, 0, home="b", away="a", home_name="B", away_name="A")],
        teams=("a", "b"),
        stages=("final",),
    )
    m = t["matches"]
    assert list(m["home_name"].cat.categories) == list(m["away_name"].cat.categories) == ["A", "B"]
    assert list(t["robots"]["team"].cat.categories) == ["A", "B"]
    assert (m["home_name"].iloc[1] == m["away_name"].iloc[0]) and (m["home_name"] != m["away_name"]).all()


def test_own_goals_are_credited_to_the_side_they_count_for():
    # One home goal that away_2 put into its own goal, one ordinary away goal.
    events = [
        {"step": 10, "time": 1.0, "kind": "goal", "team": "home", "robot": "away_2", "own_goal": True},
        {"step": 20, "time": 2.0, "kind": "goal", "team": "away", "robot": "away_1", "own_goal": False},
    ]
    rec = make_record(0, 0, home_goals=1, away_goals=1, home_own_goals=1, away_own_goals=0, events=events)
    m = results.tables([rec], teams=("a", "b"), stages=("final",))["matches"]
    assert (m["home_own_goals"].iloc[0], m["away_own_goals"].iloc[0]) == (1, 0)
    rec = make_record(0, 0, home_goals=0, away_goals=2, home_own_goals=0, away_own_goals=2, events=[])
    m = results.tables([rec], teams=("a", "b"), stages=("final",))["matches"]
    assert (m["home_own_goals"].iloc[0], m["away_own_goals"].iloc[0]) == (0, 2)


DOCS = Path(__file__).resolve().parents[2] / "docs" / "tournament.md"


def _documented(table: str) -> dict[str, tuple[str, str]]:
    """The column table under ``**table**`` in docs/tournament.md: column -> (dtype, meaning)."""
    text = DOCS.read_text(encoding="utf-8").split(f"**{table}**", 1)[1]
    rows = re.findall(r"^\| `(\w+)` \| ([\w\[\]]+) \| (.*) \|$", text.split("\n\n", 2)[1], flags=re.M)
    return {name: (dtype, meaning) for name, dtype, meaning in rows}


@pytest.mark.parametrize("table", list(results.TABLES))
def test_the_docs_list_every_column_with_its_dtype_and_meaning(table):
    assert _documented(table) == results.TABLES[table]
