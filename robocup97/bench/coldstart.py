"""A new user's first run: the main job in a fresh venv from a fresh copy, then the same again.

The tree (``robocup97``, ``teams``, ``tournaments``, ``pyproject.toml``, the README) is
copied without any ``__pycache__`` into a temporary folder and installed (not editable)
into a new venv whose ``.pth`` points at this interpreter's installed dependencies: so
robocup97 and its numba cache are fresh, numpy and pymunk are not. Then the main job
(``python -m robocup97.tournament``, or the ``--args`` given) runs twice. The first run
compiles every kernel; the second loads them from the cache. Both are timed in wall and
CPU time (the child's own and its match processes'), and the first run's announcement line
is shown. ``--warm-up-processes 1,2`` measures each warm-up (one process, then two at once:
``python -m robocup97.tournament --warm-up-processes N``) in a fresh install of its own, one
after the other in one run, so the two are compared at the same load.

Issue target: the first run within 2x the second.
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

_TREE = Path(__file__).resolve().parents[2]
_COPIED = ("robocup97", "teams", "tournaments", "pyproject.toml", "README.md")


def _dependency_dirs() -> list[str]:
    """Where this interpreter's numpy, numba and pymunk are installed (not robocup97)."""
    import importlib.util

    dirs = []
    for name in ("numpy", "numba", "pymunk", "pandas", "pettingzoo"):
        spec = importlib.util.find_spec(name)
        if spec is not None and spec.origin is not None:
            dirs.append(str(Path(spec.origin).parents[1]))
    return list(dict.fromkeys(dirs))


def fresh_install(folder: Path, tree: Path = _TREE) -> Path:
    """A fresh copy of ``tree`` (default: this one) in ``folder`` installed in a new venv; its Python."""
    source = folder / "src"
    source.mkdir()
    skip = shutil.ignore_patterns("__pycache__", "*.pyc", "*.nbi", "*.nbc", "*.numba-deps")
    for name in _COPIED:
        path = tree / name
        if path.is_dir():
            shutil.copytree(path, source / name, ignore=skip)
        elif path.exists():
            shutil.copy2(path, source / name)
    venv = folder / "venv"
    # No pip of its own: the installed dependencies' pip and setuptools build the copy.
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    python = venv / "bin" / "python"
    purelib = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        check=True, capture_output=True, text=True,
    ).stdout.strip()  # fmt: skip
    # The dependencies as installed here: the folder(s) numpy, numba and pymunk come from.
    (Path(purelib) / "_installed_dependencies.pth").write_text("\n".join(_dependency_dirs()) + "\n")
    built = subprocess.run(
        [str(python), "-m", "pip", "install", "--quiet", "--no-deps", "--no-build-isolation", str(source)],
        cwd=folder, capture_output=True, text=True,
    )  # fmt: skip
    if built.returncode != 0:
        raise RuntimeError(f"installing the fresh copy failed:\n{built.stderr}")
    return python


def timed_run(python: Path, args: list[str], cwd: Path) -> tuple[float, float, str]:
    """Wall and CPU seconds of ``python -m robocup97.tournament ARGS`` and its stderr."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_CACHE")}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(
        [str(python), "-m", "robocup97.tournament", *args], cwd=cwd, env=env, capture_output=True, text=True
    )
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise RuntimeError(f"the run failed ({done.returncode}):\n{done.stderr}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, done.stderr


def run(
    quick: bool = False,
    *,
    args: list[str] | None = None,
    tree: Path = _TREE,
    warm_ups: Sequence[int | None] = (None,),
) -> None:
    job = args if args is not None else (["--match-seconds", "60"] if quick else [])
    print(f"main job: python -m robocup97.tournament {shlex.join(job)} from {tree}")
    for n in warm_ups:
        warming = [] if n is None else ["--warm-up-processes", str(n)]
        print(f"{'the default warm-up' if n is None else f'warm-up in {n} process(es)'}, in a fresh install:")
        print(f"  load average before {os.getloadavg()[0]:.2f}")
        with tempfile.TemporaryDirectory(prefix="robocup97-coldstart-") as tmp:
            folder = Path(tmp)
            python = fresh_install(folder, tree)
            first = timed_run(python, [*job, *warming], folder)
            second = timed_run(python, job, folder)
        _report(first, second)


def _report(first: tuple[float, float, str], second: tuple[float, float, str]) -> None:
    for name, (wall, cpu, _) in (("first run (compiles)", first), ("second run (cached)", second)):
        print(f"  {name:22s} wall {wall:7.1f} s   CPU {cpu:7.1f} s")
    print(
        f"  first / second: wall {first[0] / second[0]:.2f}x, CPU {first[1] / second[1]:.2f}x (target <= 2x)"
    )
    said = [line for line in first[2].splitlines() if "compiling" in line]
    print(f"  the first run said: {said[0] if said else '(nothing about compiling)'}")
    # What calibrates robocup97.tournament.warmup.COMPILE_PER_PROBE: the announced estimate against the
    # first run's extra wall time.
    extra = first[0] - second[0]
    estimate = re.search(r"about (\d+) s", said[0]) if said else None
    if estimate:
        print(
            f"  extra wall time of the first run {extra:.0f} s; announced {estimate[1]} s "
            f"(actual / announced {extra / float(estimate[1]):.2f})"
        )
    print(f"  load average after {os.getloadavg()[0]:.2f}")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m robocup97.bench.coldstart", description=__doc__.splitlines()[0]
    )
    p.add_argument("--quick", action="store_true", help="60 s matches instead of the main job's 600 s")
    p.add_argument("--args", help="the tournament's arguments instead (one quoted string)")
    p.add_argument("--tree", type=Path, default=_TREE, help="another checkout to measure")
    p.add_argument(
        "--warm-up-processes",
        metavar="N[,N]",
        help="measure each warm-up, e.g. 1,2 (one process, then two), each in a fresh install",
    )
    a = p.parse_args(argv)
    warm_ups: list[int | None] = [None]
    if a.warm_up_processes:
        try:
            warm_ups = [int(n) for n in a.warm_up_processes.split(",")]
        except ValueError:
            p.error(f"--warm-up-processes: expected numbers such as 1,2, got {a.warm_up_processes!r}")
    run(a.quick, args=shlex.split(a.args) if a.args is not None else None, tree=a.tree, warm_ups=warm_ups)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
