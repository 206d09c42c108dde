"""The results folder (``--out DIR``): its manifest, one record per finished match, the tables; resume.

A results folder holds ``manifest.json`` (what run it belongs to: schedule text, root
seed, settings, every match's seed, versions, the command line), one JSON record per
finished match under ``records/`` and, once the run is complete, each table as
``<table>.csv`` and ``<table>.parquet``. Every file is written atomically
(:mod:`robocup97.atomic`). Restarting with the same folder plays only the matches whose
record is missing; a folder of another run (other schedule, seed or settings) is refused.
"""

from __future__ import annotations

import datetime as dt
import importlib.metadata
import json
import platform
import sys
from collections.abc import Mapping, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

import pandas as pd

from robocup97.atomic import TEMP_PREFIX, atomic_write, atomic_write_json
from robocup97.results import TABLES
from robocup97.schedule import Schedule
from robocup97.tournament.task import MatchTask

#: Distributions whose versions go into the manifest.
VERSIONED = (
    "robocup97",
    "numpy",
    "pymunk",
    "pettingzoo",
    "gymnasium",
    "pandas",
    "pyarrow",
    "opencv-python-headless",
    "numba",
    "dask",
    "distributed",
    "tqdm",
)
#: Manifest entries that must match for a run to resume into an existing results folder.
IDENTITY_KEYS = ("schedule_text", "root_seed", "settings", "logs")


def make_manifest(
    schedule: Schedule,
    root_seed: int,
    replays: int,
    tasks: Sequence[MatchTask],
    logs: bool,
    command: Sequence[str] | None,
) -> dict[str, Any]:
    """The manifest of a run: what identifies it (:data:`IDENTITY_KEYS`) and what it was made with."""
    versions = {"python": platform.python_version()}
    for dist in VERSIONED:
        try:
            versions[dist] = importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            versions[dist] = None
    return {
        "format": 1,
        "schedule": {"name": schedule.name, "source": schedule.source},
        "schedule_text": schedule.text,
        "root_seed": root_seed,
        "settings": asdict(schedule.settings),
        "logs": logs,
        "replays": replays,
        "matches": [
            {"fixture": t.fixture, "replay": t.replay, "seed": t.seed, "home": t.home, "away": t.away}
            for t in tasks
        ],
        "versions": versions,
        "command": list(command) if command is not None else list(sys.argv),
        "written": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
    }


class ResultsFolderError(ValueError):
    """A results folder that belongs to a different run (other schedule, seed or settings)."""


class ResultsFolder:
    """``--out DIR``: the manifest, one record per finished match, and the finished tables."""

    MANIFEST = "manifest.json"
    RECORDS = "records"

    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)
        self.records_dir = self.root / self.RECORDS

    def record_path(self, fixture: int, replay: int) -> Path:
        return self.records_dir / f"f{fixture:04d}-r{replay:05d}.json"

    def open(self, manifest: Mapping[str, Any], identity_keys: Sequence[str]) -> None:
        """Create the folder, or check that its manifest is of the same run, and clear stale temp files.

        ``identity_keys`` name the manifest entries that must match for a resume
        (schedule text, root seed, settings...); others (command line, versions,
        replays) are updated to this run's.
        """
        self.records_dir.mkdir(parents=True, exist_ok=True)
        for folder in (self.root, self.records_dir):
            for stale in folder.glob(TEMP_PREFIX + "*"):
                stale.unlink()  # left by a run killed mid-write; the real file (if any) is intact
        path = self.root / self.MANIFEST
        if path.exists():
            old = json.loads(path.read_text(encoding="utf-8"))
            for key in identity_keys:
                if old.get(key) != manifest.get(key):
                    raise ResultsFolderError(
                        f"{self.root}: this results folder holds another run ({key} differs: "
                        f"{_short(old.get(key))} there, {_short(manifest.get(key))} now); "
                        "use a new --out folder or the same schedule, seed and settings"
                    )
        atomic_write_json(path, manifest)

    def done(self) -> set[tuple[int, int]]:
        """(fixture, replay) of every finished match."""
        out = set()
        for p in self.records_dir.glob("f*-r*.json"):
            f, r = p.stem.split("-")
            out.add((int(f[1:]), int(r[1:])))
        return out

    def save_record(self, record: Mapping[str, Any]) -> None:
        atomic_write_json(self.record_path(record["fixture"], record["replay"]), record)

    def load_record(self, fixture: int, replay: int) -> dict[str, Any]:
        return json.loads(self.record_path(fixture, replay).read_text(encoding="utf-8"))

    def finished(self, tasks: Sequence[MatchTask]) -> dict[tuple[int, int], dict[str, Any]]:
        """The records of those ``tasks`` the folder already holds (resume), each checked against its seed."""
        records = {}
        seeds = {(t.fixture, t.replay): t.seed for t in tasks}
        for key in sorted(self.done() & seeds.keys()):
            rec = self.load_record(*key)
            if rec.get("seed") != seeds[key]:
                raise ResultsFolderError(
                    f"{self.record_path(*key)}: seed {rec.get('seed')!r} is not this run's "
                    f"{seeds[key]}; the folder was changed by hand or by another run"
                )
            records[key] = rec
        return records

    def write_tables(self, frames: Mapping[str, pd.DataFrame]) -> None:
        """Each table as CSV and Parquet (pyarrow), atomically."""
        for name, df in frames.items():
            atomic_write(self.root / f"{name}.csv", lambda tmp, df=df: df.to_csv(tmp, index=False))
            atomic_write(
                self.root / f"{name}.parquet",
                lambda tmp, df=df: df.to_parquet(tmp, engine="pyarrow", index=False),
            )


def read_tables(root: str | Path) -> dict[str, pd.DataFrame]:
    """The tables of a finished results folder, from Parquet (dtypes kept)."""
    root = Path(root)
    return {name: pd.read_parquet(root / f"{name}.parquet", engine="pyarrow") for name in TABLES}


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) < 60 else text[:57] + "..."
