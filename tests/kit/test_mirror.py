"""The goalies' mirror calibration written down is what the camera model measures, and is read."""

from __future__ import annotations

import dataclasses

import numpy as np

from robocup97.field import Role
from robocup97.kit import mirror
from robocup97.teams import shipped_teams, unbuilt_lineup
from robocup97.vision.camera import GOALIE_CAMERA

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
