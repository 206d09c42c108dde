"""The results figure."""

from __future__ import annotations

import fakeplay

from robocup97.tournament import plot, run


def test_plot_writes_a_png(tmp_path, short_schedule):

    res = run(short_schedule, replays=3, seed=1, play=fakeplay.fake_play)
    path = tmp_path / "results.png"
    fig = plot(res, path)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    labels = {t.get_text() for t in fig.axes[0].get_yticklabels()}
    assert len(fig.axes) == 2 and "25 August, preliminary\nrmit_raiders" in labels and len(labels) == 5
