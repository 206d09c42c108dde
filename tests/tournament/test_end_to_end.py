"""The runner and the replay on real matches (the env, the match room, user team files)."""

from __future__ import annotations

import importlib.util
import subprocess
import sys

import cv2
import numpy as np
import pandas as pd
import pytest
from conftest import HERE

from robocup97 import replay, results, schedule
from robocup97.match import MatchLog
from robocup97.tournament import run

WANDERERS = f"{HERE / 'wanderers.py'}:Wanderers"
CRASHER = f"{HERE / 'wanderers.py'}:Crasher"
SHIPPED_TEAMS = importlib.util.find_spec("robocup97_teams.registry") is not None

USER_SCHEDULE = f"""
[tournament]
name = "user teams"
[settings]
match_seconds = 3.0
noise = "clean"
[[fixture]]
stage = "faulty"
home = "{WANDERERS}"
away = "{CRASHER}"
[[fixture]]
stage = "friendly"
home = "{WANDERERS}"
away = "{WANDERERS}"
"""


@pytest.fixture(scope="module")
def user_schedule():
    return schedule.parse(USER_SCHEDULE, source="user.toml")


@pytest.mark.skipif(not SHIPPED_TEAMS, reason="the shipped teams have not landed yet")
def test_default_command_prints_table_1_with_the_1997_column(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "robocup97.tournament", "--match-seconds", "1", "--noise", "clean"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    ).stdout
    lines = out.splitlines()
    header = next(line for line in lines if "opponent" in line)
    for column in ("date", "stage", "opponent", "simulated", "1997", "1997 result", "simulated scorers"):
        assert column in header
    rows = lines[lines.index(header) + 1 : lines.index(header) + 6]
    assert [r.split()[0:2] for r in rows] == [
        ["25", "August"],
        ["26", "August"],
        ["27", "August"],
        ["28", "August"],
        ["28", "August"],
    ]
    assert "2 own goals by" in rows[1]
    assert "5 match(es) played" in out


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


def _same_tables(a, b):
    pd.testing.assert_frame_equal(results.reproducible(a.matches), results.reproducible(b.matches))
    pd.testing.assert_frame_equal(a.events, b.events)
    pd.testing.assert_frame_equal(a.robots, b.robots)


def test_real_matches_identical_with_one_and_two_worker_processes():
    text = USER_SCHEDULE
    if SHIPPED_TEAMS:  # the shipped teams must be as reproducible across processes as a user's
        text += '[[fixture]]\nhome = "trackies"\naway = "usc_dreamteam"\n'
    sched = schedule.parse(text, source="user.toml")
    _same_tables(run(sched, replays=2, seed=5), run(sched, replays=2, seed=5, workers=2))


def test_real_matches_identical_on_a_dask_cluster_of_worker_processes(user_schedule):
    distributed = pytest.importorskip("distributed")
    local = run(user_schedule, replays=2, seed=5)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        _same_tables(local, run(user_schedule, replays=2, seed=5, scheduler=cluster.scheduler_address))


@pytest.fixture(scope="module")
def logged(tmp_path_factory, user_schedule):
    out = tmp_path_factory.mktemp("logged")
    run(user_schedule, seed=2, out=out, logs=True)
    return out / "logs" / "f0001-r00000.npz"


def test_replay_checks_every_hash(logged):
    report = replay.replay(logged)
    assert report.ok and report.steps == 90 and report.checked == 91
    proc = subprocess.run(
        [sys.executable, "-m", "robocup97.replay", str(logged)], capture_output=True, text=True
    )
    assert proc.returncode == 0 and "OK, 91 state hashes match" in proc.stdout


def _tampered(log: MatchLog, **changes) -> MatchLog:
    fields = {k: getattr(log, k) for k in log.__dataclass_fields__}
    return MatchLog(**(fields | changes))


def test_a_tampered_log_is_detected(logged, tmp_path):
    log = MatchLog.load(logged)
    hashes = list(log.hashes)
    hashes[40] = "0" * len(hashes[40])
    report = replay.replay(_tampered(log, hashes=tuple(hashes)))
    assert not report.ok and report.diverged_at == 39 and report.checked == 40
    actions = log.pws_actions.copy()
    actions[20, 3] = (actions[20, 3] + 4) % 9  # robot home_3 drives differently from step 20
    bad = _tampered(log, pws_actions=actions).save(tmp_path / "bad.npz")
    proc = subprocess.run(
        [sys.executable, "-m", "robocup97.replay", str(bad)], capture_output=True, text=True
    )
    assert proc.returncode == 1 and "DIVERGED after step" in proc.stdout
    assert replay.replay(bad).diverged_at >= 20
    (tmp_path / "junk.npz").write_bytes(b"not a log")
    proc = subprocess.run(
        [sys.executable, "-m", "robocup97.replay", str(tmp_path / "junk.npz")], capture_output=True, text=True
    )
    assert proc.returncode == 2 and "not a robocup97 match log" in proc.stderr


def test_replay_writes_an_mp4_that_opencv_opens(logged, tmp_path):
    video = tmp_path / "match.mp4"
    report = replay.replay(logged, video=video, every=3)
    assert report.ok and report.frames_written == 1 + 90 // 3
    cap = cv2.VideoCapture(str(video))
    try:
        assert cap.isOpened()
        assert int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) == report.frames_written
        ok, frame = cap.read()
        assert ok and frame.ndim == 3 and frame.shape[0] > 200 and frame.shape[1] > 400
        assert float(np.std(frame)) > 10  # a picture, not a blank frame
    finally:
        cap.release()


def _cli(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "robocup97.tournament", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_cli_formats_summary_and_no_progress_bar_off_a_terminal(tmp_path):
    path = tmp_path / "user.toml"
    path.write_text(USER_SCHEDULE)
    proc = _cli(str(path), "--replays", "2", "--format", "markdown", "--seed", "3")
    assert proc.returncode == 0, proc.stderr
    summary_text, standings_title, standings_text = proc.stdout.strip().split("\n\n")
    lines = summary_text.splitlines()
    assert lines[0].startswith("| stage | opponent | n | W/D/L % |") and lines[1].startswith("|---|")
    assert len(lines) == 4 and "| Crasher | 2 | 100/0/0 |" in lines[2]
    assert standings_title.startswith("standings (4 matches")  # a league without 1997 results
    assert standings_text.splitlines()[0].startswith("| team | played | won |")
    assert proc.stderr == ""  # no progress bar when stderr is not a terminal
    as_csv = _cli(str(path), "--replays", "2", "--format", "csv", "--seed", "3", "--out", str(tmp_path / "o"))
    summary = pd.read_csv(pd.io.common.StringIO(as_csv.stdout))
    assert summary["forfeits"].tolist() == [2, 0] and summary["replays"].tolist() == [2, 2]
    tables = results.read_tables(tmp_path / "o")
    assert len(tables["matches"]) == 4 and len(tables["robots"]) == 40
    as_json = _cli(str(path), "--format", "json", "--match-seconds", "1")
    assert as_json.returncode == 0 and '"simulated":"0-0"' in as_json.stdout.replace(" ", "")


def test_cli_errors_exit_2_with_the_reason(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(USER_SCHEDULE.replace("match_seconds", "match_second"))
    proc = _cli(str(bad))
    assert proc.returncode == 2 and "settings.match_second: unknown key" in proc.stderr
    assert "seed must be an integer >= 0" in _cli("--seed", "-4").stderr
    assert "neither a .toml file nor a shipped schedule" in _cli("robocup98").stderr
