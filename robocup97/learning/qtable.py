"""Q-tables on disk: one ``.npz`` holding the values and their JSON metadata, validated on load.

A table file holds two arrays and nothing that needs pickle:

* ``q``: float64 ``(n_states, n_actions)``, the action values;
* ``meta``: a 0-d unicode array with a JSON object: ``state_space`` (which discrete
  state numbering the rows use), ``n_states``, ``n_actions``, ``actions`` (``"pws9"``),
  ``gamma``, ``steps`` (training steps), ``seed``, ``code_version`` and whatever the
  trainer adds (schedule, switches, settings).

:func:`load_table` refuses a file that is not such a table, or whose shape disagrees
with its metadata or with what the caller expects, with a :class:`TableError` that says
what was found and what was expected.
"""

from __future__ import annotations

import json
import os
import subprocess
import zipfile
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from robocup97.world.drive import PWS_PRIMITIVES

#: Name of the action set every table here uses: the nine PWS primitives.
PWS_ACTIONS = "pws9"
#: Metadata keys every table must carry.
REQUIRED_META = ("state_space", "n_states", "n_actions", "actions", "gamma", "steps", "seed", "code_version")


class TableError(ValueError):
    """A Q-table file that cannot be used: unreadable, malformed, or not the expected kind."""


@dataclass
class QTable:
    """Action values over a discrete state space and the record of how they were made."""

    values: np.ndarray
    meta: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.values = np.ascontiguousarray(self.values, dtype=np.float64)
        if self.values.ndim != 2:
            raise TableError(f"Q-values must be 2-D (states, actions), got shape {self.values.shape}")

    @property
    def n_states(self) -> int:
        return int(self.values.shape[0])

    @property
    def n_actions(self) -> int:
        return int(self.values.shape[1])

    @property
    def state_space(self) -> str:
        return str(self.meta.get("state_space", ""))


def code_version() -> str:
    """The package version, plus the git commit when run from a checkout (for table metadata)."""
    try:
        version = metadata.version("robocup97")
    except metadata.PackageNotFoundError:
        version = "unknown"
    here = Path(__file__).resolve().parent
    try:
        commit = subprocess.run(
            ["git", "-C", str(here), "rev-parse", "--short", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return version
    return f"{version}+g{commit}" if commit else version


def make_meta(
    state_space: str, values: np.ndarray, *, gamma: float, steps: int, seed: int, **extra: Any
) -> dict:
    """Metadata for a freshly trained table; ``extra`` must be JSON-able."""
    meta = {
        "state_space": state_space,
        "n_states": int(values.shape[0]),
        "n_actions": int(values.shape[1]),
        "actions": PWS_ACTIONS,
        "gamma": float(gamma),
        "steps": int(steps),
        "seed": int(seed),
        "code_version": code_version(),
    }
    meta.update(extra)
    json.dumps(meta)  # fail here, not at save time, if something is not JSON-able
    return meta


def save_table(table: QTable, path: str | os.PathLike) -> Path:
    """Write ``table`` to ``path`` (``.npz``) atomically: a crash never leaves half a file."""
    path = Path(path)
    missing = [k for k in REQUIRED_META if k not in table.meta]
    if missing:
        raise TableError(f"cannot save a Q-table without metadata {missing}")
    _check(table, str(path))
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as fh:
        np.savez_compressed(fh, q=table.values, meta=np.array(json.dumps(table.meta, sort_keys=True)))
    os.replace(tmp, path)
    return path


def load_table(
    path: str | os.PathLike, *, state_space: str | None = None, n_states: int | None = None
) -> QTable:
    """Read and validate a Q-table; ``state_space``/``n_states`` say what the caller expects.

    Raises :class:`TableError` naming the file and the problem: not an ``.npz`` table,
    missing arrays or metadata keys, values not finite, a shape that disagrees with the
    metadata, or a different state space or state count than expected.
    """
    path = Path(path)
    where = str(path)
    if not path.is_file():
        raise TableError(f"{where}: no such Q-table file")
    try:
        with np.load(path, allow_pickle=False) as data:
            names = set(data.files)
            if not {"q", "meta"} <= names:
                raise TableError(f"{where}: a Q-table needs arrays 'q' and 'meta', found {sorted(names)}")
            values = np.array(data["q"])
            meta_text = str(data["meta"][()])
    except TableError:
        raise
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as exc:
        raise TableError(f"{where}: not a readable .npz Q-table ({exc})") from exc
    try:
        meta = json.loads(meta_text)
    except json.JSONDecodeError as exc:
        raise TableError(f"{where}: metadata is not valid JSON ({exc})") from exc
    if not isinstance(meta, dict):
        raise TableError(f"{where}: metadata must be a JSON object, got {type(meta).__name__}")
    missing = [k for k in REQUIRED_META if k not in meta]
    if missing:
        raise TableError(f"{where}: metadata lacks {missing}")
    if not np.issubdtype(values.dtype, np.floating):
        raise TableError(f"{where}: Q-values must be floating point, got dtype {values.dtype}")
    try:
        table = QTable(values, meta)
    except TableError as exc:
        raise TableError(f"{where}: {exc}") from None
    _check(table, where)
    if state_space is not None and table.state_space != state_space:
        raise TableError(
            f"{where}: table is over state space {table.state_space!r}, expected {state_space!r}"
        )
    if n_states is not None and table.n_states != n_states:
        raise TableError(f"{where}: table has {table.n_states} states, expected {n_states}")
    return table


def _check(table: QTable, where: str) -> None:
    meta, (rows, cols) = table.meta, table.values.shape
    if meta.get("n_states") != rows or meta.get("n_actions") != cols:
        raise TableError(
            f"{where}: Q-values have shape {(rows, cols)} but the metadata says "
            f"{(meta.get('n_states'), meta.get('n_actions'))} (states, actions)"
        )
    if meta.get("actions") != PWS_ACTIONS or cols != len(PWS_PRIMITIVES):
        raise TableError(
            f"{where}: actions are {meta.get('actions')!r} x {cols}, expected "
            f"{PWS_ACTIONS!r} x {len(PWS_PRIMITIVES)} (the PWS primitives)"
        )
    if not np.all(np.isfinite(table.values)):
        raise TableError(f"{where}: Q-values contain NaN or infinity")
