"""The results figure.

The runs play their fake matches in this process (``isolate=False``): the views, not the
match processes, are under test here.
"""

from __future__ import annotations

import fakeplay
from conftest import no_team_check

from robocup97.tournament import plot, run, schedule


def test_plot_writes_a_png(tmp_path, short_schedule):
    res = run(short_schedule, replays=3, seed=1, play=fakeplay.fake_play, isolate=False)
    path = tmp_path / "results.png"
    fig = plot(res, path)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    labels = {t.get_text() for t in fig.axes[0].get_yticklabels()}
    assert (
        len(fig.axes) == 2
        and "25 August, preliminary\ntrackies v rmit_raiders" in labels
        and len(labels) == 5
    )


def test_a_leagues_labels_name_both_teams(tmp_path):
    league = schedule.parse(
        '[tournament]\nname="t"\n[settings]\nmatch_seconds=2.0\n[round_robin]\nteams=["a","b","bolivia"]\n',
        team_check=no_team_check,
    )
    fig = plot(
        run(league, replays=3, seed=1, play=fakeplay.fake_play, isolate=False), tmp_path / "league.png"
    )
    labels = [t.get_text() for t in fig.axes[0].get_yticklabels()]
    assert sorted(labels) == ["round robin\na v b", "round robin\na v bolivia", "round robin\nb v bolivia"]
