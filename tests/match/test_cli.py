"""python -m robocup97.match: plays, lists, and refuses bad teams."""

from __future__ import annotations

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
