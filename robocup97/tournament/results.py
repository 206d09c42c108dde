"""Tournament results: tidy pandas tables and their stable column types.

Three tables, one row per thing (see :data:`MATCH_COLUMNS`, :data:`EVENT_COLUMNS`,
:data:`ROBOT_COLUMNS` for every column's meaning):

* ``matches``: one row per match played (fixture x replay);
* ``events``: one row per referee event (kick-off, goal, half time, stuck-ball restart, full time);
* ``robots``: one row per robot per match.

Rows are always sorted by (fixture, replay[, ...]) and built from per-match *records*
(plain JSON dicts made by the worker that played the match), so the tables do not
depend on the order in which workers finished.

The results folder that keeps records and tables on disk (``--out DIR``) is
:mod:`robocup97.tournament.store`.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

#: Statuses a team can end a match with (the teams room's guard sets them).
STATUSES: tuple[str, ...] = ("OK", "ERROR", "INVALID", "TIMEOUT")
#: Match results, from the home team's side.
RESULTS: tuple[str, ...] = ("W", "D", "L")
#: Referee event kinds.
EVENT_KINDS: tuple[str, ...] = ("kickoff", "goal", "half_time", "stuck_restart", "full_time")
SIDES: tuple[str, ...] = ("home", "away")
#: Which team forfeited: nobody, one side, or both (a match that could not be played at all).
FORFEITS: tuple[str, ...] = ("none", "home", "away", "both")
TEAM_SIZE = 5
#: Version of the per-match record (:mod:`robocup97.tournament.task` writes it, the results
#: folder keeps it); 2 added the team names and the references as written.
RECORD_FORMAT = 3
#: Keys every record has (what :func:`tables` reads; ``date``, ``stage``, ``error`` and
#: ``cpu_time`` may be absent or null).
RECORD_KEYS: tuple[str, ...] = (
    "format",
    "fixture",
    "replay",
    "seed",
    "home",
    "away",
    "home_name",
    "away_name",
    "home_marks",
    "away_marks",
    "home_goals",
    "away_goals",
    "home_own_goals",
    "away_own_goals",
    "home_own_goals_last_touch",
    "away_own_goals_last_touch",
    "home_status",
    "away_status",
    "forfeit",
    "home_dropout",
    "away_dropout",
    "steps",
    "wall_time",
    "events",
    "robots",
)
AGENTS: tuple[str, ...] = tuple(f"{side}_{k}" for side in SIDES for k in range(TEAM_SIZE))

#: Column -> (dtype, meaning) of the ``matches`` table. Categorical dtypes are filled in per run.
MATCH_COLUMNS: dict[str, tuple[str, str]] = {
    "fixture": ("int32", "index of the fixture in the schedule, from 0"),
    "replay": ("int32", "index of the seeded replay of the whole schedule, from 0"),
    "seed": ("int64", "the match seed, from SeedSequence(root, spawn_key=(fixture, replay))"),
    "date": ("datetime64[ms]", "fixture date (NaT when the schedule gives none)"),
    "stage": ("category", "fixture stage (preliminary, final, ...)"),
    "home": (
        "category",
        "home team reference as written in the schedule (short name, module:attr or file.py:attr)",
    ),
    "away": ("category", "away team reference as written in the schedule"),
    "home_name": (
        "category",
        "the home team's own name (e.g. Trackies); home_name and away_name share one category set",
    ),
    "away_name": ("category", "the away team's own name"),
    "home_marks": (
        "string",
        "marks on the home team's play, comma-separated (truth: privileged observations; onboard: "
        "a camera on board, off the radio link)",
    ),
    "away_marks": ("string", "marks on the away team's play"),
    "home_goals": ("int16", "goals credited to the home team (own goals by the away team included)"),
    "away_goals": ("int16", "goals credited to the away team"),
    "home_own_goals": (
        "int16",
        "of home_goals, the away team's own goals as football credits them (the referee's rule: a "
        "deflected shot that was going in is the shooter's goal)",
    ),
    "away_own_goals": ("int16", "of away_goals, the home team's own goals as football credits them"),
    "home_own_goals_last_touch": ("int16", "of home_goals, those an away robot touched last"),
    "away_own_goals_last_touch": ("int16", "of away_goals, those a home robot touched last"),
    "result": ("category", "W / D / L from the home team's side, after the forfeit rule (a forfeit loses)"),
    "home_status": ("category", "OK / ERROR / INVALID / TIMEOUT"),
    "away_status": ("category", "OK / ERROR / INVALID / TIMEOUT"),
    "forfeit": ("category", "none / home / away / both: who forfeited the match"),
    "error": ("string", "the fault message of a forfeit (empty when none)"),
    "home_dropout": ("float64", "mean fraction of the home robots' camera frames corrupted by the link"),
    "away_dropout": ("float64", "same for the away robots"),
    "steps": ("int32", "control steps played (18,000 for a full ten-minute match)"),
    "wall_time": ("float64", "seconds of wall-clock time the match took (not reproducible)"),
    "cpu_time": ("float64", "CPU seconds the worker process spent on the match (not reproducible)"),
}
EVENT_COLUMNS: dict[str, tuple[str, str]] = {
    "fixture": ("int32", "fixture index"),
    "replay": ("int32", "replay index"),
    "step": ("int32", "control step of the event"),
    "time": ("float64", "match time in seconds"),
    "minute": ("int16", "match minute as a referee writes it: 1 for the first 60 seconds"),
    "kind": ("category", "kickoff / goal / half_time / stuck_restart / full_time"),
    "side": (
        "category",
        "home / away: the team the event is for (the team credited, for a goal); NA if none",
    ),
    "team": ("category", "that team's own name (as matches.home_name); NA if none"),
    "team_spec": ("category", "that team's reference as written in the schedule; NA if none"),
    "robot": ("category", "agent name (home_0 .. away_4) of the robot involved: for a goal the scorer"),
    "own_goal": ("bool", "a goal whose scorer defends that goal (football's own goal)"),
    "last_touch": ("category", "for a goal, the agent that touched the ball last; NA otherwise"),
    "last_touch_own_goal": ("bool", "a goal that the last toucher put into its own team's goal"),
}
ROBOT_COLUMNS: dict[str, tuple[str, str]] = {
    "fixture": ("int32", "fixture index"),
    "replay": ("int32", "replay index"),
    "robot": ("category", "agent name, home_0 .. away_4"),
    "side": ("category", "home / away"),
    "team": ("category", "the robot's team's own name (as matches.home_name)"),
    "team_spec": ("category", "its team's reference as written in the schedule"),
    "role": ("category", "attacker / goalie"),
    "distance": ("float64", "metres driven"),
    "touches": ("int32", "ball touches"),
    "shots": ("int32", "touches that sent the ball toward the opponents' goal"),
    "frames_corrupted": ("int32", "camera frames the link corrupted (0 for on-board vision)"),
    "dropout": ("float64", "frames_corrupted / steps"),
}
TABLES: dict[str, dict[str, tuple[str, str]]] = {
    "matches": MATCH_COLUMNS,
    "events": EVENT_COLUMNS,
    "robots": ROBOT_COLUMNS,
}


# --- records: what a valid one holds ---------------------------------------------------------

_INT16 = 2**15 - 1
_INT32 = 2**31 - 1


def _is_int(x: Any, low: int, high: int) -> bool:
    return isinstance(x, int) and not isinstance(x, bool) and low <= x <= high


def _is_number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and bool(np.isfinite(x))


_RECORD_FIELDS: dict[str, tuple[Any, str]] = {
    "fixture": (lambda x: _is_int(x, 0, _INT32), "an int >= 0"),
    "replay": (lambda x: _is_int(x, 0, _INT32), "an int >= 0"),
    "seed": (lambda x: _is_int(x, 0, 2**63 - 1), "an int >= 0"),
    "home_goals": (lambda x: _is_int(x, 0, _INT16), f"a goal count, an int 0-{_INT16}"),
    "away_goals": (lambda x: _is_int(x, 0, _INT16), f"a goal count, an int 0-{_INT16}"),
    **{
        f"{side}_own_goals{convention}": (lambda x: _is_int(x, 0, _INT16), f"a goal count, an int 0-{_INT16}")
        for side in SIDES
        for convention in ("", "_last_touch")
    },
    "home_status": (lambda x: x in STATUSES, f"one of {', '.join(STATUSES)}"),
    "away_status": (lambda x: x in STATUSES, f"one of {', '.join(STATUSES)}"),
    "forfeit": (lambda x: x in FORFEITS, f"one of {', '.join(FORFEITS)}"),
    "home_dropout": (lambda x: _is_number(x) and 0 <= x <= 1, "a fraction 0-1"),
    "away_dropout": (lambda x: _is_number(x) and 0 <= x <= 1, "a fraction 0-1"),
    "steps": (lambda x: _is_int(x, 0, _INT32), "a step count, an int >= 0"),
    "wall_time": (_is_number, "seconds, a number"),
    **{key: (lambda x: isinstance(x, str), "a string") for key in ("home", "away", "home_name", "away_name")},
    **{
        key: (lambda x: isinstance(x, list) and all(isinstance(m, str) for m in x), "a list of strings")
        for key in ("home_marks", "away_marks")
    },
    "events": (lambda x: isinstance(x, list), "a list"),
    "robots": (lambda x: isinstance(x, list), "a list"),
}
_EVENT_FIELDS: dict[str, tuple[Any, str]] = {
    "step": (lambda x: _is_int(x, 0, _INT32), "an int >= 0"),
    "time": (_is_number, "seconds, a number"),
    "kind": (lambda x: x in EVENT_KINDS, f"one of {', '.join(EVENT_KINDS)}"),
    "team": (lambda x: x is None or x in SIDES, "home, away or null"),
    "robot": (lambda x: x is None or x in AGENTS, "an agent name or null"),
    "own_goal": (lambda x: isinstance(x, bool), "true or false"),
    "last_touch": (lambda x: x is None or x in AGENTS, "an agent name or null"),
    "last_touch_own_goal": (lambda x: isinstance(x, bool), "true or false"),
}
_ROBOT_FIELDS: dict[str, tuple[Any, str]] = {
    "robot": (lambda x: x in AGENTS, "an agent name (home_0 .. away_4)"),
    "role": (lambda x: x in ("attacker", "goalie"), "attacker or goalie"),
    "distance": (lambda x: _is_number(x) and x >= 0, "metres, a number >= 0"),
    "touches": (lambda x: _is_int(x, 0, _INT32), "an int >= 0"),
    "shots": (lambda x: _is_int(x, 0, _INT32), "an int >= 0"),
    "frames_corrupted": (lambda x: _is_int(x, 0, _INT32), "an int >= 0"),
}


def record_problem(record: Mapping[str, Any]) -> str | None:
    """What is wrong with a match record (a key, the value found, what was expected), or None.

    Checks what :func:`tables` relies on: every key of :data:`RECORD_KEYS`, its type and
    range (goal counts fit the int16 columns, statuses and event kinds are known), own
    goals at most the goals, each event and robot entry.
    """
    missing = [k for k in RECORD_KEYS if k not in record]
    if missing:
        return f"lacks {', '.join(missing)}"
    for where, fields, items in (
        ("", _RECORD_FIELDS, [record]),
        ("events", _EVENT_FIELDS, record["events"] if isinstance(record["events"], list) else []),
        ("robots", _ROBOT_FIELDS, record["robots"] if isinstance(record["robots"], list) else []),
    ):
        for k, item in enumerate(items):
            if not isinstance(item, Mapping):
                return f"{where}[{k}] is {item!r}; expected an object"
            for key, (ok, expected) in fields.items():
                if key not in item and where:
                    if key in (
                        "frames_corrupted",
                        "team",
                        "robot",
                        "own_goal",
                        "last_touch",
                        "last_touch_own_goal",
                    ):
                        continue  # optional in an entry
                    return f"{where}[{k}] lacks {key}"
                if not ok(item.get(key)):
                    name = f"{where}[{k}].{key}" if where else key
                    return f"{name} is {item.get(key)!r}; expected {expected}"
    for side in SIDES:
        for key in (f"{side}_own_goals", f"{side}_own_goals_last_touch"):
            own, goals = record[key], record[f"{side}_goals"]
            if own > goals:
                return f"{key} ({own}) exceeds {side}_goals ({goals})"
    return None


# --- records -> tables --------------------------------------------------------------------------


def _categorical(values: Iterable[Any], categories: Sequence[str]) -> pd.Categorical:
    return pd.Categorical(list(values), categories=list(categories))


def tables(
    records: Iterable[Mapping[str, Any]],
    *,
    teams: Sequence[str],
    stages: Sequence[str],
) -> dict[str, pd.DataFrame]:
    """Build the three tables from match records (any order; the rows come out sorted).

    ``teams`` (the references as written in the schedule) and ``stages`` fix the
    categories of the reference and stage columns, so two runs of one schedule give
    tables with identical dtypes even when a run saw fewer values. The team names (known
    once the teams have played) share one category set, sorted.
    """
    recs = sorted(records, key=lambda r: (r["fixture"], r["replay"]))
    names = sorted({r[f"{side}_name"] for r in recs for side in SIDES})
    m = {
        "fixture": np.array([r["fixture"] for r in recs], dtype="int32"),
        "replay": np.array([r["replay"] for r in recs], dtype="int32"),
        "seed": np.array([r["seed"] for r in recs], dtype="int64"),
        "date": pd.to_datetime(pd.Series([r.get("date") for r in recs], dtype="object")).astype(
            "datetime64[ms]"
        ),
        "stage": _categorical((r.get("stage", "") for r in recs), stages),
        "home": _categorical((r["home"] for r in recs), teams),
        "away": _categorical((r["away"] for r in recs), teams),
        "home_goals": np.array([r["home_goals"] for r in recs], dtype="int16"),
        "away_goals": np.array([r["away_goals"] for r in recs], dtype="int16"),
        **{
            key: np.array([r[key] for r in recs], dtype="int16")
            for key in (
                "home_own_goals",
                "away_own_goals",
                "home_own_goals_last_touch",
                "away_own_goals_last_touch",
            )
        },
        "home_name": _categorical((r["home_name"] for r in recs), names),
        "away_name": _categorical((r["away_name"] for r in recs), names),
        "home_marks": pd.array([",".join(r["home_marks"]) for r in recs], dtype="string"),
        "away_marks": pd.array([",".join(r["away_marks"]) for r in recs], dtype="string"),
        "result": _categorical((result_of(r) for r in recs), RESULTS),
        "home_status": _categorical((r["home_status"] for r in recs), STATUSES),
        "away_status": _categorical((r["away_status"] for r in recs), STATUSES),
        "forfeit": _categorical((r["forfeit"] for r in recs), FORFEITS),
        "error": pd.array([r.get("error") or "" for r in recs], dtype="string"),
        "home_dropout": np.array([r["home_dropout"] for r in recs], dtype="float64"),
        "away_dropout": np.array([r["away_dropout"] for r in recs], dtype="float64"),
        "steps": np.array([r["steps"] for r in recs], dtype="int32"),
        "wall_time": np.array([r["wall_time"] for r in recs], dtype="float64"),
        "cpu_time": np.array([r.get("cpu_time", np.nan) for r in recs], dtype="float64"),
    }
    matches = pd.DataFrame(m)[list(MATCH_COLUMNS)]

    def of_side(r: Mapping[str, Any], side: Any, key: str) -> Any:
        """The record's ``home``/``away`` (key "") or ``home_name``/``away_name`` (key "_name") of a side."""
        return r[f"{side}{key}"] if side in SIDES else None

    ev_rows = [(r, e) for r in recs for e in r["events"]]
    events = pd.DataFrame(
        {
            "fixture": np.array([r["fixture"] for r, _ in ev_rows], dtype="int32"),
            "replay": np.array([r["replay"] for r, _ in ev_rows], dtype="int32"),
            "step": np.array([e["step"] for _, e in ev_rows], dtype="int32"),
            "time": np.array([e["time"] for _, e in ev_rows], dtype="float64"),
            "minute": np.array([int(e["time"] // 60) + 1 for _, e in ev_rows], dtype="int16"),
            "kind": _categorical((e["kind"] for _, e in ev_rows), EVENT_KINDS),
            "side": _categorical((e.get("team") for _, e in ev_rows), SIDES),
            "team": _categorical((of_side(r, e.get("team"), "_name") for r, e in ev_rows), names),
            "team_spec": _categorical((of_side(r, e.get("team"), "") for r, e in ev_rows), teams),
            "robot": _categorical((e.get("robot") for _, e in ev_rows), AGENTS),
            "own_goal": np.array([bool(e.get("own_goal")) for _, e in ev_rows], dtype="bool"),
            "last_touch": _categorical((e.get("last_touch") for _, e in ev_rows), AGENTS),
            "last_touch_own_goal": np.array(
                [bool(e.get("last_touch_own_goal")) for _, e in ev_rows], dtype="bool"
            ),
        }
    )

    rb_rows = [(r, b, b["robot"].split("_")[0]) for r in recs for b in r["robots"]]
    robots = pd.DataFrame(
        {
            "fixture": np.array([r["fixture"] for r, _, _ in rb_rows], dtype="int32"),
            "replay": np.array([r["replay"] for r, _, _ in rb_rows], dtype="int32"),
            "robot": _categorical((b["robot"] for _, b, _ in rb_rows), AGENTS),
            "side": _categorical((side for _, _, side in rb_rows), SIDES),
            "team": _categorical((of_side(r, side, "_name") for r, _, side in rb_rows), names),
            "team_spec": _categorical((of_side(r, side, "") for r, _, side in rb_rows), teams),
            "role": _categorical((b.get("role") for _, b, _ in rb_rows), ("attacker", "goalie")),
            "distance": np.array([b["distance"] for _, b, _ in rb_rows], dtype="float64"),
            "touches": np.array([b["touches"] for _, b, _ in rb_rows], dtype="int32"),
            "shots": np.array([b["shots"] for _, b, _ in rb_rows], dtype="int32"),
            "frames_corrupted": np.array(
                [b.get("frames_corrupted", 0) for _, b, _ in rb_rows], dtype="int32"
            ),
            "dropout": np.array(
                [b.get("frames_corrupted", 0) / max(r["steps"], 1) for r, b, _ in rb_rows], dtype="float64"
            ),
        }
    )
    return {"matches": matches, "events": events[list(EVENT_COLUMNS)], "robots": robots[list(ROBOT_COLUMNS)]}


def result_of(record: Mapping[str, Any]) -> str:
    """W / D / L for the home team: a side that forfeits loses whatever the score (both: a loss for home)."""
    if record["forfeit"] in ("home", "both"):
        return "L"
    if record["forfeit"] == "away":
        return "W"
    gf, ga = record["home_goals"], record["away_goals"]
    return "W" if gf > ga else "L" if gf < ga else "D"


def reproducible(matches: pd.DataFrame) -> pd.DataFrame:
    """The ``matches`` table without its timing columns: what two runs of one command share exactly."""
    return matches.drop(columns=["wall_time", "cpu_time"])
