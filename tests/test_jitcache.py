"""The numba cache guard drops a module's cache exactly when a source it may inline changes."""

from __future__ import annotations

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
