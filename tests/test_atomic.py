"""Atomic files: complete or absent, the old file kept when a write or replace fails."""

from __future__ import annotations

import os

import pytest

from robocup97.atomic import atomic_write, atomic_write_json, atomic_write_text


def test_atomic_write_keeps_the_old_file_when_the_replace_fails(tmp_path, monkeypatch):
    target = tmp_path / "matches.csv"
    atomic_write_text(target, "old contents\n")

    def broken_replace(src, dst):
        raise OSError("disk full (simulated)")

    monkeypatch.setattr(os, "replace", broken_replace)
    with pytest.raises(OSError, match="simulated"):
        atomic_write_text(target, "new contents\n")
    monkeypatch.undo()
    assert target.read_text() == "old contents\n"
    assert [p.name for p in tmp_path.iterdir()] == ["matches.csv"]  # no temp file left behind


def test_atomic_write_keeps_the_old_file_when_the_writer_fails(tmp_path):
    target = tmp_path / "t.parquet"
    atomic_write_text(target, "v1")

    def half_write(tmp):
        tmp.write_text("partial")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        atomic_write(target, half_write)
    assert target.read_text() == "v1"
    assert len(list(tmp_path.iterdir())) == 1


def test_atomic_files_get_ordinary_permissions(tmp_path):
    target = tmp_path / "m.json"
    atomic_write_json(target, {"a": 1})
    mask = os.umask(0)
    os.umask(mask)
    assert target.stat().st_mode & 0o777 == 0o666 & ~mask
