"""The results folder: manifest, records, tables, resume, another run's folder refused."""

from __future__ import annotations

import json
import os
import re
import sys
import tempfile
from pathlib import Path

import fakeplay
import numpy as np
import pandas as pd
import pytest
from conftest import same_tables, snapshot

from robocup97.tournament import match_seed, results, run
from robocup97.tournament.runner import RunStopped
from robocup97.tournament.store import ResultsFolder, ResultsFolderError, read_tables
from tests.tournament.test_results import make_record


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
    assert len(list((tmp_path / "records").glob("f*.json"))) == 15  # the added replay was saved
    assert run(short_schedule, replays=3, seed=9, out=tmp_path, play=fakeplay.fake_play).played == 0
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


def _run(schedule, out, **kw):
    # In this process: the folder, not the match processes, is what these tests are about
    # (a supervised process costs an interpreter start a run; test_runner and
    # test_end_to_end run the store through them).
    return run(
        schedule, **({"replays": 2, "seed": 9, "out": out, "play": fakeplay.fake_play, "isolate": False} | kw)
    )


def test_a_corrupt_manifest_names_the_file_and_what_to_do(tmp_path, short_schedule):
    _run(short_schedule, tmp_path)
    manifest = tmp_path / "manifest.json"
    manifest.write_text(manifest.read_text()[:100])  # truncated
    before = snapshot(tmp_path)
    with pytest.raises(ResultsFolderError) as caught:
        _run(short_schedule, tmp_path)
    message = str(caught.value)
    assert (
        message.startswith(f"{manifest}: cannot be read (json.decoder.JSONDecodeError: ")
        and "\n" not in message
    )
    assert "restore it, or delete it" in message and "use a new --out folder" in message
    assert snapshot(tmp_path) == before
    manifest.unlink()  # what the message offers: the folder is adopted, its records checked
    assert _run(short_schedule, tmp_path).played == 0


@pytest.mark.parametrize(
    ("damage", "says"),
    [
        (lambda text: text[: len(text) // 2], "not a readable match record (json.decoder.JSONDecodeError: "),
        (lambda text: "[1, 2]", "not a match record (a JSON object expected)"),
        (
            lambda text: text.replace('"home_goals"', '"goals"'),
            "a damaged match record (it lacks home_goals)",
        ),
        (
            lambda text: text.replace(f'"format": {results.RECORD_FORMAT}', '"format": 1'),
            "a match record of format 1, from another robocup97",
        ),
    ],
    ids=["truncated", "not an object", "a key missing", "another version"],
)
def test_a_damaged_record_names_the_file_and_what_to_do(tmp_path, short_schedule, damage, says):
    done = _run(short_schedule, tmp_path)
    record = tmp_path / "records" / "f0003-r00001.json"
    record.write_text(damage(record.read_text()))
    before = snapshot(tmp_path)
    with pytest.raises(ResultsFolderError) as caught:
        _run(short_schedule, tmp_path)
    assert str(caught.value).startswith(f"{record}: {says}") and "\n" not in str(caught.value)
    assert snapshot(tmp_path) == before
    if "format 1" in says:
        assert "use a new --out folder" in str(caught.value)
        return
    assert "delete it and run the same command again" in str(caught.value)
    record.unlink()
    again = _run(short_schedule, tmp_path)
    assert again.played == 1
    same_tables(again, done)


def test_a_refused_run_changes_nothing_in_the_folder(tmp_path, short_schedule):
    first = _run(short_schedule, tmp_path)
    (tmp_path / "manifest.json").unlink()  # the case: then a rerun with another seed
    before = snapshot(tmp_path)
    with pytest.raises(ResultsFolderError, match="is not this run's"):
        _run(short_schedule, tmp_path, seed=10)
    assert snapshot(tmp_path) == before  # no manifest of seed 10 written
    again = _run(short_schedule, tmp_path)  # the original command still owns its folder
    assert again.played == 0 and json.loads((tmp_path / "manifest.json").read_text())["root_seed"] == 9
    same_tables(again, first)
    before = snapshot(tmp_path)
    for kw in ({"seed": 10}, {"match_seconds": 5.0}, {"logs": True}):
        with pytest.raises(ResultsFolderError, match="holds another run"):
            _run(short_schedule, tmp_path, **kw)
        assert snapshot(tmp_path) == before, kw


@pytest.mark.parametrize(
    ("change", "says"),
    [
        ({"format": 1}, "format 1"),
        ({"versions": {"robocup97": "0.0.1"}}, "a results folder of robocup97 0.0.1"),
    ],
)
def test_a_folder_of_another_version_is_refused(tmp_path, short_schedule, change, says):
    _run(short_schedule, tmp_path)
    (tmp_path / ".lock").unlink()  # older versions kept no lock: a refused run adds none
    manifest = tmp_path / "manifest.json"
    manifest.write_text(json.dumps(json.loads(manifest.read_text()) | change))
    before = snapshot(tmp_path)
    with pytest.raises(ResultsFolderError, match=says) as caught:
        _run(short_schedule, tmp_path)
    assert "finish it with the robocup97 that made it, or use a new --out folder" in str(caught.value)
    assert snapshot(tmp_path) == before


def test_a_folder_of_other_files_is_not_filled(tmp_path, short_schedule):
    (tmp_path / "notes.txt").write_text("my notes\n")
    with pytest.raises(
        ResultsFolderError, match=r"not a results folder \(no manifest.json; it holds notes.txt\)"
    ):
        _run(short_schedule, tmp_path)
    assert snapshot(tmp_path) == {"notes.txt": b"my notes\n"}
    with pytest.raises(ResultsFolderError, match="not a folder"):
        _run(short_schedule, tmp_path / "notes.txt")


def test_an_out_folder_that_cannot_be_written_is_refused_before_playing(
    tmp_path, short_schedule, monkeypatch
):
    (tmp_path / "file").write_text("")
    with pytest.raises(ResultsFolderError, match="cannot create the results folder"):
        _run(short_schedule, tmp_path / "file" / "out")
    if Path("/proc/self").is_dir():  # a folder even root cannot create
        with pytest.raises(ResultsFolderError, match="cannot create the results folder"):
            _run(short_schedule, "/proc/robocup97-results")
    out = tmp_path / "out"
    out.mkdir()

    def denied(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    played = []
    monkeypatch.setattr(tempfile, "mkstemp", denied)  # the folder's write probe fails, as without rights
    with pytest.raises(
        ResultsFolderError, match=f"{out}: cannot write the results folder .*Permission denied"
    ):
        _run(short_schedule, out, play=lambda task: played.append(task))
    assert played == [] and snapshot(out) == {}


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes in a read-only folder")
def test_a_read_only_out_folder_is_refused(tmp_path, short_schedule):
    out = tmp_path / "ro"
    out.mkdir(mode=0o500)
    with pytest.raises(ResultsFolderError, match="cannot write"):
        _run(short_schedule, out)


def test_a_folder_being_written_by_another_run_is_refused(tmp_path, short_schedule):
    holder = ResultsFolder(tmp_path)
    holder.open({"root_seed": 9}, ("root_seed",))  # another run, still writing
    try:
        with pytest.raises(ResultsFolderError, match=r"in use by another run \(pid") as caught:
            _run(short_schedule, tmp_path)
        assert f"pid {os.getpid()}" in str(caught.value) and "wait for it to finish" in str(caught.value)
    finally:
        holder.close()
    (tmp_path / "manifest.json").unlink()
    assert _run(short_schedule, tmp_path).played == 10  # once it is done, the folder is free


def test_csv_tables_read_back_with_their_dtypes_and_empty_strings(tmp_path, short_schedule):
    res = _run(short_schedule, tmp_path)
    plain = pd.read_csv(tmp_path / "matches.csv")
    assert plain["home_marks"].isna().all()  # what pandas alone does with an empty string
    back = read_tables(tmp_path, "csv")
    assert (back["matches"]["home_marks"] == "").all() and (back["matches"]["error"] == "").all()
    for name, columns in results.TABLES.items():
        assert {c: str(t) for c, t in back[name].dtypes.items()} == {c: d for c, (d, _) in columns.items()}
        as_text = {c: "str" for c, (d, _) in columns.items() if d == "category"}
        pd.testing.assert_frame_equal(
            back[name].astype(as_text), getattr(res, name).astype(as_text), check_exact=False, rtol=1e-12
        )
    with pytest.raises(ValueError, match="fmt must be"):
        read_tables(tmp_path, "xlsx")


FSIZE_RUN = """
import resource, sys
sys.path.insert(0, {here!r})
import fakeplay
from conftest import no_team_check
from robocup97.tournament import schedule
from robocup97.tournament import cli
s = {schedule!r}
from robocup97.teams import load_team
for name in ("trackies", "usc_dreamteam", "rmit_raiders", "uttori_united", "spirit_of_bolivia"):
    load_team(name)  # built once before the disk fills: a clean clone writes their kernels' cache
resource.setrlimit(resource.RLIMIT_FSIZE, ({limit}, {limit}))  # files above this cannot be written
args = [s, "--out", {out!r}, "--match-seconds", "4", "--no-progress"]
raise SystemExit(cli.main(args, play=fakeplay.fake_play))
"""


@pytest.mark.skipif(sys.platform == "win32", reason="RLIMIT_FSIZE (resource) is POSIX")
def test_a_full_disk_while_writing_the_manifest_is_one_line_and_leaves_no_folder(tmp_path):
    import subprocess

    from conftest import HERE

    out = tmp_path / "out"
    code = FSIZE_RUN.format(here=str(HERE), schedule="robocup97", out=str(out), limit=1000)
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2, done.stderr
    assert done.stderr.startswith(f"error: {out}/manifest.json: cannot be written (OSError: File too large)")
    assert done.stderr.count("\n") == 1 and not out.exists()


def test_tables_of_two_runs_side_by_side_are_refused_by_read_tables(tmp_path, short_schedule, monkeypatch):
    from robocup97 import atomic
    from robocup97.tournament import store

    _run(short_schedule, tmp_path, replays=1)
    assert len(read_tables(tmp_path)["matches"]) == 5
    real = atomic.atomic_write

    def fails_on_robots(path, write):
        if Path(path).name == "robots.parquet":
            raise OSError(28, "No space left on device")
        return real(path, write)

    monkeypatch.setattr(store, "atomic_write", fails_on_robots)
    with pytest.raises(RunStopped, match="tables could not be written"):
        _run(short_schedule, tmp_path, replays=2)
    # matches.parquet has 10 rows now, robots.parquet still the first run's 50: never read as one run's.
    assert len(pd.read_parquet(tmp_path / "matches.parquet")) == 10
    for fmt in ("parquet", "csv"):
        with pytest.raises(ResultsFolderError, match=r"no complete tables \(tables.json missing"):
            read_tables(tmp_path, fmt)
    monkeypatch.undo()
    assert _run(short_schedule, tmp_path, replays=2).played == 0  # the resume rewrites them
    assert len(read_tables(tmp_path)["robots"]) == 100
    # A table copied in from another run does not pass for this one's.
    other = tmp_path / "other"
    _run(short_schedule, other, replays=1)
    (tmp_path / "robots.csv").write_bytes((other / "robots.csv").read_bytes())
    with pytest.raises(ResultsFolderError, match=r"robots\.csv: not the table tables.json names"):
        read_tables(tmp_path, "csv")


def test_a_lock_that_is_a_symbolic_link_is_refused_and_its_target_untouched(tmp_path, short_schedule):
    victim = tmp_path / "precious.txt"
    victim.write_text("do not overwrite")
    out = tmp_path / "out"
    out.mkdir()
    (out / ".lock").symlink_to(victim)
    with pytest.raises(ResultsFolderError, match=r"\.lock: a symbolic link"):
        _run(short_schedule, out)
    assert victim.read_text() == "do not overwrite"


@pytest.mark.parametrize(
    ("change", "says"),
    [
        ({"home_goals": 99999}, "home_goals is 99999; expected a goal count, an int 0-32767"),
        ({"home_goals": "2"}, "home_goals is '2'; expected a goal count"),
        ({"away_status": "BRIBED"}, "away_status is 'BRIBED'; expected one of OK, ERROR"),
        ({"home_own_goals": 9}, "home_own_goals (9) exceeds home_goals"),
        ({"events": [{"step": 1, "time": 0.0, "kind": "penalty"}]}, "events[0].kind is 'penalty'"),
    ],
)
def test_a_record_with_impossible_values_is_refused_before_anything_is_written(
    tmp_path, short_schedule, change, says
):
    _run(short_schedule, tmp_path)
    path = tmp_path / "records" / "f0002-r00001.json"
    path.write_text(json.dumps(json.loads(path.read_text()) | change))
    before = snapshot(tmp_path)
    with pytest.raises(ResultsFolderError) as caught:
        _run(short_schedule, tmp_path)
    assert str(caught.value).startswith(f"{path}: a damaged match record (it has {says}")
    assert snapshot(tmp_path) == before  # the manifest was not rewritten


def test_fewer_replays_into_a_folder_of_more_are_refused(tmp_path, short_schedule):
    _run(short_schedule, tmp_path, replays=2)
    before = snapshot(tmp_path)
    with pytest.raises(ResultsFolderError, match=r"holds 2 replays' matches .* ask for --replays 2 or more"):
        _run(short_schedule, tmp_path, replays=1)
    assert snapshot(tmp_path) == before


def test_a_team_file_edited_between_runs_is_refused(tmp_path):
    from conftest import HERE

    team = tmp_path / "mine.py"
    team.write_text((HERE / "wanderers.py").read_text())
    text = (
        '[tournament]\nname = "t"\n[settings]\nmatch_seconds = 1.0\n'
        f'[[fixture]]\nhome = "{team}:Wanderers"\naway = "{team}:Roamers"\n'
    )
    sched = tmp_path / "s.toml"
    sched.write_text(text)
    _run(str(sched), tmp_path / "out", replays=1)
    team.write_text(team.read_text() + "\n# a new version\n")
    with pytest.raises(ResultsFolderError, match=re.escape(f"the source of team '{team}:Roamers' changed")):
        _run(str(sched), tmp_path / "out", replays=2)
