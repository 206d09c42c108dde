"""Tournament schedules: a TOML file validated into frozen config objects.

A schedule names the fixtures to play and the match settings they share. It is read
from a path or by the name of a shipped schedule (``robocup97``, ``round_robin``: the
TOML files of the data package ``robocup97_tournaments``). Everything is checked on
load, and an error names the file, the key and what was expected, so a typo never
turns into a silently different tournament.

The file format::

    [tournament]
    name = "RoboCup-97, the Trackies' matches"    # required
    description = "..."                            # optional

    [settings]                 # optional; each key has a default (see MatchSettings)
    match_seconds = 600.0      # seconds of play per match, > 0
    halves = 2                 # >= 1
    noise = "robocup97"        # transmission-noise profile
    vision = "geometric"       # vision path: "geometric" (the fast path) or "pixels" (render + track)
    stuck_spots = "halfway"    # where a stuck ball is dropped again: "halfway" or "quarter"

    [[fixture]]                # any number, played in file order
    date = 1997-08-25          # optional; a TOML date or "YYYY-MM-DD"
    stage = "preliminary"      # optional free text
    home = "trackies"          # team reference (short name, module:attr, path.py:attr)
    away = "rmit_raiders"
    [fixture.played_1997]      # optional: what happened in the real match, home first
    home_goals = 1
    away_goals = 0
    home_own_goals = 0         # of the home team's goals, how many the away team put in its own goal
    away_own_goals = 0
    note = "..."

    [round_robin]              # optional: adds every pairing of these teams after [[fixture]]
    teams = ["trackies", "usc_dreamteam", ...]
    legs = 1                   # 2 = each pairing twice, home and away swapped
    stage = "round robin"
"""

from __future__ import annotations

import contextlib
import datetime as dt
import itertools
import math
import tomllib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import Any

from robocup97.errors import describe
from robocup97.field import MATCH_SECONDS, NEUTRAL_SPOTS, STEP_SECONDS
from robocup97.match import isolate
from robocup97.match.play import MAX_MATCH_SECONDS
from robocup97.referee import MatchRules
from robocup97.teams import load_team
from robocup97.vision import noise

#: The package holding the shipped schedules.
SHIPPED_PACKAGE = "robocup97_tournaments"
#: Vision paths a match can use (see :func:`robocup97.match.play_match`).
VISION_PATHS: tuple[str, ...] = ("geometric", "pixels")
#: Noise profiles used when the vision room does not publish its own list.
DEFAULT_NOISE_PROFILES: tuple[str, ...] = ("clean", "robocup97")


class ScheduleError(ValueError):
    """A schedule that cannot be used; the message names the file, the key and the expected form."""

    def __init__(self, source: str, key: str, problem: str) -> None:
        self.source, self.key, self.problem = source, key, problem
        super().__init__(f"{source}: {key}: {problem}")


@dataclass(frozen=True)
class Played1997:
    """A real 1997 result, from the home team's side (goals credited, own goals among them)."""

    home_goals: int
    away_goals: int
    home_own_goals: int = 0
    away_own_goals: int = 0
    note: str = ""

    @property
    def result(self) -> str:
        """``"W"``, ``"D"`` or ``"L"`` for the home team."""
        return _result(self.home_goals, self.away_goals)

    @property
    def score(self) -> str:
        return f"{self.home_goals}-{self.away_goals}"


@dataclass(frozen=True)
class MatchSettings:
    """What every match of the schedule shares."""

    #: Seconds of play per match (H: ten minutes in 1997).
    match_seconds: float = MATCH_SECONDS
    halves: int = 2
    #: Transmission-noise profile (see :mod:`robocup97.vision.noise`).
    noise: str = "robocup97"
    #: Vision path: ``"geometric"`` (the fast path: blobs computed from the snapshot) or
    #: ``"pixels"`` (render each camera image, then the colour tracker).
    vision: str = "geometric"
    #: The neutral spots a stuck ball is dropped on (:attr:`MatchRules.stuck_spots`).
    stuck_spots: str = MatchRules.stuck_spots

    @property
    def match_steps(self) -> int:
        return round(self.match_seconds / STEP_SECONDS)

    def rules(self) -> MatchRules:
        """The referee's rules of every match of the schedule."""
        return MatchRules(match_seconds=self.match_seconds, halves=self.halves, stuck_spots=self.stuck_spots)


@dataclass(frozen=True)
class Fixture:
    """One match of the schedule; ``index`` is its place in the schedule (0-based).

    ``home``/``away`` are the team references a worker loads (a relative team file made
    absolute); ``home_spec``/``away_spec`` the references as written in the schedule (the
    same when not given), which the results tables show. The two teams must differ: a
    team playing itself would count twice in the standings.
    """

    index: int
    home: str
    away: str
    date: dt.date | None = None
    stage: str = ""
    played_1997: Played1997 | None = None
    home_spec: str = ""
    away_spec: str = ""

    def __post_init__(self) -> None:
        if self.home == self.away:
            raise ValueError(f"fixture {self.index}: home and away are the same team {self.home!r}")
        for side in ("home", "away"):
            if not getattr(self, f"{side}_spec"):
                object.__setattr__(self, f"{side}_spec", getattr(self, side))


@dataclass(frozen=True)
class Schedule:
    """A validated tournament: its fixtures in order and the shared match settings."""

    name: str
    fixtures: tuple[Fixture, ...]
    settings: MatchSettings = MatchSettings()
    description: str = ""
    #: Where it was read from (a path or ``"shipped:<name>"``), for messages and the manifest.
    source: str = "<memory>"
    #: The TOML text it was read from (kept for the manifest).
    text: str = ""
    #: Each team reference's own name, as found when it was checked (empty when not loaded).
    team_names: Mapping[str, str] = field(default_factory=dict, compare=False)

    def with_settings(self, **changes: Any) -> Schedule:
        """The same fixtures with some settings changed (``None`` values are ignored), validated."""
        changes = {k: v for k, v in changes.items() if v is not None}
        if not changes:
            return self
        settings = replace(self.settings, **changes)
        _check_settings(settings, self.source, "settings (override)")
        return replace(self, settings=settings)

    def teams(self) -> tuple[str, ...]:
        """Every team reference (as loaded), in order of first appearance."""
        return tuple(dict.fromkeys(t for f in self.fixtures for t in (f.home, f.away)))

    def specs(self) -> tuple[str, ...]:
        """Every team reference as written in the schedule, in order of first appearance."""
        return tuple(dict.fromkeys(t for f in self.fixtures for t in (f.home_spec, f.away_spec)))


def _result(goals_for: int, goals_against: int) -> str:
    return "W" if goals_for > goals_against else "L" if goals_for < goals_against else "D"


# --- loading ---------------------------------------------------------------------------------


def shipped() -> tuple[str, ...]:
    """Names of the schedules shipped in :data:`SHIPPED_PACKAGE`."""
    files = resources.files(SHIPPED_PACKAGE)
    return tuple(sorted(p.name[: -len(".toml")] for p in files.iterdir() if p.name.endswith(".toml")))


def load(ref: str | Path, *, team_check: Callable[[str], str | None] | None = None) -> Schedule:
    """Read and validate a schedule from a path or the name of a shipped one.

    ``team_check(ref)`` returns ``None`` for a team it knows or a message saying why it
    does not; by default the team registry of :mod:`robocup97.teams` is asked.
    """
    path = Path(ref)
    name = str(ref)
    # A bare name (no .toml, no folder) means a shipped schedule, even if a folder of that name is here.
    if path.suffix != ".toml" and len(path.parts) == 1 and not path.is_file():
        if name not in shipped():
            raise ScheduleError(
                name, "schedule", f"neither a .toml file nor a shipped schedule; shipped: {list(shipped())}"
            )
    else:
        if not path.is_file():
            raise ScheduleError(
                str(ref), "file", f"no such schedule file; shipped schedules: {list(shipped())}"
            )
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError as exc:
            raise ScheduleError(
                str(ref),
                "file",
                f"not a text file (UTF-8 TOML expected; byte {exc.start} is {exc.object[exc.start]:#04x})",
            ) from None
        except OSError as exc:
            raise ScheduleError(str(ref), "file", f"cannot be read ({describe(exc)})") from None
        return parse(text, source=str(path), team_check=team_check, base_dir=path.parent)
    text = resources.files(SHIPPED_PACKAGE).joinpath(f"{name}.toml").read_text(encoding="utf-8")
    return parse(text, source=f"shipped:{name}", team_check=team_check)


def parse(
    text: str,
    *,
    source: str = "<memory>",
    team_check: Callable[[str], str | None] | None = None,
    base_dir: str | Path | None = None,
) -> Schedule:
    """Validate TOML text into a :class:`Schedule` (see the module docstring for the format).

    ``base_dir``: where a relative team file (``teams/mine.py:MyTeam``) is looked for first
    (the schedule file's folder when loading a file); found there, the reference is made
    absolute, so the schedule runs from any directory and on any worker.
    """
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScheduleError(source, "TOML", f"not valid TOML ({exc})") from None
    _only_keys(doc, {"tournament", "settings", "fixture", "round_robin"}, source, "top level")
    head = _table(doc, "tournament", source, required=True)
    _only_keys(head, {"name", "description"}, source, "tournament")
    name = _string(head, "name", source, "tournament", required=True)
    description = _string(head, "description", source, "tournament")
    settings = _settings(_table(doc, "settings", source), source)
    check = _TeamRefs(team_check if team_check is not None else default_team_check(), base_dir)

    fixtures: list[Fixture] = []
    raw_fixtures = doc.get("fixture", [])
    if not isinstance(raw_fixtures, list):
        raise ScheduleError(source, "fixture", "expected an array of tables written [[fixture]]")
    for k, raw in enumerate(raw_fixtures):
        where = f"fixture[{k}]"
        if not isinstance(raw, dict):
            raise ScheduleError(source, where, "expected a table written [[fixture]]")
        fixtures.append(_fixture(raw, len(fixtures), source, where, check))
    if "round_robin" in doc:
        fixtures.extend(_round_robin(_table(doc, "round_robin", source), len(fixtures), source, check))
    if not fixtures:
        raise ScheduleError(source, "fixture", "a schedule needs at least one [[fixture]] or a [round_robin]")
    names = dict(getattr(check.check, "names", {}))
    return Schedule(name, tuple(fixtures), settings, description, source, text, names)


# --- validation helpers ---------------------------------------------------------------------


def default_team_check(supervised: bool = False) -> Callable[[str], str | None]:
    """Load each team reference once with :func:`robocup97.teams.load_team` (then close it).

    Loading (not just looking up the name) means a broken team file fails here, before
    any match runs, with the loader's message. ``supervised``: load in this thread's match
    process (:func:`robocup97.match.isolate.call`), so that a team module that exits,
    crashes or hangs while it is imported is refused instead of ending the caller. The
    check's ``names`` maps each good reference to its team's own name.
    """
    verdicts: dict[str, str | None] = {}
    names: dict[str, str] = {}

    def check(ref: str) -> str | None:
        if ref not in verdicts:
            if supervised:
                try:
                    verdicts[ref], name = isolate.call(team_verdict, ref)
                except isolate.ChildDied as exc:
                    verdicts[ref], name = f"loading it, the process {exc.death.how()}", None
            else:
                verdicts[ref], name = team_verdict(ref)
            if name is not None:
                names[ref] = name
        return verdicts[ref]

    check.names = names  # type: ignore[attr-defined]
    return check


def team_verdict(ref: str) -> tuple[str | None, str | None]:
    """``(None, the team's name)`` if ``ref`` loads, else ``(why not, None)``; the team is closed."""
    try:
        team = load_team(ref)
    except (Exception, SystemExit) as exc:  # a team module may call sys.exit() as it loads
        return str(exc) or repr(exc), None
    with contextlib.suppress(Exception):
        team.close()
    return None, str(team.name)


def _only_keys(table: Mapping[str, Any], allowed: set[str], source: str, where: str) -> None:
    for key in table:
        if key not in allowed:
            raise ScheduleError(
                source,
                f"{where}.{key}" if where != "top level" else key,
                f"unknown key; expected one of {sorted(allowed)}",
            )


def _table(doc: Mapping[str, Any], key: str, source: str, *, required: bool = False) -> dict[str, Any]:
    if key not in doc:
        if required:
            raise ScheduleError(source, key, f"missing; expected a [{key}] table")
        return {}
    value = doc[key]
    if not isinstance(value, dict):
        raise ScheduleError(source, key, f"expected a table written [{key}], got {value!r}")
    return value


def _string(table: Mapping[str, Any], key: str, source: str, where: str, *, required: bool = False) -> str:
    if key not in table:
        if required:
            raise ScheduleError(source, f"{where}.{key}", "missing; expected a non-empty string")
        return ""
    value = table[key]
    if not isinstance(value, str) or (required and not value.strip()):
        raise ScheduleError(source, f"{where}.{key}", f"expected a non-empty string, got {value!r}")
    return value


def _count(table: Mapping[str, Any], key: str, source: str, where: str, default: int | None = None) -> int:
    if key not in table:
        if default is None:
            raise ScheduleError(source, f"{where}.{key}", "missing; expected an integer >= 0")
        return default
    value = table[key]
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ScheduleError(source, f"{where}.{key}", f"expected an integer >= 0, got {value!r}")
    return value


def _settings(raw: Mapping[str, Any], source: str) -> MatchSettings:
    allowed = {"match_seconds", "halves", "noise", "vision", "stuck_spots"}
    _only_keys(raw, allowed, source, "settings")
    values: dict[str, Any] = {}
    if "match_seconds" in raw:
        v = raw["match_seconds"]
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise ScheduleError(source, "settings.match_seconds", f"expected a number of seconds, got {v!r}")
        values["match_seconds"] = float(v)
    if "halves" in raw:
        v = raw["halves"]
        if isinstance(v, bool) or not isinstance(v, int):
            raise ScheduleError(source, "settings.halves", f"expected an integer >= 1, got {v!r}")
        values["halves"] = v
    for key in ("noise", "vision", "stuck_spots"):
        if key in raw:
            values[key] = _string(raw, key, source, "settings", required=True)
    settings = MatchSettings(**values)
    _check_settings(settings, source, "settings")
    return settings


def noise_profiles() -> tuple[str, ...]:
    """The transmission-noise profiles the vision room defines (or the two the issue names)."""
    names = getattr(noise, "PROFILES", None)
    return tuple(names) if names else DEFAULT_NOISE_PROFILES


def _check_settings(s: MatchSettings, source: str, where: str) -> None:
    if not (math.isfinite(s.match_seconds) and 0 < s.match_seconds <= MAX_MATCH_SECONDS):
        raise ScheduleError(
            source,
            f"{where}.match_seconds",
            f"expected seconds of play in (0, {MAX_MATCH_SECONDS:g}], got {s.match_seconds!r}",
        )
    if s.match_steps < 1:
        raise ScheduleError(
            source,
            f"{where}.match_seconds",
            f"must be at least one step ({STEP_SECONDS:.4f} s), got {s.match_seconds!r}",
        )
    if isinstance(s.halves, bool) or not isinstance(s.halves, int) or s.halves < 1:
        raise ScheduleError(source, f"{where}.halves", f"expected an integer >= 1, got {s.halves!r}")
    if s.match_steps < s.halves:
        raise ScheduleError(
            source, f"{where}.halves", f"{s.halves} halves do not fit in {s.match_steps} steps of play"
        )
    profiles = noise_profiles()
    if s.noise not in profiles:
        raise ScheduleError(
            source, f"{where}.noise", f"unknown noise profile {s.noise!r}; expected one of {list(profiles)}"
        )
    if s.vision not in VISION_PATHS:
        raise ScheduleError(
            source,
            f"{where}.vision",
            f"unknown vision path {s.vision!r}; expected one of {list(VISION_PATHS)}",
        )
    if s.stuck_spots not in NEUTRAL_SPOTS:
        raise ScheduleError(
            source,
            f"{where}.stuck_spots",
            f"unknown neutral spots {s.stuck_spots!r}; expected one of {list(NEUTRAL_SPOTS)}",
        )


class _TeamRefs:
    """Validates team references: anchors relative team files at ``base_dir``, then asks ``check``."""

    def __init__(self, check: Callable[[str], str | None], base_dir: str | Path | None) -> None:
        self.check, self.base_dir = check, None if base_dir is None else Path(base_dir)

    def anchor(self, ref: str) -> str:
        where, sep, attr = ref.rpartition(":")
        if not sep or not where.endswith(".py") or self.base_dir is None or Path(where).is_absolute():
            return ref
        candidate = self.base_dir / where
        return f"{candidate.resolve()}:{attr}" if candidate.is_file() else ref

    def __call__(self, raw: Mapping[str, Any], key: str, source: str, where: str) -> tuple[str, str]:
        """The reference to load and the reference as written."""
        spec = _string(raw, key, source, where, required=True)
        ref = self.anchor(spec)
        problem = self.check(ref)
        if problem is not None:
            # A short name that does not load is unknown; a file or module reference exists
            # but is broken: shown as written, with the loader's reason (a syntax error...).
            what = "unknown team" if ":" not in spec else "team"
            raise ScheduleError(source, f"{where}.{key}", f"{what} {spec!r}: {problem}")
        return ref, spec


def _date(value: Any, source: str, key: str) -> dt.date:
    if isinstance(value, dt.datetime):
        raise ScheduleError(source, key, f"expected a date (1997-08-25), got a date-time {value!r}")
    if isinstance(value, dt.date):
        return value
    if isinstance(value, str):
        try:
            return dt.date.fromisoformat(value)
        except ValueError:
            pass
    raise ScheduleError(source, key, f"expected a date written YYYY-MM-DD (e.g. 1997-08-25), got {value!r}")


def _played(raw: Any, source: str, where: str) -> Played1997:
    if not isinstance(raw, dict):
        raise ScheduleError(source, where, f"expected a table [fixture.played_1997], got {raw!r}")
    _only_keys(raw, {"home_goals", "away_goals", "home_own_goals", "away_own_goals", "note"}, source, where)
    p = Played1997(
        _count(raw, "home_goals", source, where),
        _count(raw, "away_goals", source, where),
        _count(raw, "home_own_goals", source, where, 0),
        _count(raw, "away_own_goals", source, where, 0),
        _string(raw, "note", source, where),
    )
    for side in ("home", "away"):
        if getattr(p, f"{side}_own_goals") > getattr(p, f"{side}_goals"):
            raise ScheduleError(
                source,
                f"{where}.{side}_own_goals",
                f"cannot exceed {side}_goals ({getattr(p, f'{side}_goals')}): they are counted among them",
            )
    return p


def _fixture(raw: Mapping[str, Any], index: int, source: str, where: str, team: _TeamRefs) -> Fixture:
    _only_keys(raw, {"date", "stage", "home", "away", "played_1997"}, source, where)
    home, home_spec = team(raw, "home", source, where)
    away, away_spec = team(raw, "away", source, where)
    if home == away:
        raise ScheduleError(
            source,
            f"{where}.away",
            f"the same team as home ({away_spec!r}); a fixture needs two different teams "
            "(a team playing itself would count twice in the standings)",
        )
    date = _date(raw["date"], source, f"{where}.date") if "date" in raw else None
    played = _played(raw["played_1997"], source, f"{where}.played_1997") if "played_1997" in raw else None
    stage = _string(raw, "stage", source, where)
    return Fixture(index, home, away, date, stage, played, home_spec, away_spec)


def _round_robin(raw: Mapping[str, Any], start: int, source: str, team: _TeamRefs) -> list[Fixture]:
    where = "round_robin"
    _only_keys(raw, {"teams", "legs", "stage", "date"}, source, where)
    names = raw.get("teams")
    if not isinstance(names, list) or len(names) < 2 or not all(isinstance(t, str) for t in names):
        raise ScheduleError(
            source, f"{where}.teams", f"expected a list of at least two team references, got {names!r}"
        )
    if len(set(names)) != len(names):
        raise ScheduleError(source, f"{where}.teams", f"a team is listed twice: {names!r}")
    refs = [team({"team": ref}, "team", source, f"{where}.teams[{k}]") for k, ref in enumerate(names)]
    loaded = [ref for ref, _ in refs]
    if len(set(loaded)) != len(loaded):  # two spellings of one team file
        raise ScheduleError(source, f"{where}.teams", f"two entries name the same team file: {names!r}")
    legs = _count(raw, "legs", source, where, 1)
    if legs not in (1, 2):
        raise ScheduleError(
            source, f"{where}.legs", f"expected 1 (single) or 2 (home and away), got {legs!r}"
        )
    stage = _string(raw, "stage", source, where) or "round robin"
    date = _date(raw["date"], source, f"{where}.date") if "date" in raw else None
    pairs = list(itertools.combinations(refs, 2))
    if legs == 2:
        pairs += [(b, a) for a, b in pairs]
    return [
        Fixture(start + k, home, away, date, stage, None, home_spec, away_spec)
        for k, ((home, home_spec), (away, away_spec)) in enumerate(pairs)
    ]
