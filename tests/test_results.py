"""The results tables: typed, sorted, and their dtypes as documented."""

from __future__ import annotations

import pandas as pd
import pytest

from robocup97 import results
from robocup97.tournament.store import ResultsFolder


def make_record(fixture, replay, **kw):
    rec = {
        "fixture": fixture,
        "replay": replay,
        "seed": 7,
        "home": "a",
        "away": "b",
        "date": "1997-08-25",
        "stage": "final",
        "home_goals": 2,
        "away_goals": 1,
        "home_own_goals": 1,
        "away_own_goals": 0,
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
    assert e.loc[e["kind"] == "goal", "team"].tolist() == ["a"] * 3
    assert e["side"].isna().sum() == 3  # full time belongs to no team
    assert r["dropout"].iloc[0] == pytest.approx(0.1)
    assert len(r) == 30
    folder = ResultsFolder(tmp_path)
    folder.write_tables(t)
    back = results.read_tables(tmp_path)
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


def test_the_moved_store_names_are_importable_where_the_docs_name_them():
    from robocup97 import atomic
    from robocup97.results import ResultsFolder, ResultsFolderError, atomic_write_text, read_tables
    from robocup97.tournament import store

    assert (ResultsFolder, ResultsFolderError, read_tables) == (
        store.ResultsFolder,
        store.ResultsFolderError,
        store.read_tables,
    )
    assert atomic_write_text is atomic.atomic_write_text
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        results.nothing  # noqa: B018
