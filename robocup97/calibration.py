"""The calibrated settings: the knobs ``python -m robocup97.study.calibrate`` fits, and the shipped values.

A *knob* (:class:`robocup97.knobs.Knob`) is one named setting with a physical or tactical
meaning, a plausible range the search cannot leave, and a *prior*: the value set by hand
before any calibration. The knobs are the ``robocup97`` noise profile's link parameters
(:data:`NOISE_KNOBS`) and whatever knobs the registered teams declare
(:attr:`robocup97.teams.Team.knobs`, found through the ``robocup97.teams`` entry points,
the shipped teams' as any other's); this module names no team. None is keyed to a
fixture, a score or the clock, so a calibrated team plays every opponent (a round robin,
a user's own team) the same way.

The fitted values live in one file shipped with the package,
``robocup97/data/calibration.json`` (:data:`DATA_FILE`), written by
:mod:`robocup97.study.calibrate`, under ``<entry point name>.<setting>``. The ``robocup97``
noise profile takes its defaults from it (:func:`default`), and a team module from
:func:`team_defaults`, which reads only that team's knobs; a knob the file does not name
keeps its prior. The file is read once per process and checked: an unknown knob or a
value outside its range is an error naming the file and the knob.
"""

from __future__ import annotations

import dataclasses
import functools
import importlib.metadata
import importlib.util
import json
import sys
from collections.abc import Iterable, Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import Any

from robocup97.knobs import Knob

#: The shipped calibration, inside the package (``robocup97/data/``).
DATA_FILE = "data/calibration.json"
#: Version of the file's layout.
FORMAT = 1
#: Frames a second (the 1997 video rate, FACTS 15); the noise knobs are in seconds and shares.
_FPS = 30.0
#: Entry-point group of the teams (as :data:`robocup97.teams.ENTRY_POINT_GROUP`).
_TEAMS = "robocup97.teams"

#: The ``robocup97`` noise profile's knobs: the radio link of the remote-brain robots.
NOISE_KNOBS: tuple[Knob, ...] = (
    Knob(
        "bad_frames", 0.02, 0.30, 1.0 / 11.0, "share of frames",
        "long-run share of the remote-brain robots' camera frames the UHF link spoils "
        "(paper, section 7: 'the image became black and white so often')",
        owner="robocup97",
    ),
    Knob(
        "burst_seconds", 0.1, 1.5, 1.0 / 3.0, "s",
        "mean length of a spell of spoilt frames on the link (a Gilbert-Elliott bad state)",
        log=True, owner="robocup97",
    ),
)  # fmt: skip


def _registered() -> list[importlib.metadata.EntryPoint]:
    return list(importlib.metadata.entry_points(group=_TEAMS))


@functools.cache
def _declared(teams: tuple[str, ...] | None) -> tuple[Knob, ...]:
    out = list(NOISE_KNOBS)
    for ep in _registered():
        if teams is not None and ep.name not in teams:
            continue
        try:
            target = ep.load()
        except Exception:  # a broken team is reported where it is played, not here
            continue
        out += [dataclasses.replace(k, owner=ep.name) for k in getattr(target, "knobs", ())]
    return tuple(out)


def knobs(teams: Iterable[str] | None = None) -> tuple[Knob, ...]:
    """Every knob: the noise profile's, then each registered team's as it declares them
    (owner: the entry-point name), in registration order; ``teams``: only those teams'."""
    return _declared(None if teams is None else tuple(teams))


def knob_by_name() -> dict[str, Knob]:
    """Knob name (``owner.setting``) -> knob, of every registered team and the noise profile."""
    return {k.name: k for k in knobs()}


@functools.cache
def _file_settings() -> dict[str, Any]:
    """The shipped file's settings as written (each checked by whoever reads it)."""
    path = data_path()
    return _load(path).get("settings", {}) if path.is_file() else {}


def _same_module(ep: importlib.metadata.EntryPoint, module: str) -> bool:
    """Whether entry point ``ep`` names a team of ``module`` (imported by name or from its file)."""
    if ep.module == module:
        return True
    here = getattr(sys.modules.get(module), "__file__", None)
    try:
        spec = importlib.util.find_spec(ep.module)
    except (ImportError, ValueError):
        return False
    return bool(here and spec and spec.origin) and Path(spec.origin).resolve() == Path(here).resolve()


def team_defaults(module: str, declared: Sequence[Knob]) -> dict[str, float]:
    """Setting -> default of the knobs ``declared`` by a team of ``module`` (its
    ``__name__``): the shipped calibration's value under the name an entry point registers
    the team by, else the knob's prior. Called by a team module at import, for its
    constructor's defaults; reads nothing but those knobs."""
    names = [ep.name for ep in _registered() if _same_module(ep, module)]
    settings, where = _file_settings(), str(data_path())
    out = {}
    for k in declared:
        keys = [f"{n}.{k.setting}" for n in names if f"{n}.{k.setting}" in settings]
        out[k.setting] = k.check(settings[keys[0]] if keys else k.prior, where)
    return out


def priors() -> dict[str, float]:
    """Every knob at its hand-set value (the settings before any calibration)."""
    return {k.name: k.prior for k in knobs()}


def check_values(values: Mapping[str, Any], where: str) -> dict[str, float]:
    """``values`` checked against :func:`knobs` (unknown names and out-of-range values are errors)."""
    if not isinstance(values, Mapping):
        raise ValueError(f"{where}: the settings must be a table of knob name -> value, got {values!r}")
    by_name, out = knob_by_name(), {}
    for name, value in values.items():
        if name not in by_name:
            raise ValueError(f"{where}: unknown knob {name!r}; knobs: {', '.join(by_name)}")
        out[name] = by_name[name].check(value, where)
    return out


def data_path() -> Path:
    """Where the shipped calibration file is."""
    return Path(str(resources.files("robocup97").joinpath(DATA_FILE)))


def _load(path: Path) -> dict[str, Any]:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise ValueError(f"{str(path)!r}: not a readable calibration file: {exc}") from exc
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise ValueError(f"{str(path)!r}: expected a calibration file of format {FORMAT}")
    return data


def read(path: str | Path) -> dict[str, Any]:
    """A calibration file's contents, checked (knob names and ranges)."""
    path = Path(path)
    data = _load(path)
    data["settings"] = check_values(data.get("settings", {}), str(path))
    return data


@functools.cache
def shipped() -> dict[str, float]:
    """The shipped calibrated values (knob name -> value); read once per process."""
    path = data_path()
    return read(path)["settings"] if path.is_file() else {}


def default(name: str) -> float:
    """The value a knob takes by default: the shipped calibration's, else its prior."""
    noise = {k.name: k for k in NOISE_KNOBS}
    knob = noise[name] if name in noise else knob_by_name()[name]
    value = _file_settings().get(name, knob.prior)
    return knob.check(value, str(data_path()))


def values(overrides: Mapping[str, float] | None = None) -> dict[str, float]:
    """Every knob's value: the defaults with ``overrides`` (checked) on top."""
    out = {name: default(name) for name in knob_by_name()}
    out.update(check_values(overrides or {}, "overrides"))
    return out


def team_settings(team: str, settings: Mapping[str, float]) -> dict[str, float]:
    """The constructor keywords of team ``team`` (its entry-point name) among ``settings``."""
    by_name = knob_by_name()
    return {by_name[n].setting: v for n, v in settings.items() if by_name[n].owner == team}


def link_parameters(bad_frames: float, burst_seconds: float) -> tuple[float, float]:
    """The Gilbert-Elliott link's per-frame (p_bad, p_good) for a long-run share of spoilt
    frames and a mean spell length (s): a spell lasts 1 / p_good frames on average and the
    stationary share of the bad state is p_bad / (p_bad + p_good)."""
    p_good = 1.0 / (burst_seconds * _FPS)
    return p_good * bad_frames / (1.0 - bad_frames), p_good


def noise_settings(settings: Mapping[str, float]) -> dict[str, float]:
    """The ``robocup97`` profile's link parameters (``p_bad``, ``p_good``) from knob values
    (``settings``: knob name -> value; its noise knobs are checked, the others ignored;
    a noise knob it does not name takes its default). Loads no team."""
    get = {k.name: k.check(settings[k.name], "settings") if k.name in settings else default(k.name)
           for k in NOISE_KNOBS}  # fmt: skip
    p_bad, p_good = link_parameters(get["robocup97.bad_frames"], get["robocup97.burst_seconds"])
    return {"p_bad": p_bad, "p_good": p_good}
