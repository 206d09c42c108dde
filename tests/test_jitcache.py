"""The numba cache guard drops a module's cache exactly when a source it may inline changes."""

from __future__ import annotations

import ast
import importlib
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


# --- the first run ----------------------------------------------------------------------


class _Index:
    def __init__(self, entries):
        self.entries = entries

    def _load_index(self):
        return self.entries


def _with_indexes(monkeypatch, entries_of):
    """Give each sentinel kernel a cache index of ``entries_of(name)`` entries."""
    for module, name in jitcache.SENTINELS:
        kernel = getattr(importlib.import_module(module), name)
        monkeypatch.setattr(kernel._cache, "_cache_file", _Index(entries_of(name)))


def test_needs_compiling_when_any_sentinel_kernel_has_no_cache_entry(monkeypatch):
    _with_indexes(monkeypatch, lambda name: {"signature": "entry"})
    assert not jitcache.needs_compiling()
    _with_indexes(monkeypatch, lambda name: {} if name == "_geometric_frame" else {"signature": "entry"})
    assert jitcache.needs_compiling()


def test_warm_up_does_nothing_when_every_kernel_is_cached(monkeypatch):
    monkeypatch.setattr(jitcache, "needs_compiling", lambda: False)
    said = []
    assert jitcache.warm_up("robocup97", announce=said.append) == 0.0
    assert said == []


def test_warm_up_says_so_once_and_plays_each_pairing_of_the_schedule_briefly(monkeypatch):
    import robocup97.match

    played = []
    monkeypatch.setattr(jitcache, "needs_compiling", lambda: True)
    monkeypatch.setattr(jitcache, "_probe_seconds", lambda: 0.1)
    monkeypatch.setattr(
        robocup97.match,
        "play_match",
        lambda home, away, **kw: played.append((home, away, kw["rules"].match_seconds, kw["vision_path"])),
    )
    said = []
    jitcache.warm_up("robocup97", vision="pixels", announce=said.append)
    assert len(said) == 1 and "compiling" in said[0]
    assert f"about {jitcache.COMPILE_PER_PROBE * 0.1:.0f} s" in said[0]
    # Table 1: five fixtures, the Trackies at home in each, USC Dreamteam met twice.
    aways = [away.rsplit(":", 1)[-1] for _, away, _, _ in played]
    assert len(played) == 4 and len(set(aways)) == 4
    assert {seconds for *_, seconds, _ in played} == {jitcache.WARM_UP_SECONDS}
    assert {path for *_, path in played} == {"pixels"}
