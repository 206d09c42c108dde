"""The runner's machinery (seeds, workers, Dask, resume, forfeits, views) on the fake match player."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import fakeplay
import numpy as np
import pandas as pd
import pytest
from conftest import HERE, no_team_check

from robocup97 import results, schedule
from robocup97.tournament import match_seed, run


def _same(a, b):
    pd.testing.assert_frame_equal(results.reproducible(a.matches), results.reproducible(b.matches))
    pd.testing.assert_frame_equal(a.events, b.events)
    pd.testing.assert_frame_equal(a.robots, b.robots)


def test_match_seeds_come_from_seedsequence_keyed_by_fixture_and_replay():
    expected = np.random.SeedSequence(5, spawn_key=(3, 2)).generate_state(1, dtype=np.uint64)[0] >> np.uint64(
        1
    )
    assert match_seed(5, 3, 2) == int(expected)
    seeds = {match_seed(5, f, r) for f in range(5) for r in range(20)}
    assert len(seeds) == 100 and all(0 <= s < 2**63 for s in seeds)


def test_tables_identical_with_one_and_two_workers(short_schedule):
    one = run(short_schedule, replays=3, seed=11, workers=1, play=fakeplay.fake_play)
    two = run(short_schedule, replays=3, seed=11, workers=2, play=fakeplay.fake_play)
    _same(one, two)
    assert len(one.matches) == 15 and one.played == 15
    other = run(short_schedule, replays=3, seed=12, play=fakeplay.fake_play)
    assert not one.matches["seed"].equals(other.matches["seed"])


def test_tables_identical_on_a_local_dask_cluster(short_schedule):
    distributed = pytest.importorskip("distributed")
    local = run(short_schedule, replays=2, seed=3, play=fakeplay.fake_play)
    # Threads in this process, but the client talks to the scheduler over TCP on loopback,
    # as it would to a remote cluster.
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=False,
        protocol="tcp",
        host="127.0.0.1",
        dashboard_address=None,
    ) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        on_dask = run(
            short_schedule, replays=2, seed=3, scheduler=cluster.scheduler_address, play=fakeplay.fake_play
        )
    _same(local, on_dask)


def test_a_crashing_team_forfeits_and_the_tournament_goes_on():
    s = schedule.parse(
        '[tournament]\nname="t"\n[settings]\nmatch_seconds=2.0\n[round_robin]\nteams=["a","crasher","b"]\n',
        team_check=no_team_check,
    )
    res = run(s, play=fakeplay.fake_play)
    m = res.matches.set_index(["home", "away"])
    assert len(res.matches) == 3
    crashed = m.loc[("a", "crasher")]
    assert crashed["forfeit"] == "both" and crashed["home_status"] == "ERROR"
    assert "crasher's act raised" in crashed["error"]
    assert m.loc[("a", "b"), "forfeit"] == "none"
    assert res.summary()["forfeits"].tolist() == [1, 0, 1]  # (a, crasher), (a, b), (crasher, b)


def test_table1_has_the_1997_column_and_marks_own_goals(short_schedule):
    res = run(short_schedule, seed=2, play=fakeplay.fake_play)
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
    res = run(short_schedule, replays=12, seed=4, play=fakeplay.fake_play)
    s = res.summary()
    assert len(s) == 5 and (s["replays"] == 12).all()
    assert np.allclose(s["win %"] + s["draw %"] + s["loss %"], 100.0)
    assert (s["gf lo95"] <= s["goals for"]).all() and (s["goals for"] <= s["gf hi95"]).all()
    m = res.matches[res.matches["fixture"] == 1]
    assert s.loc[1, "goals for"] == pytest.approx(m["home_goals"].mean())
    assert s.loc[1, "p_1997_score"] == pytest.approx(((m["home_goals"] == 2) & (m["away_goals"] == 2)).mean())
    assert s["gd_1997_percentile"].min() >= 0 and s["gd_1997_percentile"].max() <= 100


def test_out_folder_tables_manifest_and_noop_resume(tmp_path, short_schedule):
    res = run(short_schedule, replays=2, seed=9, out=tmp_path, play=fakeplay.fake_play, command=["x"])
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert manifest["root_seed"] == 9 and manifest["command"] == ["x"]
    assert [m["seed"] for m in manifest["matches"]] == [
        match_seed(9, f, r) for r in range(2) for f in range(5)
    ]
    assert manifest["versions"]["numpy"] == np.__version__
    assert manifest["settings"]["match_seconds"] == 4.0
    back = results.read_tables(tmp_path)
    pd.testing.assert_frame_equal(back["matches"], res.matches)
    assert pd.read_csv(tmp_path / "events.csv").shape[0] == len(res.events)
    again = run(short_schedule, replays=2, seed=9, out=tmp_path, play=fakeplay.fake_play)
    assert again.played == 0
    _same(res, again)
    more = run(short_schedule, replays=3, seed=9, out=tmp_path, play=fakeplay.fake_play)
    assert more.played == 5 and len(more.matches) == 15
    with pytest.raises(results.ResultsFolderError, match="root_seed"):
        run(short_schedule, replays=2, seed=10, out=tmp_path, play=fakeplay.fake_play)


KILLABLE = """
import sys
sys.path.insert(0, {here!r})
import fakeplay
from conftest import no_team_check
from robocup97 import schedule
from robocup97.tournament import run
s = schedule.load("robocup97", team_check=no_team_check).with_settings(match_seconds=4.0)
run(s, replays=4, seed=21, workers=2, out={out!r}, play=fakeplay.slow_fake_play)
"""


def test_resume_after_sigkill_finishes_only_what_is_missing(tmp_path, short_schedule):
    out = tmp_path / "killed"
    code = KILLABLE.format(here=str(HERE), out=str(out))
    proc = subprocess.Popen([sys.executable, "-c", code], start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while len(list((out / "records").glob("f*.json"))) < 4:
            assert proc.poll() is None, "the run ended before it could be killed"
            assert time.monotonic() < deadline, "the run made no progress"
            time.sleep(0.05)
        os.killpg(proc.pid, signal.SIGKILL)  # the run and its worker processes, mid-way
    finally:
        proc.wait()
    done_before = len(list((out / "records").glob("f*.json")))
    assert 4 <= done_before < 20
    assert not (out / "matches.parquet").exists()
    resumed = run(short_schedule, replays=4, seed=21, out=out, play=fakeplay.fake_play)
    assert resumed.played == 20 - done_before
    uninterrupted = run(short_schedule, replays=4, seed=21, play=fakeplay.fake_play)
    _same(resumed, uninterrupted)
    assert not resumed.matches.duplicated(["fixture", "replay"]).any()
    _same(resumed, type(resumed)(resumed.schedule, 21, 4, **results.read_tables(out)))


def test_bad_arguments_are_refused(short_schedule):
    for kw in ({"replays": 0}, {"seed": -1}, {"workers": 0}, {"seed": "abc"}):
        with pytest.raises(ValueError, match=next(iter(kw))):
            run(short_schedule, play=fakeplay.fake_play, **kw)
    with pytest.raises(ValueError, match="out folder"):
        run(short_schedule, logs=True, play=fakeplay.fake_play)


def test_plot_writes_a_png(tmp_path, short_schedule):
    from robocup97.tournament import plot

    res = run(short_schedule, replays=3, seed=1, play=fakeplay.fake_play)
    path = tmp_path / "results.png"
    fig = plot(res, path)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    labels = {t.get_text() for t in fig.axes[0].get_yticklabels()}
    assert len(fig.axes) == 2 and "25 August, preliminary\nrmit_raiders" in labels and len(labels) == 5


def test_standings_apply_the_forfeit_rule_and_the_three_point_win():
    s = schedule.parse(
        '[tournament]\nname="t"\n[settings]\nmatch_seconds=2.0\n[round_robin]\nteams=["a","crasher","b"]\nlegs=2\n',
        team_check=no_team_check,
    )
    res = run(s, replays=3, seed=8, play=fakeplay.fake_play)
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
