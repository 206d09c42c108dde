"""python -m robocup97.match: plays, lists, and refuses bad teams."""

from __future__ import annotations

import time

from robocup97.match import MatchLog


def test_the_command_line_plays_lists_and_refuses_bad_teams(tmp_path, capsys):
    from robocup97.match import main

    log = tmp_path / "m.npz"
    assert (
        main(["spirit_of_bolivia", "usc_dreamteam", "--seconds", "1", "--seed", "3", "--record", str(log)])
        == 0
    )
    out = capsys.readouterr().out
    assert "The Spirit of Bolivia" in out and "OK" in out and MatchLog.load(log).seed == 3
    assert main(["--list"]) == 0 and "trackies" in capsys.readouterr().out
    assert main(["no_such_team", "trackies", "--seconds", "1"]) == 2
    assert "no such team" in capsys.readouterr().err


NINE = """
from robocup97.field import ATTACKER, GOALIE
from robocup97.lineup import Lineup
from robocup97.teams import Team


class Nine(Team):
    name = "Nine"

    def lineup(self):
        return Lineup(self.name, (GOALIE,) + (ATTACKER,) * 4, ("truth",) * 5)

    def act(self, observations, infos):
        return [9] * 5
"""


def test_two_teams_invalid_on_the_same_step_both_forfeit(tmp_path, capsys):
    from robocup97.match import main

    (tmp_path / "bad.py").write_text(NINE)
    team = f"{tmp_path / 'bad.py'}:Nine"
    assert main([team, team, "--seconds", "1"]) == 0
    captured = capsys.readouterr()
    assert "Nine 0-0 Nine (forfeit: both; INVALID/INVALID)" in captured.out
    # When and why, on stdout too: the first step (0) of play.
    assert (
        "  forfeit by home (Nine, INVALID) and away (Nine, INVALID) at step 0 (0:00.0 of play): "
        in captured.out
    )
    assert "'home_0' is 9" in captured.err and "'away_0' is 9" in captured.err


def test_a_record_path_that_cannot_be_written_is_refused_before_playing(tmp_path, capsys):
    from robocup97.match import main

    started = time.perf_counter()
    assert main(["spirit_of_bolivia", "usc_dreamteam", "--record", str(tmp_path / "nowhere" / "m.npz")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: --record ") and err.count("\n") == 1
    assert time.perf_counter() - started < 10  # a ten-minute match was not played first


def test_an_absurd_match_length_is_one_line_not_a_memory_error(capsys):
    import pytest

    from robocup97.match import main

    with pytest.raises(SystemExit) as caught:
        main(["spirit_of_bolivia", "usc_dreamteam", "--seconds", "1e9"])
    assert caught.value.code == 2
    expected = "--seconds: expected seconds of play in (0, 3600], got 1e+09 (see --help)"
    assert capsys.readouterr().err == f"error: python -m robocup97.match: {expected}\n"


def test_piped_into_head_it_ends_quietly():
    import subprocess
    import sys

    command = f"{sys.executable} -m robocup97.match spirit_of_bolivia usc_dreamteam --seconds 20 | head -1"
    done = subprocess.run(command, shell=True, capture_output=True, text=True, timeout=300)
    assert done.stdout.startswith("The Spirit of Bolivia ") and done.stdout.count("\n") == 1
    assert done.stderr == ""
