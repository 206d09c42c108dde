"""``python -m robocup97.bench [AREA ...] [--quick]``: the speed benchmarks of every room.

Each area is a module ``robocup97.bench.<area>`` with ``run(quick: bool) -> None``
that prints its own figures (medians of repeats, ratios measured in the same run).
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import platform
import sys

import robocup97.bench as package

ORDER = ("world", "stages", "vision", "teams", "learning", "tournament")


def areas() -> list[str]:
    found = {m.name for m in pkgutil.iter_modules(package.__path__) if not m.name.startswith("_")}
    return [a for a in ORDER if a in found] + sorted(found - set(ORDER))


def main(argv: list[str] | None = None) -> int:
    known = areas()
    parser = argparse.ArgumentParser(prog="python -m robocup97.bench", description=__doc__)
    parser.add_argument(
        "area", nargs="*", choices=[[], *known], metavar="AREA", help=f"any of {known} (default: all)"
    )
    parser.add_argument("--quick", action="store_true", help="smaller runs, for a smoke check")
    args = parser.parse_args(argv)
    unknown = sorted(set(args.area) - set(known))
    if unknown:
        parser.error(f"unknown area {', '.join(unknown)}; expected any of {', '.join(known)}")
    machine = platform.processor() or platform.machine()
    print(f"# robocup97 benchmarks on {machine}, Python {platform.python_version()}")
    for area in args.area or known:
        print(f"\n## {area}")
        sys.stdout.flush()
        importlib.import_module(f"robocup97.bench.{area}").run(quick=args.quick)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
