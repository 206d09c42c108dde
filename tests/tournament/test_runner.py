"""The run on the fake match player: seeds, workers, Dask, resume after SIGKILL, forfeits, arguments."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import fakeplay
import pytest
from conftest import HERE, no_team_check, same_tables

from robocup97 import results, schedule
from robocup97.tournament import run


def test_tables_identical_with_one_and_two_workers(short_schedule):
    one = run(short_schedule, replays=3, seed=11, workers=1, play=fakeplay.fake_play)
    two = run(short_schedule, replays=3, seed=11, workers=2, play=fakeplay.fake_play)
    same_tables(one, two)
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
    same_tables(local, on_dask)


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
    same_tables(resumed, uninterrupted)
    assert not resumed.matches.duplicated(["fixture", "replay"]).any()
    same_tables(resumed, type(resumed)(resumed.schedule, 21, 4, **results.read_tables(out)))


def test_bad_arguments_are_refused(short_schedule):
    for kw in ({"replays": 0}, {"seed": -1}, {"workers": 0}, {"seed": "abc"}):
        with pytest.raises(ValueError, match=next(iter(kw))):
            run(short_schedule, play=fakeplay.fake_play, **kw)
    with pytest.raises(ValueError, match="out folder"):
        run(short_schedule, logs=True, play=fakeplay.fake_play)
