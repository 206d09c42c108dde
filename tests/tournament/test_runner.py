"""The run on the fake match player: seeds, workers, Dask, resume after SIGKILL, forfeits, arguments."""

from __future__ import annotations

import errno
import os
import signal
import subprocess
import sys
import time

import fakeplay
import pytest
from conftest import HERE, no_team_check, same_tables

from robocup97.atomic import atomic_write
from robocup97.tournament import read_tables, run, schedule
from robocup97.tournament.runner import RunStopped
from robocup97.tournament.store import ResultsFolder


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
from robocup97.tournament import schedule
from robocup97.atomic import atomic_write
from robocup97.tournament import run
from robocup97.tournament.runner import RunStopped
from robocup97.tournament.store import ResultsFolder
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
    same_tables(resumed, type(resumed)(resumed.schedule, 21, 4, **read_tables(out)))
    # The matches played on resume were saved, not only tabled: nothing is left to play.
    assert len(list((out / "records").glob("f*.json"))) == 20
    assert run(short_schedule, replays=4, seed=21, out=out, play=fakeplay.fake_play).played == 0


def test_bad_arguments_are_refused(short_schedule):
    for kw in ({"replays": 0}, {"seed": -1}, {"workers": 0}, {"seed": "abc"}):
        with pytest.raises(ValueError, match=next(iter(kw))):
            run(short_schedule, play=fakeplay.fake_play, **kw)
    with pytest.raises(ValueError, match="out folder"):
        run(short_schedule, logs=True, play=fakeplay.fake_play)


def _saved(out) -> set[str]:
    return {p.name for p in (out / "records").iterdir()}


def _full_disk_after(count, monkeypatch):
    """From the (count + 1)-th record on, writing a record fails as on a full disk, mid-write."""
    written = []
    real = ResultsFolder.save_record

    def save_record(self, record):
        if len(written) >= count:

            def fill(tmp):
                tmp.write_text('{"fixture": ')
                raise OSError(errno.ENOSPC, "No space left on device")

            atomic_write(self.record_path(record["fixture"], record["replay"]), fill)
        written.append(record)
        real(self, record)

    monkeypatch.setattr(ResultsFolder, "save_record", save_record)


def test_a_full_disk_stops_the_run_and_keeps_what_was_saved(tmp_path, short_schedule, monkeypatch):
    # In this process: the parent writes the records, whichever process played the match.
    _full_disk_after(3, monkeypatch)
    with pytest.raises(RunStopped) as caught:
        run(short_schedule, replays=2, seed=5, out=tmp_path, play=fakeplay.fake_play, isolate=False)
    assert str(caught.value) == (
        f"could not write {tmp_path}/records/f0003-r00000.json (OSError: No space left on device); "
        f"3 of 10 matches are saved in {tmp_path}: run the same command again to play the rest"
    )
    assert _saved(tmp_path) == {"f0000-r00000.json", "f0001-r00000.json", "f0002-r00000.json"}  # no temp file
    monkeypatch.undo()  # space freed
    resumed = run(short_schedule, replays=2, seed=5, out=tmp_path, play=fakeplay.fake_play, isolate=False)
    assert resumed.played == 7
    same_tables(resumed, run(short_schedule, replays=2, seed=5, play=fakeplay.fake_play, isolate=False))


def test_tables_that_cannot_be_written_leave_every_record_saved(tmp_path, short_schedule, monkeypatch):
    def no_space(self, frames):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(ResultsFolder, "write_tables", no_space)
    with pytest.raises(RunStopped, match=r"the tables could not be written .*; 10 of 10 matches are saved"):
        run(short_schedule, replays=2, seed=5, out=tmp_path, play=fakeplay.fake_play, isolate=False)
    monkeypatch.undo()
    again = run(short_schedule, replays=2, seed=5, out=tmp_path, play=fakeplay.fake_play, isolate=False)
    assert again.played == 0 and read_tables(tmp_path)["matches"].shape[0] == 10


def test_a_worker_that_dies_stops_the_run_and_keeps_what_was_saved(tmp_path, short_schedule):
    with pytest.raises(
        RunStopped, match="a match process died while playing fixture 1 replay 1: it was killed by SIGKILL"
    ) as caught:
        run(short_schedule, replays=2, seed=5, workers=2, out=tmp_path, play=fakeplay.dying_play)
    saved = _saved(tmp_path)
    assert f"{len(saved)} of 10 matches are saved in {tmp_path}" in str(caught.value)
    assert "f0001-r00001.json" not in saved and all(n.startswith("f") for n in saved)
    resumed = run(short_schedule, replays=2, seed=5, out=tmp_path, play=fakeplay.fake_play)
    assert resumed.played == 10 - len(saved)
    same_tables(resumed, run(short_schedule, replays=2, seed=5, play=fakeplay.fake_play))


def test_a_match_that_kills_its_dask_workers_stops_the_run_and_keeps_the_rest(tmp_path, short_schedule):
    distributed = pytest.importorskip("distributed")
    import dask

    # Give up on a match at its worker's first death (Dask retries a match whose worker died 3
    # times); a match queued on the same worker is lost with it.
    with (
        dask.config.set({"distributed.scheduler.allowed-failures": 0}),
        distributed.LocalCluster(
            n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
        ) as cluster,
        pytest.raises(RunStopped, match=r"match\(es\) failed on the Dask cluster, first fixture") as caught,
    ):
        run(
            short_schedule,
            replays=2,
            seed=5,
            out=tmp_path,
            scheduler=cluster.scheduler_address,
            play=fakeplay.dying_play,
        )
    saved = _saved(tmp_path)
    # The match process died, not the Dask worker: the task names it, and the worker lives on.
    assert "killed by SIGKILL outside any team's code" in str(caught.value) and "\n" not in str(caught.value)
    assert f"{len(saved)} of 10 matches are saved in {tmp_path}" in str(caught.value)
    assert "f0001-r00001.json" not in saved and len(saved) >= 5  # at most a few queued with it
    resumed = run(short_schedule, replays=2, seed=5, out=tmp_path, play=fakeplay.fake_play)
    assert resumed.played == 10 - len(saved)
    same_tables(resumed, run(short_schedule, replays=2, seed=5, play=fakeplay.fake_play))
