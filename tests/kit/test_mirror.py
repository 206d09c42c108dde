"""The mirror: how near its goal line it still ranges its goal, the pose it reads, and its
calibration tables written down (what the camera model measures, and read)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from robocup97.field import GOALIE, WORLD, Role, Side
from robocup97.kit import mirror
from robocup97.kit.mirror import calibrated_mirror, mirror_pose, ranged_from
from robocup97.teams import shipped_teams, unbuilt_lineup
from robocup97.vision.camera import GOALIE_CAMERA, OmniCamera
from robocup97.vision.geometry import SLOT_OWN, SLOT_TARGET
from robocup97.vision.sight import Sight
from robocup97.world.snapshot import Snapshot

HALF_LENGTH = WORLD.field.half_length


def test_the_nearest_ranged_distance_is_where_the_first_end_of_the_mouth_leaves_the_mirror():
    # The shipped mirror sees 60 degrees down to 12 up from 0.45 m; the crossbar is 0.5 m up.
    # The foot leaves the view nearer than 0.45 / tan 60 = 0.2598 m, the crossbar nearer than
    # 0.05 / tan 12 = 0.2352 m: the foot goes first.
    assert ranged_from(GOALIE_CAMERA, 0.45) == pytest.approx(0.45 / math.sqrt(3.0))
    # A camera above the crossbar (0.6 m): both ends are below the horizon; the foot still binds.
    assert ranged_from(GOALIE_CAMERA, 0.6) == pytest.approx(0.6 / math.sqrt(3.0))
    # A mirror that sees nothing above the horizon never sees a crossbar above the camera.
    assert ranged_from(OmniCamera(elevation_max_deg=-5.0), 0.45) == math.inf
    # A mirror whose rim binds: 0.05 m up at 5 degrees.
    assert ranged_from(OmniCamera(elevation_min_deg=-85.0, elevation_max_deg=5.0), 0.45) == pytest.approx(
        0.05 / math.tan(math.radians(5.0))
    )


def _read_u(u: float, y: float = 0.0) -> float:
    """The distance from its goal line the mirror pose reads for a goalie ``u`` m out (clean link)."""
    sight = Sight((GOALIE,), [0], WORLD, "clean", "geometric", mirror=GOALIE_CAMERA)
    sight.reset(np.random.default_rng(0))
    robots = np.array([[-HALF_LENGTH + u, y, -math.pi / 2.0, 0.0, 0.0, 0.0]])
    snap = Snapshot(0, 0.0, np.array([HALF_LENGTH - 1.0, 0.0, 0.0, 0.0]), robots, np.zeros(1, np.int64),
                    (GOALIE,), (Side.YELLOW, Side.BLUE), 0.0, WORLD)  # fmt: skip
    sight.step(snap)
    table = calibrated_mirror(GOALIE_CAMERA, GOALIE.camera_height)
    x, _, _ = mirror_pose(sight.blobs[0, SLOT_TARGET], sight.blobs[0, SLOT_OWN],
                          GOALIE_CAMERA.pixels_per_radian, GOALIE.camera_height, table)  # fmt: skip
    return x + HALF_LENGTH


def test_beyond_the_ranged_distance_the_pose_reads_true_and_nearer_it_reads_that_distance():
    near = ranged_from(GOALIE_CAMERA, GOALIE.camera_height)
    for u in (0.30, 0.40, 0.60):
        assert _read_u(u) == pytest.approx(u, abs=0.01)
    # Nearer, the span is clipped at both ends: 5 cm from the goal line reads as 25 cm.
    for u in (0.05, 0.15):
        assert _read_u(u) == pytest.approx(near, abs=0.01)


#: How to write the tables down again after a change of the camera model or the field.
REWRITE = (
    'python -c "from robocup97.kit.mirror import write_tables; from robocup97.vision.camera import '
    'GOALIE_CAMERA as M; write_tables([(M, z) for z in {heights}])"'
)


def _shipped_goalie_heights() -> list[float]:
    heights = {
        spec.camera_height
        for ref in shipped_teams()
        for spec in unbuilt_lineup(ref).robots
        if spec.role is Role.GOALIE
    }
    return sorted(heights)


def test_every_shipped_goalie_s_table_is_written_down_as_measured():
    heights = _shipped_goalie_heights()
    written = mirror._written_tables()
    for z in heights:
        key = mirror._table_key(GOALIE_CAMERA, z)
        assert key in written, f"no table for {key}: {REWRITE.format(heights=heights)}"
        np.testing.assert_array_equal(
            written[key], mirror.mirror_table(GOALIE_CAMERA, z), err_msg=REWRITE.format(heights=heights)
        )


def test_the_written_table_is_read_and_another_mirror_is_measured(monkeypatch):
    def measured(m, z):
        raise AssertionError("measured a table that is written down")

    mirror.calibrated_mirror.cache_clear()
    monkeypatch.setattr(mirror, "mirror_table", measured)
    table = mirror.calibrated_mirror(GOALIE_CAMERA, 0.45)
    written = mirror._written_tables()[mirror._table_key(GOALIE_CAMERA, 0.45)]
    assert np.array_equal(table, written, equal_nan=True)
    assert not table.flags.writeable
    monkeypatch.undo()
    mirror.calibrated_mirror.cache_clear()
    other = dataclasses.replace(GOALIE_CAMERA, elevation_min_deg=-50.0)
    assert mirror._table_key(other, 0.45) not in mirror._written_tables()
    np.testing.assert_array_equal(mirror.calibrated_mirror(other, 0.45), mirror.mirror_table(other, 0.45))
    mirror.calibrated_mirror.cache_clear()
