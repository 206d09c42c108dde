"""Shared helpers of the tournament tests: a short robocup97 schedule and the fake match player."""

from __future__ import annotations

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
    from robocup97 import schedule

    return schedule.load("robocup97", team_check=no_team_check).with_settings(match_seconds=4.0)
