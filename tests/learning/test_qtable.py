"""Q-tables round-trip with their metadata; corrupt or mismatched files are refused clearly."""

from __future__ import annotations

import json

import numpy as np
import pytest

from robocup97.learning.qtable import QTable, TableError, load_table, make_meta, save_table


def _table(n_states: int = 360) -> QTable:
    values = np.random.default_rng(3).random((n_states, 9))
    return QTable(values, make_meta("shooting", values, gamma=0.8, steps=1234, seed=5, schedule="lem"))


def test_round_trip_keeps_values_and_metadata(tmp_path):
    table = _table()
    path = save_table(table, tmp_path / "t.npz")
    back = load_table(path, state_space="shooting", n_states=360)
    np.testing.assert_array_equal(back.values, table.values)
    assert back.meta == table.meta
    for key in ("state_space", "n_states", "n_actions", "gamma", "steps", "seed", "code_version"):
        assert key in back.meta


def test_wrong_state_count_is_refused(tmp_path):
    path = save_table(_table(100), tmp_path / "small.npz")
    with pytest.raises(TableError, match="100 states, expected 360"):
        load_table(path, n_states=360)


def test_wrong_state_space_is_refused(tmp_path):
    path = save_table(_table(), tmp_path / "t.npz")
    with pytest.raises(TableError, match="state space 'shooting', expected 'shoot_avoid'"):
        load_table(path, state_space="shoot_avoid")


def test_shape_disagreeing_with_metadata_is_refused(tmp_path):
    table = _table()
    meta = dict(table.meta, n_states=359)
    path = tmp_path / "bad.npz"
    np.savez(path, q=table.values, meta=np.array(json.dumps(meta)))
    with pytest.raises(TableError, match=r"shape \(360, 9\) but the metadata says \(359, 9\)"):
        load_table(path)


def test_wrong_action_count_is_refused(tmp_path):
    values = np.zeros((360, 8))
    meta = make_meta("shooting", values, gamma=0.8, steps=1, seed=0)
    path = tmp_path / "eight.npz"
    np.savez(path, q=values, meta=np.array(json.dumps(meta)))
    with pytest.raises(TableError, match="expected 'pws9' x 9"):
        load_table(path)


def test_corrupt_file_is_refused(tmp_path):
    path = tmp_path / "corrupt.npz"
    path.write_bytes(b"this is not a zip file at all")
    with pytest.raises(TableError, match=r"not a readable \.npz Q-table"):
        load_table(path)


def test_truncated_file_is_refused(tmp_path):
    path = save_table(_table(), tmp_path / "t.npz")
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(TableError):
        load_table(path)


def test_missing_arrays_and_metadata_are_refused(tmp_path):
    path = tmp_path / "noq.npz"
    np.savez(path, values=np.zeros((360, 9)))
    with pytest.raises(TableError, match="needs arrays 'q' and 'meta'"):
        load_table(path)
    path2 = tmp_path / "nometa.npz"
    np.savez(path2, q=np.zeros((360, 9)), meta=np.array(json.dumps({"state_space": "shooting"})))
    with pytest.raises(TableError, match="metadata lacks"):
        load_table(path2)


def test_nan_values_are_refused(tmp_path):
    table = _table()
    table.values[3, 4] = np.nan
    path = tmp_path / "nan.npz"
    np.savez(path, q=table.values, meta=np.array(json.dumps(table.meta)))
    with pytest.raises(TableError, match="NaN"):
        load_table(path)


def test_missing_file_is_refused(tmp_path):
    with pytest.raises(TableError, match="no such Q-table file"):
        load_table(tmp_path / "absent.npz")
