"""The runner on real matches (the env, the match room, user team files) and its logs."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys

import fakeplay
import pytest
from conftest import HERE, SHIPPED_TEAMS, USER_SCHEDULE, same_tables

from robocup97.match import replay
from robocup97.tournament import run, schedule
from robocup97.tournament.runner import RunStopped


@pytest.fixture(scope="module")
def user_schedule():
    return schedule.parse(USER_SCHEDULE, source="user.toml")


def test_a_faulting_team_forfeits_with_its_status_and_the_tournament_goes_on(user_schedule):
    res = run(user_schedule, seed=1)
    m = res.matches
    assert m["home_name"].tolist() == ["Wanderers", "Wanderers"]
    faulty, friendly = m.iloc[0], m.iloc[1]
    assert (faulty["home_status"], faulty["away_status"], faulty["forfeit"]) == ("OK", "ERROR", "away")
    assert faulty["result"] == "W" and "fails at step 5" in faulty["error"]
    assert faulty["steps"] < 10
    assert friendly["forfeit"] == "none" and friendly["steps"] == 90
    assert res.summary()["forfeits"].tolist() == [1, 0]
    assert "truth" in friendly["home_marks"]
    assert len(res.robots) == 20 and set(res.robots["role"]) == {"goalie", "attacker"}


def test_real_matches_identical_with_one_and_two_worker_processes():
    text = USER_SCHEDULE
    if SHIPPED_TEAMS:  # the shipped teams must be as reproducible across processes as a user's
        text += '[[fixture]]\nhome = "trackies"\naway = "usc_dreamteam"\n'
    sched = schedule.parse(text, source="user.toml")
    same_tables(run(sched, replays=2, seed=5), run(sched, replays=2, seed=5, workers=2))


def test_real_matches_identical_on_a_dask_cluster_of_worker_processes(user_schedule):
    distributed = pytest.importorskip("distributed")
    local = run(user_schedule, replays=2, seed=5)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        same_tables(local, run(user_schedule, replays=2, seed=5, scheduler=cluster.scheduler_address))


def test_the_runners_logs_replay_hash_for_hash(tmp_path, user_schedule):
    run(user_schedule, seed=2, out=tmp_path, logs=True)
    logged = tmp_path / "logs" / "f0001-r00000.npz"
    report = replay.replay(logged)
    assert report.ok and report.steps == 90 and report.checked == 91
    proc = subprocess.run(
        [sys.executable, "-m", "robocup97.match.replay", str(logged)], capture_output=True, text=True
    )
    assert proc.returncode == 0 and "OK, 91 state hashes match" in proc.stdout


def test_a_file_teams_name_and_its_reference_as_written_are_separate_columns(tmp_path, monkeypatch):
    league = tmp_path / "league"
    league.mkdir()
    shutil.copy(HERE / "wanderers.py", league / "wanderers.py")
    (league / "league.toml").write_text(
        '[tournament]\nname = "t"\n[settings]\nmatch_seconds = 1.0\nnoise = "clean"\n'
        '[[fixture]]\nhome = "wanderers.py:Wanderers"\naway = "wanderers.py:Roamers"\n'
    )
    monkeypatch.chdir(tmp_path)  # not the schedule's folder: the file is found beside the schedule
    res = run("league/league.toml", seed=1, out="out")
    m = res.matches
    assert m[["home", "away"]].values.tolist() == [["wanderers.py:Wanderers", "wanderers.py:Roamers"]]
    assert m[["home_name", "away_name"]].values.tolist() == [["Wanderers", "Roamers"]]
    assert list(res.robots.groupby("team", observed=True).size().index) == ["Roamers", "Wanderers"]
    assert set(res.robots["team_spec"]) == {"wanderers.py:Wanderers", "wanderers.py:Roamers"}
    for frame, columns in (
        (m, ("home", "away")),
        (res.robots, ("team", "team_spec")),
        (res.events, ("team",)),
    ):
        for column in columns:
            assert not any(str(tmp_path) in str(v) for v in frame[column].dropna()), column
    manifest = json.loads((tmp_path / "out" / "manifest.json").read_text())
    assert manifest["matches"][0]["home"] == "wanderers.py:Wanderers"


def test_a_match_log_that_cannot_be_written_stops_the_run_and_resumes(tmp_path, user_schedule):
    with pytest.raises(RunStopped) as caught:
        run(user_schedule, seed=2, out=tmp_path, logs=True, play=fakeplay.full_disk_log_play)
    assert str(caught.value).startswith(
        f"could not write {tmp_path}/logs/f0001-r00000.npz (OSError: No space"
    )
    assert "1 of 2 matches are saved" in str(caught.value)
    assert run(user_schedule, seed=2, out=tmp_path, logs=True).played == 1
    assert sorted(p.name for p in (tmp_path / "logs").iterdir()) == ["f0000-r00000.npz", "f0001-r00000.npz"]


def test_a_deleted_or_truncated_log_is_played_again_on_resume(tmp_path, user_schedule):
    first = run(user_schedule, seed=2, out=tmp_path, logs=True)
    logs = sorted((tmp_path / "logs").iterdir())
    logs[0].unlink()
    logs[1].write_bytes(logs[1].read_bytes()[:100])
    again = run(user_schedule, seed=2, out=tmp_path, logs=True)
    assert again.played == 2
    same_tables(first, again)
    for log in logs:
        assert replay.replay(log).ok
