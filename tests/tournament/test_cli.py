"""python -m robocup97.tournament: Table 1 by default, formats, standings, errors with exit 2."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import fakeplay
import pandas as pd
import pytest
from conftest import HERE, SHIPPED_TEAMS, USER_SCHEDULE, same_tables

from robocup97.tournament import read_tables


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
    assert lines[0].startswith("| stage | team | opponent | n | W/D/L % |") and lines[1].startswith("|---|")
    assert len(lines) == 4 and "| Wanderers | Crasher | 2 | 100/0/0 |" in lines[2]
    assert standings_title.startswith("standings (4 matches")  # a league without 1997 results
    assert standings_text.splitlines()[0].startswith("| team | played | won |")
    assert proc.stderr == ""  # no progress bar when stderr is not a terminal
    as_csv = _cli(str(path), "--replays", "2", "--format", "csv", "--seed", "3", "--out", str(tmp_path / "o"))
    summary = pd.read_csv(pd.io.common.StringIO(as_csv.stdout))
    assert summary["forfeits"].tolist() == [2, 0] and summary["replays"].tolist() == [2, 2]
    tables = read_tables(tmp_path / "o")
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


_FILE = HERE / "wanderers.py"
LEAGUE = f"""
[tournament]
name = "a league of three"
[settings]
match_seconds = 1.0
noise = "clean"
[round_robin]
teams = ["{_FILE}:Wanderers", "{_FILE}:Roamers", "{_FILE}:Ramblers"]
"""


def test_league_summaries_and_figure_name_the_home_team(tmp_path, capsys):
    from robocup97.tournament import main

    path = tmp_path / "league.toml"
    path.write_text(LEAGUE)
    png = tmp_path / "league.png"
    args = [str(path), "--replays", "3", "--no-progress"]
    assert main([*args, "--format", "markdown", "--plot", str(png), "--out", str(tmp_path / "o")]) == 0
    rows = capsys.readouterr().out.split("\n\n")[0].splitlines()[2:]
    pairs = [["Wanderers", "Roamers"], ["Wanderers", "Ramblers"], ["Roamers", "Ramblers"]]
    assert [row.split(" | ")[1:3] for row in rows] == pairs
    assert main([*args, "--format", "text", "--out", str(tmp_path / "o")]) == 0  # resumed: nothing played
    text = capsys.readouterr().out.splitlines()
    header = next(k for k, line in enumerate(text) if line.split()[:3] == ["stage", "team", "opponent"])
    assert [line.split()[2:4] for line in text[header + 1 : header + 4]] == pairs
    import matplotlib.image

    assert matplotlib.image.imread(png).shape[2] in (3, 4)


AGAIN = "run the same command again to resume"
INTERRUPTIBLE = """
import signal, sys
# A shell starts a background job with Ctrl-C ignored, and Python then never raises
# KeyboardInterrupt: restore what a terminal gives, whoever runs the tests.
signal.signal(signal.SIGINT, signal.default_int_handler)
sys.path.insert(0, {here!r})
import fakeplay
from robocup97.tournament import main
args = [{schedule!r}, "--replays", "8", "--workers", "2", "--out", {out!r}, "--no-progress"]
raise SystemExit(main(args, play=fakeplay.slow_fake_play))
"""


def _start_and_wait_for_records(tmp_path, count=3):
    """A 16-match run in its own process group (as a terminal starts it), once ``count`` are saved."""
    schedule, out = tmp_path / "user.toml", tmp_path / "out"
    schedule.write_text(USER_SCHEDULE)
    code = INTERRUPTIBLE.format(here=str(HERE), schedule=str(schedule), out=str(out))
    proc = subprocess.Popen(
        [sys.executable, "-c", code], start_new_session=True, stderr=subprocess.PIPE, text=True
    )
    deadline = time.monotonic() + 120
    while not (out / "records").is_dir() or len(list((out / "records").glob("f*.json"))) < count:
        assert proc.poll() is None, f"the run ended early: {proc.stderr.read()}"
        assert time.monotonic() < deadline, "the run made no progress"
        time.sleep(0.05)
    return proc, schedule, out


def _no_process_left(group: int) -> bool:
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        try:
            os.killpg(group, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.05)
    return False


def _resumes_to_the_uninterrupted_tables(schedule, out, capsys):
    from robocup97.tournament import main, run

    saved = len(list((out / "records").glob("f*.json")))
    assert not list(out.rglob(".tmp-*")) and 3 <= saved < 16
    assert (
        main([str(schedule), "--replays", "8", "--out", str(out), "--no-progress"], play=fakeplay.fake_play)
        == 0
    )
    assert f"{16 - saved} match(es) played" in capsys.readouterr().out
    same_tables(
        run(str(schedule), replays=8, out=out, play=fakeplay.fake_play),
        run(str(schedule), replays=8, play=fakeplay.fake_play),
    )


def test_ctrl_c_stops_the_workers_with_one_line_and_exit_130(tmp_path, capsys):
    proc, schedule, out = _start_and_wait_for_records(tmp_path)
    os.killpg(proc.pid, signal.SIGINT)  # a terminal's Ctrl-C reaches the whole group
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert err == f"interrupted; finished matches are saved in {out}: {AGAIN}\n"
    assert _no_process_left(proc.pid)  # the workers were stopped, not left playing
    _resumes_to_the_uninterrupted_tables(schedule, out, capsys)


def test_a_second_run_on_a_folder_in_use_is_refused_and_sigterm_stops_the_first(tmp_path, capsys):
    from robocup97.tournament import main

    proc, schedule, out = _start_and_wait_for_records(tmp_path)
    # --no-isolation: refused at the lock at once, while the first run still plays (checking the
    # teams in a match process first would take seconds on a busy machine).
    second = [str(schedule), "--replays", "8", "--out", str(out), "--no-isolation"]
    assert main(second, play=fakeplay.fake_play) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: {out}: in use by another run (pid {proc.pid} on ") and err.count("\n") == 1
    proc.terminate()  # SIGTERM to the run alone, as `kill PID` sends it
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143
    assert err == f"interrupted by SIGTERM; finished matches are saved in {out}: {AGAIN}\n"
    assert _no_process_left(proc.pid)
    _resumes_to_the_uninterrupted_tables(schedule, out, capsys)


def _one_error_line(err: str, starts: str) -> None:
    assert err.startswith(f"error: {starts}") and err.count("\n") == 1 and "Traceback" not in err, err


def test_an_unwritable_out_folder_and_an_unreachable_scheduler_exit_2_quickly(tmp_path, capsys):
    from robocup97.tournament import main

    path = tmp_path / "user.toml"
    path.write_text(USER_SCHEDULE)
    (tmp_path / "a_file").write_text("")
    for out in (tmp_path / "a_file" / "out", Path("/proc/robocup97-results")):
        if not out.parent.exists():
            continue
        assert main([str(path), "--out", str(out)], play=fakeplay.fake_play) == 2
        captured = capsys.readouterr()
        assert captured.out == ""
        _one_error_line(captured.err, f"{out}: cannot create the results folder (")
    start = time.monotonic()
    out = tmp_path / "cluster"
    args = [str(path), "--scheduler", "tcp://127.0.0.1:1", "--scheduler-timeout", "1", "--out", str(out)]
    assert main(args, play=fakeplay.fake_play) == 2
    assert time.monotonic() - start < 10  # the 1 s asked for, not Dask's 30 s and retries
    err = capsys.readouterr().err
    _one_error_line(err, "could not reach the Dask scheduler 'tcp://127.0.0.1:1' within 1 s (")
    assert not out.exists()  # nothing was written


def test_a_full_disk_a_dead_worker_and_a_damaged_folder_are_one_line_each(tmp_path, capsys, monkeypatch):
    from robocup97.tournament import main
    from robocup97.tournament.store import ResultsFolder

    path, out = tmp_path / "user.toml", tmp_path / "out"
    path.write_text(USER_SCHEDULE)
    args = [str(path), "--replays", "3", "--out", str(out), "--no-progress"]
    real = ResultsFolder.save_record

    def full_after_two(self, record):
        if len(list(self.records_dir.glob("f*.json"))) >= 2:
            raise OSError(28, "No space left on device")
        real(self, record)

    monkeypatch.setattr(ResultsFolder, "save_record", full_after_two)
    assert main(args, play=fakeplay.fake_play) == 3
    _one_error_line(capsys.readouterr().err, f"could not write {out}/records/")
    monkeypatch.undo()
    assert main([*args, "--workers", "2"], play=fakeplay.dying_play) == 3
    captured = capsys.readouterr()
    _one_error_line(captured.err, "a match process died while playing")
    assert captured.out == ""
    record = next((out / "records").glob("f*.json"))
    record.write_text(record.read_text()[:-20])
    assert main(args, play=fakeplay.fake_play) == 2
    _one_error_line(capsys.readouterr().err, f"{record}: not a readable match record (")
    record.unlink()
    assert main(args, play=fakeplay.fake_play) == 0
    assert main([*args, "--plot", str(tmp_path / "no_such_folder" / "x.png")], play=fakeplay.fake_play) == 2
    _one_error_line(capsys.readouterr().err, "--plot ")


def test_a_plot_that_fails_after_the_run_exits_3_and_keeps_the_results(tmp_path, capsys, monkeypatch):
    # The figure is drawn after every match is played and saved: a disk that fills while it is
    # written is status 3 (the run stopped part-way, EXIT_STATUSES), one error line that says
    # the results are complete, and the tables stay in --out. Catches a failing --plot that
    # crashes (1), passes for a success (0), or is reported as bad input (2).
    import matplotlib.figure

    from robocup97.tournament import main
    from robocup97.tournament.cli import EXIT_STATUSES

    path, out, png = tmp_path / "user.toml", tmp_path / "out", tmp_path / "figure.png"
    path.write_text(USER_SCHEDULE)

    def full(self, *args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", full)
    code = main([str(path), "--out", str(out), "--no-progress", "--plot", str(png)], play=fakeplay.fake_play)
    assert code == 3 and "stopped part-way" in EXIT_STATUSES[3]
    err = capsys.readouterr().err
    _one_error_line(err, f"--plot {png}: ")
    assert "No space left on device" in err and "the results are complete" in err
    assert not png.exists() and len(read_tables(out)["matches"]) == 2
