"""The tournament benchmark's throughput figure alone: both worker counts, the same matches."""

from __future__ import annotations

import re

from robocup97.bench import tournament


def test_throughput_alone_plays_the_replays_on_one_worker_then_two_and_gives_their_ratio(capsys):
    assert tournament.main(["--throughput", "1", "--match-seconds", "0.5"]) == 0
    out = capsys.readouterr().out
    # One Table 1 replay is five matches, on each worker count; nothing else is played.
    runs = re.findall(r"--replays 1 \((\d+) matches of 0.5 s\), (\d) worker", out)
    assert runs == [("5", "1"), ("5", "2")], out
    rates = [float(r) for r in re.findall(r"([\d.]+) matches/s", out)]
    (ratio,) = re.findall(r"throughput: ([\d.]+)x", out)
    assert abs(float(ratio) - round(rates[1] / rates[0], 2)) <= 0.011  # the printed rates' ratio
    assert "Table 1 replay" not in out and "pair(s)" not in out  # no other figure
