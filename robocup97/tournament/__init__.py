"""The tournament runner: a schedule -> seeded matches (here, in local processes or on Dask) -> tables.

``python -m robocup97.tournament`` with no arguments replays the Trackies' RoboCup-97
matches (``tournaments/robocup97.toml``, the paper's Table 1) once and prints the
simulated scores beside the 1997 ones. ``--help`` lists the options.

From Python::

    from robocup97.tournament import run
    res = run("robocup97", replays=20, seed=1, workers=2)
    res.matches, res.events, res.robots     # pandas DataFrames, see robocup97.tournament.results
    print(res.summary())

Its rooms:

* :mod:`robocup97.tournament.schedule`: a TOML schedule validated into fixtures and match settings;
* :mod:`robocup97.tournament.results`: the three tables and their column types;
* :mod:`robocup97.tournament.task`: one match's task, seed and record (what a worker does);
* :mod:`robocup97.tournament.runner`: :func:`run` and the local workers (supervised match
  processes, :mod:`robocup97.match.isolate`);
* :mod:`robocup97.tournament.cluster`: a Dask cluster as the workers (address, connection,
  a cluster that loses its workers);
* :mod:`robocup97.tournament.store`: the results folder (manifest, records, tables) and resume
  (:func:`read_tables` reads a folder's tables back);
* :mod:`robocup97.tournament.views`: :class:`TournamentResult`, Table 1, the per-fixture
  summary, the standings;
* :mod:`robocup97.tournament.figure`: the results figure;
* :mod:`robocup97.tournament.cli`: the command.

Determinism: the match of fixture ``f`` in replay ``r`` is seeded from
``numpy.random.SeedSequence(root_seed, spawn_key=(f, r))`` and nothing else, so the
tables are the same whichever worker played which match, in whatever order (only the
``wall_time`` and ``cpu_time`` columns differ between runs).
"""

from __future__ import annotations

from robocup97.tournament.cli import MAX_FORFEIT_LINES, main
from robocup97.tournament.figure import plot
from robocup97.tournament.runner import DEFAULT_SCHEDULE, run
from robocup97.tournament.store import IDENTITY_KEYS, VERSIONED, read_tables
from robocup97.tournament.task import MatchTask, match_seed, play_match_default, play_task
from robocup97.tournament.views import (
    BOOTSTRAP_RESAMPLES,
    FORMATS,
    POINTS_DRAW,
    POINTS_WIN,
    SUMMARY_STREAM,
    TournamentResult,
    format_frame,
    scorers,
    standings,
    summary,
    summary_view,
    table1,
)

__all__ = [
    "BOOTSTRAP_RESAMPLES",
    "DEFAULT_SCHEDULE",
    "FORMATS",
    "IDENTITY_KEYS",
    "MAX_FORFEIT_LINES",
    "POINTS_DRAW",
    "POINTS_WIN",
    "SUMMARY_STREAM",
    "VERSIONED",
    "MatchTask",
    "TournamentResult",
    "format_frame",
    "main",
    "match_seed",
    "play_match_default",
    "play_task",
    "plot",
    "read_tables",
    "run",
    "scorers",
    "standings",
    "summary",
    "summary_view",
    "table1",
]
