"""The README's example team, which lives outside the package, loads and plays."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from robocup97.match import Status, play_match
from robocup97.referee import MatchRules
from robocup97.teams import load_team

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "bumblebees.py"


def test_the_example_team_loads_by_file_and_plays():
    team = load_team(f"{EXAMPLE}:Bumblebees", patience=30)
    result = play_match(team, "usc_dreamteam", seed=3, rules=MatchRules(match_seconds=3.0))
    assert result.home_status is Status.OK and result.away_status is Status.OK
    assert result.home == "Bumblebees" and not result.home_uses_truth
    assert sum(r["distance"] for r in result.robots[1:5]) > 0.5


def test_the_example_script_runs():
    done = subprocess.run(
        [sys.executable, str(EXAMPLE), "--seconds", "2", "--opponent", "rmit_raiders"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    assert "Bumblebees" in done.stdout and "OK / OK" in done.stdout
