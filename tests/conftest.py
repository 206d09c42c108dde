"""Shared fixtures: short matches keep the suite fast."""

from __future__ import annotations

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
