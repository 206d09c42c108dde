"""Atomic files: a reader sees a file complete or not at all, never half-written.

Each file is written to a temporary file in the same folder (so the final
:func:`os.replace` is atomic on one file system), fsync'ed, then moved into place. A
run killed at any moment leaves each file either complete or absent, and a failed
write or replace leaves any previous file intact. The results folder
(:mod:`robocup97.tournament.store`) and match logs are written this way.
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

#: Name prefix of the temporary files (a folder's leftovers from a killed run start with it).
TEMP_PREFIX = ".tmp-"
#: The process's file-creation mask (read once: os.umask can only be read by setting it).
_UMASK = os.umask(0o022)
os.umask(_UMASK)


def atomic_write(path: str | Path, write: Callable[[Path], None]) -> None:
    """Create ``path`` by ``write(temp_path)`` then :func:`os.replace`: readers never see a partial file.

    The temporary file sits in the same folder (so the replace is atomic on one file
    system) and is fsync'ed first. If writing or replacing fails, the temporary file is
    removed and any previous ``path`` is left as it was.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(prefix=TEMP_PREFIX + path.name + ".", dir=path.parent)
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        write(tmp)
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes 0600; results are ordinary files
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise


def atomic_write_text(path: str | Path, text: str) -> None:
    atomic_write(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))


def atomic_write_json(path: str | Path, obj: Any) -> None:
    atomic_write_text(path, json.dumps(obj, indent=1, sort_keys=True) + "\n")


def can_create(path: str | Path) -> bool:
    """Whether a file can be created at ``path``: its folder exists and is writable (checked
    before a long run, so that its output does not fail at the end)."""
    path = Path(path)
    return path.parent.is_dir() and os.access(path.parent, os.W_OK) and not path.is_dir()
