"""The results folder (``--out DIR``): its manifest, one record per finished match, the tables; resume.

A results folder holds ``manifest.json`` (what run it belongs to: schedule text, root
seed, settings, every match's seed, versions, the command line), one JSON record per
finished match under ``records/`` and, once the run is complete, each table as
``<table>.csv`` and ``<table>.parquet``; ``logs/`` with ``--logs``; and ``.lock``, held
by the run that is writing the folder. Every file is written atomically
(:mod:`robocup97.atomic`). Restarting with the same folder plays only the matches whose
record is missing.

A run first checks everything it will rely on and only then writes
(:meth:`ResultsFolder.check`, then :meth:`ResultsFolder.start`): a folder of another run
(other schedule, seed or settings), of another robocup97 version, in use by another run,
damaged, or not writable is refused with a :class:`ResultsFolderError` that names the file
and says what to do, and the folder is left as it was.
"""

from __future__ import annotations

import contextlib
import datetime as dt
import errno
import importlib.metadata
import json
import os
import platform
import re
import socket
import sys
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from robocup97.atomic import TEMP_PREFIX, atomic_write, atomic_write_json
from robocup97.errors import describe
from robocup97.match import MatchLog, MatchLogError
from robocup97.teams import shipped_teams
from robocup97.tournament.results import (
    AGENTS,
    EVENT_KINDS,
    FORFEITS,
    RECORD_FORMAT,
    RESULTS,
    SIDES,
    STATUSES,
    TABLES,
    record_problem,
)
from robocup97.tournament.schedule import Schedule
from robocup97.tournament.task import MatchTask

try:  # POSIX; elsewhere a folder is not locked against a second run
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]

_NOFOLLOW = getattr(os, "O_NOFOLLOW", 0)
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
IDENTITY_KEYS = ("schedule_text", "root_seed", "settings", "logs", "teams")
#: Version of the folder's layout and manifest; a folder of another format is refused.
#: 2: records of format 2 (team names and references as written), the lock file.
#: 3: the teams' source digests (``teams``).
MANIFEST_FORMAT = 3
#: Categories that are the same in every run (the rest are the run's own: read back as seen).
_FIXED_CATEGORIES = {
    "result": RESULTS,
    "home_status": STATUSES,
    "away_status": STATUSES,
    "forfeit": FORFEITS,
    "kind": EVENT_KINDS,
    "side": SIDES,
    "robot": AGENTS,
    "role": ("attacker", "goalie"),
}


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
        "teams": team_sources(sorted({ref for t in tasks for ref in (t.home, t.away)})),
        "format": MANIFEST_FORMAT,
        "schedule": {"name": schedule.name, "source": schedule.source},
        "schedule_text": schedule.text,
        "root_seed": root_seed,
        "settings": asdict(schedule.settings),
        "logs": logs,
        "replays": replays,
        "matches": [
            {
                "fixture": t.fixture,
                "replay": t.replay,
                "seed": t.seed,
                "home": t.home_spec,
                "away": t.away_spec,
            }
            for t in tasks
        ],
        "versions": versions,
        "command": list(command) if command is not None else list(sys.argv),
        "written": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
    }


def team_sources(refs: Sequence[str]) -> dict[str, str | None]:
    """Each team reference's source file digest (sha256; None when it has no file of its own),
    so that a team file edited between two runs into one folder is noticed."""
    import hashlib
    import importlib.util

    out: dict[str, str | None] = {}
    for ref in refs:
        where = ref.rpartition(":")[0] or ref
        path: str | None = where if where.endswith(".py") else None
        if path is None:
            if ":" not in ref:  # a short name: the module the registry names
                where = shipped_teams().get(ref, "").rpartition(":")[0]
            try:
                spec = importlib.util.find_spec(where) if where else None
            except (ImportError, ValueError):
                spec = None
            path = spec.origin if spec is not None and spec.has_location else None
        try:
            out[ref] = hashlib.sha256(Path(path).read_bytes()).hexdigest() if path else None
        except OSError:
            out[ref] = None
    return out


class ResultsFolderError(ValueError):
    """A results folder this run cannot use, found before anything was written: another run's,
    another version's, in use by another run, damaged or not writable. The message names the
    file and says what to do."""


class ResultsFolder:
    """``--out DIR``: the manifest, one record per finished match, the finished tables, the lock.

    Use: ``records = folder.check(manifest, IDENTITY_KEYS, tasks)`` (takes the lock and
    validates, writing nothing), then ``folder.start(manifest)``, ``save_record`` per
    match, ``write_tables``, and ``close()`` (or ``with folder:``). :meth:`open` is
    check + start.
    """

    MANIFEST = "manifest.json"
    RECORDS = "records"
    LOGS = "logs"
    LOCK = ".lock"
    _RECORD_NAME = re.compile(r"f(\d+)-r(\d+)\.json")

    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)
        self.records_dir = self.root / self.RECORDS
        self._lock_fd: int | None = None
        # What this object made (and removes again if the run is refused before it starts).
        self._created = False  # the folder
        self._made_lock = False  # the lock file
        self._started = False

    def __enter__(self) -> ResultsFolder:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def record_path(self, fixture: int, replay: int) -> Path:
        return self.records_dir / f"f{fixture:04d}-r{replay:05d}.json"

    # --- before writing ---------------------------------------------------------------------

    def check(
        self, manifest: Mapping[str, Any], identity_keys: Sequence[str], tasks: Sequence[MatchTask] = ()
    ) -> dict[tuple[int, int], dict[str, Any]]:
        """Take the folder's lock and check that this run can use the folder, writing nothing.

        Returns the records of those ``tasks`` the folder already holds (the resume), each
        checked: readable, of this version, of this run's seed. ``identity_keys`` name the
        manifest entries that must match (schedule text, root seed, settings...); others
        (command line, versions, replays) are this run's to update. Raises
        :class:`ResultsFolderError`; the folder is then as it was.
        """
        try:
            self._lock()
            self._check_manifest(manifest, identity_keys)
            records = self._finished(tasks)
            self._check_writable()
        except BaseException:
            self.close()
            raise
        return records

    def _lock(self) -> None:
        if self._lock_fd is not None:
            return
        if self.root.exists() and not self.root.is_dir():
            raise ResultsFolderError(
                f"{self.root}: not a folder; give --out a new folder or a results folder"
            )
        if self.root.is_dir():
            self._check_is_results_folder()
        else:
            try:
                self.root.mkdir(parents=True)
            except OSError as exc:
                raise ResultsFolderError(
                    f"{self.root}: cannot create the results folder ({describe(exc)}); "
                    "give --out a folder you can write"
                ) from None
            self._created = True
        if fcntl is None:  # pragma: no cover - no advisory locks on this platform
            return
        lock = self.root / self.LOCK
        while True:
            try:
                if lock.is_symlink():  # opening it would write the lock holder into the file it names
                    raise ResultsFolderError(
                        f"{lock}: a symbolic link, not this folder's lock file; remove it and run again"
                    )
                try:
                    fd = os.open(lock, os.O_RDWR | os.O_CREAT | os.O_EXCL | _NOFOLLOW, 0o666)
                    made = True
                except FileExistsError:
                    fd, made = os.open(lock, os.O_RDWR | _NOFOLLOW), False
            except OSError as exc:
                raise ResultsFolderError(
                    f"{self.root}: cannot write the results folder ({describe(exc)}); "
                    "give --out a folder you can write"
                ) from None
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError as exc:
                os.close(fd)
                if exc.errno in (errno.EAGAIN, errno.EACCES, errno.EWOULDBLOCK):
                    raise ResultsFolderError(
                        f"{self.root}: in use by another run{_holder(lock)}; wait for it to finish "
                        "(then run this command again to resume) or use another --out folder"
                    ) from None
                raise ResultsFolderError(
                    f"{lock}: cannot lock the results folder ({describe(exc)})"
                ) from None
            try:  # the file locked must still be the folder's lock (not one removed meanwhile)
                if os.fstat(fd).st_ino == os.stat(lock).st_ino:
                    self._lock_fd, self._made_lock = fd, made
                    return
            except FileNotFoundError:
                pass
            os.close(fd)

    def _check_is_results_folder(self) -> None:
        """Refuse to fill a folder of other files (a typo'd --out such as one's home folder)."""
        if (self.root / self.MANIFEST).exists() or self.records_dir.is_dir():
            return
        ours = {self.RECORDS, self.LOGS, self.LOCK, self.MANIFEST, STAMP} | {
            f"{name}.{ext}" for name in TABLES for ext in ("csv", "parquet")
        }
        others = sorted(p.name for p in self.root.iterdir() if p.name not in ours)
        if others:
            shown = ", ".join(others[:3]) + (", ..." if len(others) > 3 else "")
            raise ResultsFolderError(
                f"{self.root}: not a results folder (no {self.MANIFEST}; it holds {shown}); "
                "give --out a new or empty folder"
            )

    def _check_manifest(self, manifest: Mapping[str, Any], identity_keys: Sequence[str]) -> None:
        path = self.root / self.MANIFEST
        if not path.exists():
            return  # a new folder, or one whose manifest was deleted: its records are checked one by one
        what_to_do = (
            "it says which run the folder holds: restore it, or delete it to let this command adopt "
            "the folder (every record is then checked against this run's seeds), or use a new --out folder"
        )
        try:
            old = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            raise ResultsFolderError(f"{path}: cannot be read ({describe(exc)}); {what_to_do}") from None
        if not isinstance(old, dict):
            raise ResultsFolderError(f"{path}: not a manifest (a JSON object expected); {what_to_do}")
        versions = old.get("versions")
        made_by = versions.get("robocup97") if isinstance(versions, dict) else None
        here = manifest.get("versions", {}).get("robocup97")
        if old.get("format") != manifest.get("format") or made_by != here:
            raise ResultsFolderError(
                f"{self.root}: a results folder of robocup97 {made_by} (format {old.get('format')!r}); "
                f"this is robocup97 {here} (format {manifest.get('format')!r}), whose matches may differ: "
                "finish it with the robocup97 that made it, or use a new --out folder"
            )
        changed = [
            ref
            for ref, digest in (manifest.get("teams") or {}).items()
            if (old.get("teams") or {}).get(ref, digest) != digest
        ]
        if "teams" in identity_keys and changed:
            raise ResultsFolderError(
                f"{self.root}: the source of team {changed[0]!r} changed since this folder's matches were "
                "played (two versions of a team cannot share one results folder); restore it, or use a new "
                "--out folder"
            )
        for key in identity_keys:
            if old.get(key) != manifest.get(key):
                raise ResultsFolderError(
                    f"{self.root}: this results folder holds another run ({key} differs: "
                    f"{_short(old.get(key))} there, {_short(manifest.get(key))} now); "
                    "use a new --out folder or the same schedule, seed and settings"
                )

    def _finished(self, tasks: Sequence[MatchTask]) -> dict[tuple[int, int], dict[str, Any]]:
        records = {}
        seeds = {(t.fixture, t.replay): t.seed for t in tasks}
        logs = {(t.fixture, t.replay): t.log_path for t in tasks}
        done = self.done()
        beyond = sorted(done - seeds.keys()) if seeds else []
        if beyond:
            replays, example = max(r for _, r in done) + 1, self.record_path(*beyond[0]).name
            raise ResultsFolderError(
                f"{self.root}: holds {replays} replays' matches (e.g. {example}) and this run asks for "
                f"{max(r for _, r in seeds) + 1}: its tables would lose the others; ask for "
                f"--replays {replays} or more, or use a new --out folder"
            )
        for key in sorted(done & seeds.keys()):
            rec = self.load_record(*key)
            if rec["seed"] != seeds[key]:
                raise ResultsFolderError(
                    f"{self.record_path(*key)}: seed {rec['seed']!r} is not this run's "
                    f"{seeds[key]}; the folder holds another run's matches (changed by hand or by another "
                    "run): use a new --out folder"
                )
            if logs[key] is not None and not _whole_log(logs[key]):
                continue  # its log is missing or damaged: the match is played again (same seed, same match)
            records[key] = rec
        return records

    def _check_writable(self) -> None:
        """Create and remove a file where the run will write (permissions, a read-only disk)."""
        for folder in (self.root, self.records_dir):
            if not folder.is_dir():
                continue
            try:
                fd, name = tempfile.mkstemp(prefix=TEMP_PREFIX + "probe.", dir=folder)
                os.close(fd)
                os.unlink(name)
            except OSError as exc:
                raise ResultsFolderError(
                    f"{folder}: cannot write the results folder ({describe(exc)}); "
                    "give --out a folder you can write"
                ) from None

    # --- writing -------------------------------------------------------------------------------

    def start(self, manifest: Mapping[str, Any], *, logs: bool = False) -> None:
        """Begin writing (after :meth:`check`): clear a killed run's temporary files, make
        ``records/`` (and ``logs/``), write the manifest and say in the lock who holds it."""
        if self._lock_fd is None and fcntl is not None:
            raise RuntimeError("ResultsFolder.start() before check()")
        for folder in (self.root, self.records_dir, self.root / self.LOGS):
            for stale in folder.glob(TEMP_PREFIX + "*") if folder.is_dir() else ():
                stale.unlink()  # left by a run killed mid-write; the real file (if any) is intact
        try:  # the manifest first: a full disk here leaves the folder as it was
            atomic_write_json(self.root / self.MANIFEST, manifest)
            self._started = True
            self.records_dir.mkdir(exist_ok=True)
            if logs:
                (self.root / self.LOGS).mkdir(exist_ok=True)
        except OSError as exc:
            raise ResultsFolderError(
                f"{self.root / self.MANIFEST}: cannot be written ({describe(exc)}); nothing was played: "
                "free space (or fix the folder) and run the command again"
            ) from None
        if self._lock_fd is not None:
            holder = {
                "pid": os.getpid(),
                "host": socket.gethostname(),
                "since": manifest.get("written"),
                "command": " ".join(manifest.get("command", [])),
            }
            with contextlib.suppress(OSError):  # who holds the lock is a courtesy for the message
                os.ftruncate(self._lock_fd, 0)
                os.pwrite(self._lock_fd, json.dumps(holder).encode(), 0)

    def open(
        self, manifest: Mapping[str, Any], identity_keys: Sequence[str], tasks: Sequence[MatchTask] = ()
    ) -> dict[tuple[int, int], dict[str, Any]]:
        """:meth:`check` then :meth:`start`: the finished records of ``tasks``."""
        records = self.check(manifest, identity_keys, tasks)
        self.start(manifest, logs=bool(manifest.get("logs")))
        return records

    def close(self) -> None:
        """Release the lock. If the run never started, what this object made (the lock file, the
        folder) is removed again, so that a refused run leaves the folder as it was."""
        if not self._started:
            with contextlib.suppress(OSError):
                if self._made_lock or self._created:
                    (self.root / self.LOCK).unlink(missing_ok=True)  # while still holding it
                if self._created:
                    self.root.rmdir()
        self._created = self._made_lock = False
        if self._lock_fd is not None:
            os.close(self._lock_fd)  # closing releases the flock
            self._lock_fd = None

    def done(self) -> set[tuple[int, int]]:
        """(fixture, replay) of every finished match (every record file)."""
        out = set()
        for p in self.records_dir.glob("f*-r*.json"):
            match = self._RECORD_NAME.fullmatch(p.name)
            if match:
                out.add((int(match[1]), int(match[2])))
        return out

    def save_record(self, record: Mapping[str, Any]) -> None:
        atomic_write_json(self.record_path(record["fixture"], record["replay"]), record)

    def load_record(self, fixture: int, replay: int) -> dict[str, Any]:
        """The record of one finished match; :class:`ResultsFolderError` naming the file if it is
        damaged or of another version."""
        path = self.record_path(fixture, replay)
        replay_it = "delete it and run the same command again to play that match again"
        try:
            rec = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            raise ResultsFolderError(
                f"{path}: not a readable match record ({describe(exc)}); {replay_it}"
            ) from None
        if not isinstance(rec, dict):
            raise ResultsFolderError(f"{path}: not a match record (a JSON object expected); {replay_it}")
        if rec.get("format") != RECORD_FORMAT:
            raise ResultsFolderError(
                f"{path}: a match record of format {rec.get('format')!r}, from another robocup97 version "
                f"(this one reads format {RECORD_FORMAT}); use a new --out folder"
            )
        problem = record_problem(rec)
        if problem is None and (rec["fixture"], rec["replay"]) != (fixture, replay):
            problem = f"is of match {rec['fixture'], rec['replay']}"
        elif problem is not None and not problem.startswith("lacks"):
            problem = f"has {problem}"
        if problem is not None:
            raise ResultsFolderError(f"{path}: a damaged match record (it {problem}); {replay_it}")
        return rec

    def write_tables(self, frames: Mapping[str, pd.DataFrame]) -> None:
        """Each table as CSV and Parquet (pyarrow), atomically, then ``tables.json``: each file's
        digest. The stamp goes first and comes back last, so tables of two runs side by side (a
        write that failed half-way) are never read as one run's (:func:`read_tables`)."""
        stamp = self.root / STAMP
        stamp.unlink(missing_ok=True)
        for name, df in frames.items():
            atomic_write(self.root / f"{name}.csv", lambda tmp, df=df: df.to_csv(tmp, index=False))
            atomic_write(
                self.root / f"{name}.parquet",
                lambda tmp, df=df: df.to_parquet(tmp, engine="pyarrow", index=False),
            )
        atomic_write_json(stamp, {f: _digest(self.root / f) for f in _table_files()})


def read_tables(root: str | Path, fmt: str = "parquet") -> dict[str, pd.DataFrame]:
    """The tables of a finished results folder with their documented dtypes.

    ``fmt="parquet"`` (the default) reads them exactly as written. ``fmt="csv"`` reads the
    CSV files: every column gets its documented dtype, text columns keep their empty
    strings (a plain ``pd.read_csv`` reads an empty ``error`` or ``home_marks`` as NaN),
    fixed category sets (statuses, results, event kinds...) are restored, and a run's
    own categories (teams, stages) are the values present, sorted.
    """
    root = Path(root)
    if fmt not in ("parquet", "csv"):
        raise ValueError(f"fmt must be 'parquet' or 'csv', got {fmt!r}")
    _check_stamp(root, fmt)
    if fmt == "parquet":
        return {name: pd.read_parquet(root / f"{name}.parquet", engine="pyarrow") for name in TABLES}
    out = {}
    for name, columns in TABLES.items():
        raw = pd.read_csv(root / f"{name}.csv", dtype=str, keep_default_na=False)
        frame = {}
        for column, (dtype, _) in columns.items():
            text = raw[column]
            if dtype == "string":
                frame[column] = text.astype("string")
            elif dtype == "category":
                values = text.where(text != "")
                categories = _FIXED_CATEGORIES.get(column) or sorted(values.dropna().unique())
                frame[column] = pd.Categorical(values, categories=list(categories))
            elif dtype.startswith("datetime"):
                frame[column] = pd.to_datetime(text.where(text != "")).astype(dtype)
            elif dtype == "bool":
                frame[column] = text.map({"True": True, "False": False}).astype(bool)
            else:
                frame[column] = text.replace("", np.nan).astype(dtype)
        out[name] = pd.DataFrame(frame)
    return out


#: The tables' stamp: each table file's digest, written after them.
STAMP = "tables.json"


def _table_files() -> list[str]:
    return [f"{name}.{ext}" for name in TABLES for ext in ("csv", "parquet")]


def _digest(path: Path) -> str:
    import hashlib

    return hashlib.sha256(path.read_bytes()).hexdigest()


def _check_stamp(root: Path, fmt: str) -> None:
    """Refuse tables that are not one run's whole set (see :meth:`ResultsFolder.write_tables`)."""
    again = "run the command that made them again (it resumes, and rewrites the tables)"
    try:
        stamp = json.loads((root / STAMP).read_text(encoding="utf-8"))
    except FileNotFoundError:
        try:  # folders of manifest format 2 had no stamp
            old = json.loads((root / ResultsFolder.MANIFEST).read_text(encoding="utf-8")).get("format", 0) < 3
        except (OSError, ValueError, AttributeError, TypeError):
            old = False
        if old:
            return
        raise ResultsFolderError(
            f"{root}: no complete tables ({STAMP} missing: the run did not finish); {again}"
        ) from None
    except (OSError, ValueError) as exc:
        raise ResultsFolderError(f"{root / STAMP}: cannot be read ({describe(exc)}); {again}") from None
    for name in TABLES:
        file = f"{name}.{fmt}"
        try:
            same = isinstance(stamp, dict) and stamp.get(file) == _digest(root / file)
        except OSError as exc:
            raise ResultsFolderError(f"{root / file}: cannot be read ({describe(exc)}); {again}") from None
        if not same:
            raise ResultsFolderError(
                f"{root / file}: not the table {STAMP} names (tables of two runs side by side, or changed "
                f"since); {again}"
            )


def _whole_log(path: str) -> bool:
    """Whether a match log is there and reads back whole."""
    try:
        MatchLog.load(path)
    except (OSError, MatchLogError):
        return False
    return True


def _holder(lock: Path) -> str:
    """`` (pid 123 on host, since ...: command)`` from the lock file, or nothing."""
    try:
        h = json.loads(lock.read_text(encoding="utf-8"))
        return f" (pid {h['pid']} on {h['host']}, since {h['since']}: {h['command']})"
    except (OSError, ValueError, KeyError, TypeError):
        return ""


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) < 60 else text[:57] + "..."
