"""The vision benchmark's rows (timings themselves are the benchmark's, not a test's)."""

from __future__ import annotations

from robocup97.bench import vision


def test_each_camera_kind_is_timed_alone_on_its_own_robots():
    # The lineup is goalie, four attackers, twice: the mirrors are robots 0 and 5.
    assert dict(vision.CAMERA_KINDS) == {
        "geometric: 2 mirrors": [0, 5],
        "geometric: 8 lenses": [1, 2, 3, 4, 6, 7, 8, 9],
    }
    rows = vision.per_frame(vision.record(3, seed=1), repeats=1)
    assert {"geometric", "geometric: 2 mirrors", "geometric: 8 lenses", "pixels"} <= set(rows)
    assert all(cpu > 0.0 and wall > 0.0 for cpu, wall in rows.values())
