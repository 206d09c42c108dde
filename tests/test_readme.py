"""The README's code is real: every Python block and every shell command in it runs.

The Python blocks run in order in one namespace, as a reader pasting them into one
session would; the shell commands run in order in one folder (the replay reads the log the
tournament before it kept). Full-length matches would take minutes, so the tournament
commands and ``run`` get short matches, few replays and one worker appended; everything
else runs as written. The commands not run at all are named in :data:`NOT_RUN`, with why.
"""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import numpy as np

import robocup97.tournament
from robocup97.match import Status, play_match
from robocup97.referee import MatchRules

README = Path(__file__).resolve().parents[1] / "README.md"

#: README commands no test runs, and why.
NOT_RUN = {
    "python -m pip install .": "installs the package: the tests run in the installed package",
    'python -m pip install -e ".[test]"': "installs the test dependencies the tests run with",
    "python -m pytest": "the test suite itself",
    "python -m robocup97.tournament my_league.toml --scheduler tcp://HOST:8786 --out results/league": (
        "a placeholder scheduler address and the reader's own schedule"
    ),
    "python -m pip install torch==2.13.0": "installs the optional RL libraries",
    'python -m pip install -e ".[rl]"': "installs the optional RL libraries",
    "python -m pytest tests/rl tests/test_copying.py": "part of the test suite itself",
    "python examples/train_ppo.py": "ten minutes of PPO training with the optional RL extra (docs/rl.md)",
}
#: Appended to a tournament command (argparse keeps the last value): two-second matches,
#: two replays, this process's worker count kept at one (the tests of the tournament try
#: several workers).
SHORTER = ["--match-seconds", "2", "--replays", "2", "--workers", "1"]


def blocks(language: str) -> list[str]:
    return re.findall(rf"```{language}\n(.*?)```", README.read_text(encoding="utf-8"), flags=re.S)


def commands() -> list[str]:
    """Every command of the README's bash blocks, in order (``a && b`` is two)."""
    out = []
    for block in blocks("bash"):
        for line in block.splitlines():
            words = shlex.split(line, comments=True)
            while words:
                cut = words.index("&&") if "&&" in words else len(words)
                out.append(shlex.join(words[:cut]).replace("'", '"'))
                words = words[cut + 1 :]
    return out


def team_block() -> str:
    (source,) = [block for block in blocks("python") if "class Chasers(Team)" in block]
    return source


def test_the_readme_has_the_blocks_these_tests_run():
    assert len(blocks("python")) == 5 and len(blocks("bash")) == 5
    assert set(NOT_RUN) <= set(commands())  # nothing skipped that the README no longer says
    assert {"bash", "python"} == set(re.findall(r"```(\w+)\n", README.read_text(encoding="utf-8")))


def test_the_readme_team_plays_a_match():
    namespace: dict = {}
    exec(compile(team_block(), str(README), "exec"), namespace)
    result = play_match(
        namespace["Chasers"](), "spirit_of_bolivia", seed=3, rules=MatchRules(match_seconds=4.0)
    )
    assert result.home_status is Status.OK and result.away_status is Status.OK, result.error
    assert result.steps == 120
    assert result.robots[0]["observation"] == "blobs" and result.robots[1]["observation"] == "state"


def test_every_python_block_runs_in_order(monkeypatch, tmp_path, capsys):
    real_run = robocup97.tournament.run

    def short_run(*args, **kwargs):
        kwargs.update(match_seconds=2.0, replays=2, workers=1)
        return real_run(*args, **kwargs)

    monkeypatch.setattr(robocup97.tournament, "run", short_run)
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    env_block, lineup_block, team, rl_block, tournament_block = blocks("python")
    exec(compile(env_block, str(README), "exec"), namespace)
    env = namespace["env"]
    assert env.agents == [] and sum(env.score.values()) == len([e for e in env.events if e.kind == "goal"])
    assert env.snapshot().step == 18000  # a full ten-minute match

    exec(compile(lineup_block, str(README), "exec"), namespace)
    env = namespace["env"]
    observations, _ = env.reset(seed=0)
    assert observations["home_0"].shape == (78,) and observations["home_1"].shape == (5,)
    assert env.render().dtype == np.uint8

    exec(compile(team, str(README), "exec"), namespace)
    assert namespace["Chasers"]().lineup().observations == ("blobs",) + ("state",) * 4

    exec(compile(rl_block, str(README), "exec"), namespace)
    assert list(namespace["observations"]) == ["home_1"] and namespace["env"].agents == ["home_1"]

    exec(compile(tournament_block, str(README), "exec"), namespace)
    res = namespace["res"]
    assert len(res.matches) == 5 * 2 and res.replays == 2
    # What the README says each table holds: a goal row per goal scored, ten robots a match.
    goals = res.events[res.events["kind"] == "goal"]
    assert len(goals) == int(res.matches["home_goals"].sum() + res.matches["away_goals"].sum())
    assert len(res.robots) == 10 * len(res.matches)
    assert res.robots.groupby(["fixture", "replay"]).size().eq(10).all()
    printed = capsys.readouterr().out
    assert "touches" in printed and "goalie" in printed  # the robots table grouped by role


def test_every_readme_command_runs(tmp_path):
    (tmp_path / "my_team.py").write_text(team_block(), encoding="utf-8")  # the README's team file
    done_before = set()
    for command in commands():
        if command in NOT_RUN or command in done_before:
            continue
        done_before.add(command)
        words = shlex.split(command)
        assert words[:2] == ["python", "-m"], command
        if words[2] == "robocup97.tournament":
            words += SHORTER
        run = subprocess.run(
            [sys.executable, *words[1:]], cwd=tmp_path, capture_output=True, text=True, timeout=600
        )
        assert run.returncode == 0, f"{command}\n{run.stderr[-3000:]}"
        if words[2] == "robocup97.match":
            assert "Chasers" in run.stdout
    assert (tmp_path / "results" / "t1" / "manifest.json").is_file()
    assert (tmp_path / "results.png").stat().st_size > 0 and (tmp_path / "match.mp4").stat().st_size > 0
