"""The package's own names: PettingZoo's constructors where PettingZoo keeps them, the modules reachable."""

from __future__ import annotations

import subprocess
import sys
import types

from pettingzoo import AECEnv, ParallelEnv


def test_the_env_module_is_not_shadowed_by_a_function():
    # In a fresh interpreter: the import statement a user writes, nothing imported before it.
    code = "import robocup97.env as e; print(e.RoboCup97Env.__name__, e.ENV_ID)"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["RoboCup97Env", "robocup97_v0"]
    import robocup97
    import robocup97.env

    assert isinstance(robocup97.env, types.ModuleType) and robocup97.env is sys.modules["robocup97.env"]


def test_pettingzoo_constructors():
    import robocup97
    from robocup97 import robocup97_v0

    assert isinstance(robocup97.parallel_env(), ParallelEnv)
    assert isinstance(robocup97_v0.parallel_env(), ParallelEnv)
    assert isinstance(robocup97_v0.env(), AECEnv)  # the AEC view, as pettingzoo's envs ship it
    assert robocup97_v0.raw_env is robocup97.RoboCup97Env
    assert isinstance(robocup97.env.env(), AECEnv)


def test_every_subpackage_is_listed_for_setuptools():
    # pyproject.toml names its packages one by one: a subpackage missing there is missing from
    # a `pip install .` (an editable install would still find it).
    import tomllib
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    listed = set(tomllib.loads((root / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    on_disk = {".".join(p.parent.relative_to(root).parts) for p in (root / "robocup97").rglob("__init__.py")}
    assert on_disk - listed == set()
