"""python -m robocup97.tournament: Table 1 by default, formats, standings, errors with exit 2."""

from __future__ import annotations

import subprocess
import sys

import pandas as pd
import pytest
from conftest import HERE, SHIPPED_TEAMS, USER_SCHEDULE

from robocup97 import results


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
