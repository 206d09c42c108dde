"""Mutation testing of the modules a commit changed, under a time limit (mutmut; not run in CI).

    python tests/mutate.py                    # modules changed by the last commit (HEAD~1..HEAD)
    python tests/mutate.py --since main       # ... since another revision, working tree included
    python tests/mutate.py robocup97/calibration.py teams/trackies.py --minutes 10

mutmut plants one small change at a time (an operator, a constant, a condition) in every
function of the chosen modules and runs the tests that reach that function; a *survivor*
is a change no test noticed, which is where the next test belongs. The run happens in a
scratch folder holding links to the repository and a ``pyproject.toml`` whose
``[tool.mutmut]`` is this repository's with the chosen modules and their tests filled in,
so the repository stays clean and each run names exactly what it tested. ``teams/``
installs as ``robocup97_teams``: the scratch folder links it under that name so that
mutants of a team are the ones imported.

A module's tests are its mirror (``robocup97/a/b.py`` -> ``tests/a/test_b.py``,
``teams/_eyes.py`` -> ``tests/teams/test_eyes.py``); ``--importers`` adds every test file
that imports it by name, ``--tests`` names more. mutmut runs the chosen tests twice before
any mutant (to learn which test reaches which function, then a clean run), so slow test
files cost their time three times over. mutmut skips decorated functions, so numba kernels
(``@njit``) are not mutated: the score is that of the Python around them.

At the end it prints killed / survived / timed-out counts, the score (killed over tried)
and the survivors (``python -m mutmut show NAME`` in the scratch folder shows one).
Run it niced on a shared machine; ``--minutes`` stops it and reports what it has done.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: Source folders as they are imported: robocup97 is itself, teams/ installs as robocup97_teams.
PACKAGES = {"robocup97": "robocup97", "teams": "robocup97_teams"}


def changed_modules(since: str) -> list[str]:
    """The .py files under the source folders that differ between ``since`` and the working tree."""
    out = subprocess.run(
        ["git", "diff", "--name-only", since, "--", *PACKAGES],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    return sorted(p for p in out.split() if p.endswith(".py") and (ROOT / p).is_file())


def dotted(module: str) -> str:
    """``teams/_eyes.py`` -> ``robocup97_teams._eyes`` (the name tests import it by)."""
    top, *rest = Path(module).with_suffix("").parts
    name = ".".join([PACKAGES[top], *rest])
    return name.removesuffix(".__init__")


def tests_of(module: str, importers: bool) -> list[str]:
    """The mirror test file of ``module`` and, with ``importers``, every test file that imports
    it by name."""
    top, *rest = Path(module).parts
    stem = Path(rest[-1]).stem.lstrip("_")
    folder = Path("tests", *rest[:-1]) if top == "robocup97" else Path("tests", top, *rest[:-1])
    found = {folder / f"test_{stem}.py"} & set(Path(p).relative_to(ROOT) for p in ROOT.glob("tests/**/*.py"))
    if not importers:
        return sorted(str(p) for p in found)
    name = dotted(module)
    parent, _, leaf = name.rpartition(".")
    imports = re.compile(
        rf"(import {re.escape(name)}\b|from {re.escape(name)} import"
        + (rf"|from {re.escape(parent)} import [^\n]*\b{re.escape(leaf)}\b)" if parent else ")")
    )
    for path in ROOT.glob("tests/**/test_*.py"):
        if imports.search(path.read_text(encoding="utf-8")):
            found.add(path.relative_to(ROOT))
    return sorted(str(p) for p in found)


def scratch_config(modules: list[str], tests: list[str]) -> str:
    """This repository's pyproject.toml with ``[tool.mutmut]`` set for ``modules`` and ``tests``."""
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    base = tomllib.loads(text).get("tool", {}).get("mutmut", {})
    own = {
        **base,
        "source_paths": list(PACKAGES.values()),
        "only_mutate": [str(Path(PACKAGES[Path(m).parts[0]], *Path(m).parts[1:])) for m in modules],
        "pytest_add_cli_args_test_selection": tests,
    }
    body = "\n".join(f"{key} = {json.dumps(value)}" for key, value in own.items())
    text = re.sub(r"(?ms)^\[tool\.mutmut\]\n.*?(?=^\[|\Z)", "", text)
    return text + f"\n[tool.mutmut]\n{body}\n"


def prepare(scratch: Path, modules: list[str], tests: list[str]) -> None:
    """A scratch folder of links to the repository, with its own pyproject.toml."""
    scratch.mkdir(parents=True, exist_ok=True)
    for name in ("robocup97", "tests", "tournaments", "README.md", "docs", "examples"):
        link = scratch / name
        if not link.exists():
            link.symlink_to(ROOT / name)
    if not (scratch / "robocup97_teams").exists():
        (scratch / "robocup97_teams").symlink_to(ROOT / "teams")
    (scratch / "pyproject.toml").write_text(scratch_config(modules, tests), encoding="utf-8")


def tally(scratch: Path) -> tuple[dict[str, int], list[str]]:
    """Mutants tried, by mutmut's verdict, and the names of those no test killed."""
    from mutmut.stats import status_by_exit_code

    counts: dict[str, int] = {}
    survivors = []
    for meta in (scratch / "mutants").glob("**/*.py.meta"):
        for name, code in json.loads(meta.read_text(encoding="utf-8"))["exit_code_by_key"].items():
            status = status_by_exit_code[code]
            if status == "not checked":
                continue  # not reached before the time limit
            counts[status] = counts.get(status, 0) + 1
            if status in ("survived", "no tests"):
                survivors.append(name)
    return counts, sorted(survivors)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("modules", nargs="*", help="source files (default: those changed since --since)")
    parser.add_argument("--since", default="HEAD~1", help="git revision the change is measured from")
    parser.add_argument("--tests", nargs="*", default=[], help="more test files to run against the mutants")
    parser.add_argument("--importers", action="store_true", help="also every test file importing a module")
    parser.add_argument("--minutes", type=float, default=20.0, help="time limit of the mutmut run")
    parser.add_argument("--scratch", type=Path, default=ROOT / ".mutants", help="scratch folder (kept)")
    parser.add_argument("--fresh", action="store_true", help="forget the previous run's results")
    args = parser.parse_args(argv)

    modules = args.modules or changed_modules(args.since)
    bad = [m for m in modules if Path(m).parts[0] not in PACKAGES or not (ROOT / m).is_file()]
    if bad:
        parser.error(f"not a source file under {' or '.join(PACKAGES)}/: {', '.join(bad)}")
    if not modules:
        print(f"no source module changed since {args.since}")
        return 0
    tests = sorted({t for m in modules for t in tests_of(m, args.importers)} | set(args.tests))
    if not tests:
        parser.error(f"no test file found for {', '.join(modules)}; name some with --tests")
    print("mutating:", *modules, "\ntests:", *tests, sep="\n  ")
    if args.fresh:
        shutil.rmtree(args.scratch, ignore_errors=True)
    prepare(args.scratch, modules, tests)
    command = [sys.executable, "-m", "mutmut", "run", "--max-children", str(os.cpu_count() or 1)]
    run = subprocess.Popen(command, cwd=args.scratch, start_new_session=True)
    try:
        run.wait(timeout=args.minutes * 60)
    except subprocess.TimeoutExpired:
        os.killpg(run.pid, signal.SIGTERM)  # mutmut and the workers it forked
        run.wait()
        print(f"\nstopped at the time limit of {args.minutes:g} minutes")
    counts, survivors = tally(args.scratch)
    tried = sum(counts.values())
    print("\nsurvivors:", *survivors, sep="\n  ")
    score = f"{100 * counts.get('killed', 0) / tried:.1f} %" if tried else "n/a"  # of every mutant tried
    print(f"\ntried {tried}: " + ", ".join(f"{v} {k}" for k, v in counts.items()) + f"; score {score}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
