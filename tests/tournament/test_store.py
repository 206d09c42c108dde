"""The results folder: manifest, records, tables, resume, another run's folder refused."""

from __future__ import annotations

import json

import fakeplay
import numpy as np
import pandas as pd
import pytest
from conftest import same_tables

from robocup97.tournament import match_seed, run
from robocup97.tournament.store import ResultsFolder, ResultsFolderError, read_tables
from tests.test_results import make_record


def test_out_folder_tables_manifest_and_noop_resume(tmp_path, short_schedule):
    res = run(short_schedule, replays=2, seed=9, out=tmp_path, play=fakeplay.fake_play, command=["x"])
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert manifest["root_seed"] == 9 and manifest["command"] == ["x"]
    assert [m["seed"] for m in manifest["matches"]] == [
        match_seed(9, f, r) for r in range(2) for f in range(5)
    ]
    assert manifest["versions"]["numpy"] == np.__version__
    assert manifest["settings"]["match_seconds"] == 4.0
    back = read_tables(tmp_path)
    pd.testing.assert_frame_equal(back["matches"], res.matches)
    assert pd.read_csv(tmp_path / "events.csv").shape[0] == len(res.events)
    again = run(short_schedule, replays=2, seed=9, out=tmp_path, play=fakeplay.fake_play)
    assert again.played == 0
    same_tables(res, again)
    more = run(short_schedule, replays=3, seed=9, out=tmp_path, play=fakeplay.fake_play)
    assert more.played == 5 and len(more.matches) == 15
    with pytest.raises(ResultsFolderError, match="root_seed"):
        run(short_schedule, replays=2, seed=10, out=tmp_path, play=fakeplay.fake_play)


def test_results_folder_refuses_another_runs_folder(tmp_path):
    folder = ResultsFolder(tmp_path)
    folder.open({"root_seed": 1, "schedule_text": "x"}, ("root_seed", "schedule_text"))
    folder.save_record(make_record(0, 0))
    (folder.records_dir / ".tmp-f0001-r00000.json.abc").write_text("{half")  # a killed write
    folder.open({"root_seed": 1, "schedule_text": "x", "command": ["new"]}, ("root_seed", "schedule_text"))
    assert folder.done() == {(0, 0)}
    assert not list(folder.records_dir.glob(".tmp-*"))
    with pytest.raises(ResultsFolderError, match="root_seed differs"):
        folder.open({"root_seed": 2, "schedule_text": "x"}, ("root_seed", "schedule_text"))
