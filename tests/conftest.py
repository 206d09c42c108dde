"""Shared fixtures: short matches keep the suite fast; a clean clone compiles its kernels once."""

from __future__ import annotations

import subprocess
import sys

import pytest

import robocup97
from robocup97.referee import MatchRules


@pytest.fixture
def short_rules() -> MatchRules:
    return MatchRules(match_seconds=20.0)


@pytest.fixture
def env(short_rules):
    e = robocup97.parallel_env(rules=short_rules, info_mode="rich")  # rich: tests read the events
    e.reset(seed=0)
    return e


#: What the controller runs, side by side, before the test workers start on a clean clone:
#: the kernels of a match (each of Table 1's pairings; in one process, as the training world
#: takes the other core) and of the training world.
WARM_UPS = (
    "from robocup97.tournament.warmup import warm_up; warm_up('robocup97', processes=1)",
    "from robocup97.learning.trainer import train_shooting; train_shooting(2_000, 0, 'lem')",
)


def pytest_sessionstart(session: pytest.Session) -> None:
    """With several test workers and an empty numba cache, compile the kernels first.

    Otherwise every worker compiles the same kernels at once (about a minute of CPU each on
    the 2-core machine), and a test's subprocess started meanwhile compiles them once more.
    """
    config = session.config
    if hasattr(config, "workerinput") or not getattr(config.option, "numprocesses", None):
        return  # a worker, or one process: nothing would be compiled twice
    from robocup97.tournament.warmup import needs_compiling

    if needs_compiling():
        for warming in [subprocess.Popen([sys.executable, "-c", code]) for code in WARM_UPS]:
            warming.wait()
