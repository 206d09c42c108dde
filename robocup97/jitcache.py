"""Keep numba's on-disk cache honest for kernels that call kernels of other modules.

numba invalidates a cached function when *its own* source file changes, but not when a
function it calls (and inlines) from another file does: a cached training loop would go
on using yesterday's vision kernels or physics. :func:`guard` is called at the import
of such a module (before any of its kernels runs): it hashes the sources the kernels
depend on and, if they differ from the hash recorded beside the cache, deletes that
module's cache files so numba compiles afresh. The stamp also holds the name the module
was imported under: numba's cached kernels name the module that compiled them, so one file
imported under two names (a team file loaded by path, then by module name) would load
kernels that ask for a module that is not there.
"""

from __future__ import annotations

import hashlib
import sys
from collections.abc import Sequence
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent  # robocup97/


#: The package's kernel rooms: their sources, subpackages included (the vision geometry
#: is one), are what a kernel may inline from another file.
KERNEL_ROOMS: tuple[str, ...] = ("kit", "learning", "vision", "world")


def _dependency_hash(extra: Sequence[Path]) -> str:
    digest = hashlib.sha256()
    files = [_PACKAGE / "field.py", _PACKAGE / "jitcache.py"]
    for room in KERNEL_ROOMS:
        files += sorted((_PACKAGE / room).rglob("*.py"))
    files += [Path(p) for p in extra]
    for path in files:
        # The path within the package (two rooms may both hold an ``__init__.py``).
        name = path.relative_to(_PACKAGE) if path.is_relative_to(_PACKAGE) else path.name
        digest.update(str(name).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def guard(module_file: str, extra: Sequence[str | Path] = (), module: str | None = None) -> None:
    """Drop the numba cache of ``module_file`` if any source it may inline has changed
    (the package's kernel rooms, plus ``extra`` files: a team's own skill modules, say) or
    if it was last compiled under another module name. ``module``: the name this import
    gives the file (default: the caller's ``__name__``, as ``guard(__file__)`` at import is)."""
    if module is None:
        module = sys._getframe(1).f_globals.get("__name__", "")
    path = Path(module_file).resolve()
    cache = path.parent / "__pycache__"
    stamp = cache / f"{path.stem}.numba-deps"
    try:
        current = f"{module}\n{_dependency_hash([Path(p) for p in extra])}"
        if stamp.is_file() and stamp.read_text() == current:
            return
        for suffix in ("nbi", "nbc"):
            for stale in cache.glob(f"{path.stem}.*.{suffix}"):
                stale.unlink(missing_ok=True)
        cache.mkdir(exist_ok=True)
        stamp.write_text(current)
    except OSError:
        # A read-only install: numba then caches elsewhere or not at all; nothing to guard.
        return
