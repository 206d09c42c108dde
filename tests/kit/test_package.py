"""The kit is a public part of robocup97: documented, small modules, no cycle, used by name."""

from __future__ import annotations

import ast
import importlib
import inspect
import pkgutil
from pathlib import Path

import robocup97_teams

import robocup97
import robocup97.kit

KIT = Path(robocup97.kit.__file__).parent
MODULES = sorted(m.name for m in pkgutil.iter_modules([str(KIT)]))


def _kit_imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out = set()
    for node in ast.walk(tree):  # function-level imports too: a cycle must not hide in one
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("robocup97.kit."):
            out.add(node.module.rsplit(".", 1)[1])
    return out


def test_the_kit_modules_import_each_other_without_a_cycle():
    graph = {m: _kit_imports(KIT / f"{m}.py") for m in MODULES}
    done: set[str] = set()

    def visit(m: str, path: tuple[str, ...]) -> None:
        assert m not in path, f"import cycle: {' -> '.join((*path, m))}"
        if m not in done:
            for n in graph[m]:
                visit(n, (*path, m))
            done.add(m)

    for m in MODULES:
        visit(m, ())


def test_no_module_of_the_package_or_the_shipped_teams_is_over_600_lines():
    roots = (Path(robocup97.__file__).parent, Path(robocup97_teams.__file__).parent)
    long = [str(p) for root in roots for p in root.rglob("*.py") if len(p.read_text().splitlines()) > 600]
    assert not long


def test_every_public_name_of_the_kit_is_documented_and_typed_where_python():
    undocumented, untyped = [], []
    for name in MODULES:
        module = importlib.import_module(f"robocup97.kit.{name}")
        assert module.__doc__, name
        for attr, value in vars(module).items():
            if attr.startswith("_") or getattr(value, "__module__", None) != module.__name__:
                continue
            function = getattr(value, "py_func", value)  # a compiled kernel: its Python source
            documented = inspect.getdoc(value if inspect.isclass(value) else function)
            if (inspect.isclass(value) or inspect.isfunction(function)) and not documented:
                undocumented.append(f"{name}.{attr}")
            if inspect.isfunction(value):  # plain Python (kernels take numba's types)
                hints = inspect.get_annotations(value)
                if "return" not in hints:
                    untyped.append(f"{name}.{attr}")
    assert not undocumented, undocumented
    assert not untyped, untyped


def test_the_shipped_teams_use_only_public_names_of_the_kit():
    private = []
    for path in Path(robocup97_teams.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("robocup97"):
                private += [f"{path.name}: {a.name}" for a in node.names if a.name.startswith("_")]
    assert not private
