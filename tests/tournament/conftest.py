"""Shared helpers of the tournament tests: a short robocup97 schedule and the fake match player."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).parent
if str(HERE) not in sys.path:  # fakeplay must import by name in worker processes too
    sys.path.insert(0, str(HERE))


def no_team_check(ref: str) -> None:
    """Accept every team name (the fake player needs no real teams)."""
    return None


@pytest.fixture
def short_schedule():
    from robocup97.tournament import schedule

    return schedule.load("robocup97", team_check=no_team_check).with_settings(match_seconds=4.0)


def same_tables(a, b) -> None:
    """Two runs' tables are equal, timing columns aside."""
    import pandas as pd

    from robocup97.tournament import results

    pd.testing.assert_frame_equal(results.reproducible(a.matches), results.reproducible(b.matches))
    pd.testing.assert_frame_equal(a.events, b.events)
    pd.testing.assert_frame_equal(a.robots, b.robots)


#: The shipped teams are installed (robocup97_teams); a bare checkout's tests skip what needs them.
SHIPPED_TEAMS = importlib.util.find_spec("robocup97_teams.trackies") is not None
WANDERERS = f"{HERE / 'wanderers.py'}:Wanderers"
CRASHER = f"{HERE / 'wanderers.py'}:Crasher"
ROAMERS = f"{HERE / 'wanderers.py'}:Roamers"
#: Two user team files in a 3 s league: a faulty fixture and a friendly one.
USER_SCHEDULE = f"""
[tournament]
name = "user teams"
[settings]
match_seconds = 3.0
noise = "clean"
[[fixture]]
stage = "faulty"
home = "{WANDERERS}"
away = "{CRASHER}"
[[fixture]]
stage = "friendly"
home = "{WANDERERS}"
away = "{ROAMERS}"
"""


def snapshot(root) -> dict[str, bytes]:
    """Every file under ``root`` (hidden ones included) and its bytes: to show a folder did not change."""
    root = Path(root)
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}
