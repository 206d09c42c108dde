"""Play one match: two teams + a seed -> a :class:`MatchResult`, with faulty teams turned into a status.

This package is the contract the tournament runner builds on (:func:`play_match`,
:class:`MatchResult`, :class:`MatchLog`, :class:`Status`). Its rooms:

* :mod:`robocup97.match.guard`: a team's guard: the statuses (``OK``, ``ERROR``,
  ``INVALID``, ``TIMEOUT``), the per-step time budget and overage bank, the hang watchdog;
* :mod:`robocup97.match.isolate`: the supervised match process (team code runs in a child
  the caller watches through a shared-memory marker, kills when it stalls, and blames the
  acting team when it dies);
* :mod:`robocup97.match.play`: the match loop and the forfeit rule (a side that faults
  loses whatever the score; both sides faulting in one step lose both);
* :mod:`robocup97.match.result`: :class:`MatchResult`;
* :mod:`robocup97.match.log`: :class:`MatchLog`, the per-step actions and state hashes
  that re-simulate a match without its teams;
* :mod:`robocup97.match.cli`: ``python -m robocup97.match HOME AWAY``.
"""

from __future__ import annotations

from robocup97.match.cli import main
from robocup97.match.guard import DEFAULT_OVERAGE_S, DEFAULT_STEP_BUDGET_S, Status
from robocup97.match.log import (
    LOG_FORMAT,
    LOGGED_PACKAGES,
    MatchLog,
    MatchLogError,
    lineup_from_dict,
    lineup_to_dict,
    package_versions,
    rules_from_dict,
    rules_to_dict,
)
from robocup97.match.play import PROGRESS_EVERY, play_match
from robocup97.match.result import SIDES, MatchResult

__all__ = [
    "DEFAULT_OVERAGE_S",
    "DEFAULT_STEP_BUDGET_S",
    "LOGGED_PACKAGES",
    "LOG_FORMAT",
    "PROGRESS_EVERY",
    "SIDES",
    "MatchLog",
    "MatchLogError",
    "MatchResult",
    "Status",
    "lineup_from_dict",
    "lineup_to_dict",
    "main",
    "package_versions",
    "play_match",
    "rules_from_dict",
    "rules_to_dict",
]
