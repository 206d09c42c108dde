"""The README's example team, which lives outside the package, loads and plays."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np

import robocup97
from robocup97.match import Status, play_match
from robocup97.referee import MatchRules
from robocup97.teams import load_team
from robocup97.vision import geometry as g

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


def _goalie_sees(team, ball_xy):
    """The example goalie's observation with the ball placed at ``ball_xy`` just after kick-off."""
    env = robocup97.parallel_env(home=team.lineup(), noise="clean")
    env.reset(seed=0)
    env.physics.place_ball(*ball_xy)
    observations, *_ = env.step(dict.fromkeys(env.possible_agents, 4))
    return observations["home_0"], env.snapshot().robots[0]


def test_the_example_goalie_reads_its_blobs_as_docs_teams_md_says():
    module = load_team(f"{EXAMPLE}:Bumblebees")
    example = sys.modules[type(module).__module__]
    team = example.Bumblebees(reach=2.5)
    team.reset(0)
    # It starts on its goal line (x = -3.86, blue goal) heading along it, -90 degrees.
    ahead, behind, far = (-3.2, -0.8), (-3.2, 0.8), (1.0, 0.0)
    for ball, expected in ((ahead, example.FORWARD), (behind, example.BACK), (far, example.STOP)):
        blobs, (gx, gy, heading, *_) = _goalie_sees(team, ball)
        assert abs(gx + 3.86) < 0.1 and abs(heading + math.pi / 2) < 0.15
        observations = [blobs] + [np.array([299, 9, 29, 9, 0])] * 4
        assert team.act(observations, [{}] * 5)[0] == expected, ball
        if ball != far:
            assert blobs[g.SEEN] == 1.0
            distance = example.ball_distance(blobs[: g.BLOB_SIZE], example.MIRROR_HEIGHT)
            assert abs(distance - math.hypot(ball[0] - gx, ball[1] - gy)) < 0.08 * distance
