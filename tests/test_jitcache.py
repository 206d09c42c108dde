"""The numba cache guard drops a module's cache exactly when a source it may inline changes."""

from __future__ import annotations

import ast
import importlib
import subprocess
import sys
from pathlib import Path

import robocup97_teams

import robocup97
from robocup97 import jitcache


def test_cache_kept_while_sources_stay_and_dropped_when_one_changes(tmp_path):
    module, dependency = tmp_path / "kernels.py", tmp_path / "skills.py"
    module.write_text("# kernels\n")
    dependency.write_text("X = 1\n")
    cache = tmp_path / "__pycache__"
    cache.mkdir()
    compiled = cache / "kernels.step-12.py311.1.nbc"

    compiled.write_bytes(b"old")
    jitcache.guard(str(module), extra=[dependency])  # no stamp yet: dropped, stamp written
    assert not compiled.exists() and (cache / "kernels.numba-deps").is_file()

    compiled.write_bytes(b"fresh")
    jitcache.guard(str(module), extra=[dependency])
    assert compiled.exists()  # nothing changed: the cache stays

    dependency.write_text("X = 2\n")
    jitcache.guard(str(module), extra=[dependency])
    assert not compiled.exists()  # an inlined source changed: numba must compile afresh


def test_the_dependency_hash_covers_the_kernel_rooms_subpackages(tmp_path, monkeypatch):
    """A kernel inlined from a subpackage (the vision geometry's modules) drops the cache too."""
    nested = tmp_path / "vision" / "geometry" / "perspective.py"
    nested.parent.mkdir(parents=True)
    for path in (tmp_path / "field.py", tmp_path / "jitcache.py", nested):
        path.write_text("# kernels\n")
    monkeypatch.setattr(jitcache, "_PACKAGE", tmp_path)
    before = jitcache._dependency_hash([])
    nested.write_text("NEAR = 0.03\n")
    assert jitcache._dependency_hash([]) != before


ROOTS = {package.__name__: Path(package.__file__).parent for package in (robocup97, robocup97_teams)}


def _modules():
    for package, root in ROOTS.items():
        for path in sorted(root.rglob("*.py")):
            parts = (package, *path.relative_to(root).with_suffix("").parts)
            yield ".".join(parts).removesuffix(".__init__"), path


def _names(code) -> set[str]:
    """Global names a function's code (and the code nested in it) refers to."""
    names = set(code.co_names)
    for const in code.co_consts:
        if hasattr(const, "co_names"):
            names |= _names(const)
    return names


def _uses(expression: ast.expr | None, names: set[str]) -> bool:
    return expression is not None and any(
        isinstance(n, ast.Name) and n.id in names for n in ast.walk(expression)
    )


def _from_other_files(tree: ast.Module) -> set[str]:
    """Module-level names that come from the project's other files: imported, or computed
    from what was (``PF = ATTACKER_CAMERA.focal``)."""
    names = set()
    for node in tree.body:
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("robocup97"):
            names |= {alias.asname or alias.name for alias in node.names}
        elif isinstance(node, ast.Import):
            project = [alias for alias in node.names if alias.name.startswith("robocup97")]
            names |= {alias.asname or alias.name.split(".")[0] for alias in project}
        elif isinstance(node, ast.Assign | ast.AnnAssign) and _uses(node.value, names):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            names |= {n.id for t in targets for n in ast.walk(t) if isinstance(n, ast.Name)}
    return names


def _guards_its_cache(tree: ast.Module) -> bool:
    for node in tree.body:
        if isinstance(node, ast.Expr) and isinstance(node.value, ast.Call):
            func, args = node.value.func, node.value.args
            name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
            if name in ("guard", "guard_jit_cache") and args and getattr(args[0], "id", "") == "__file__":
                return True
    return False


def _cached_kernels(tree: ast.Module) -> list[str]:
    """Names of the module's functions decorated ``@njit(cache=True)`` (or ``jit``)."""
    names = []
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            for deco in node.decorator_list:
                cache = isinstance(deco, ast.Call) and any(
                    kw.arg == "cache" and getattr(kw.value, "value", False) is True for kw in deco.keywords
                )
                if cache:
                    names.append(node.name)
    return names


def test_every_module_whose_cached_kernels_use_another_file_guards_its_cache():
    """numba's cache does not notice a change in another file a kernel inlines (a kernel or a
    constant): every such module must call the guard at import."""
    unguarded, checked = [], 0
    for name, path in _modules():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        kernels = _cached_kernels(tree)
        if not kernels:
            continue
        module = importlib.import_module(name)
        imported = _from_other_files(tree)
        uses = sorted({n for k in kernels for n in _names(getattr(module, k).py_func.__code__) & imported})
        checked += 1
        if uses and not _guards_its_cache(tree):
            unguarded.append(f"{name} (its kernels use {', '.join(uses)})")
    assert checked >= 20  # the rooms with kernels were all found
    assert not unguarded, "modules to guard with robocup97.jitcache.guard(__file__): " + "; ".join(unguarded)


# --- one file, two importing names -------------------------------------------------------

KERNELS = """
from numba import njit

from robocup97 import jitcache

jitcache.guard(__file__)


@njit(cache=True)
def inner(x):
    return 2.0 * x


@njit(cache=True)
def outer(x):
    return inner(x) + 1.0
"""

#: Imports ``kern.py`` under the name in argv[1] (as the team loader imports a file by path,
#: or by its plain module name from its folder) and calls its cached kernel.
IMPORT_AS = """
import importlib.util, sys
name, path = sys.argv[1], sys.argv[2]
spec = importlib.util.spec_from_file_location(name, path)
module = importlib.util.module_from_spec(spec)
sys.modules[name] = module
spec.loader.exec_module(module)
print(module.outer(2.0))
"""


def test_a_file_imported_under_another_name_does_not_load_the_other_names_cache(tmp_path):
    # numba's cached kernels name the module that compiled them: the same file imported
    # later under another name (a team file loaded by path, then by module name) must not
    # load them (before the stamp held the name: ModuleNotFoundError: 'robocup97_user_team_...').
    path = tmp_path / "kern.py"
    path.write_text(KERNELS)
    for name in ("robocup97_user_team_kern_0", "kern", "robocup97_user_team_kern_0"):
        done = subprocess.run(
            [sys.executable, "-c", IMPORT_AS, name, str(path)], capture_output=True, text=True, timeout=300
        )
        assert done.returncode == 0 and done.stdout.split() == ["5.0"], (name, done.stderr[-400:])
    stamp = (tmp_path / "__pycache__" / "kern.numba-deps").read_text()
    assert "robocup97_user_team_kern_0" in stamp  # the last importing name is the stamp's
