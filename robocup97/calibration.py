"""The calibrated settings: the knobs ``python -m robocup97.calibrate`` fits, and the shipped values.

A *knob* is one named setting with a physical or tactical meaning, a plausible range the
search cannot leave, and a *prior*: the value set by hand before any calibration. The
knobs are the ``robocup97`` noise profile's link parameters and each scripted team's
strength settings; none is keyed to a fixture, a score or the clock, so a calibrated team
plays every opponent (a round robin, a user's own team) the same way.

The fitted values live in one file shipped with the package,
``robocup97/data/calibration.json`` (:data:`DATA_FILE`), written by
:mod:`robocup97.calibrate`. The ``robocup97`` noise profile and the scripted teams'
constructors take their defaults from it (:func:`default`); a knob the file does not
name keeps its prior. The file is read once per process and checked: an unknown knob or
a value outside its range is an error naming the file and the knob.
"""

from __future__ import annotations

import functools
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

#: The shipped calibration, inside the package (``robocup97/data/``).
DATA_FILE = "data/calibration.json"
#: Version of the file's layout.
FORMAT = 1
#: Frames a second (the 1997 video rate, FACTS 15); the noise knobs are in seconds and shares.
_FPS = 30.0


@dataclass(frozen=True)
class Knob:
    """One calibrated setting. ``owner`` is ``"robocup97"`` (the noise profile) or the short
    name of a shipped team; ``setting`` the team constructor's keyword (or the profile's
    quantity); values are kept within ``[low, high]``; ``integer`` knobs take whole numbers;
    ``log`` ones are searched on a log scale."""

    owner: str
    setting: str
    low: float
    high: float
    prior: float
    unit: str
    meaning: str
    integer: bool = False
    log: bool = False

    @property
    def name(self) -> str:
        return f"{self.owner}.{self.setting}"

    def check(self, value: Any, where: str) -> float:
        """``value`` as a number of this knob, or a ValueError naming ``where`` and the knob."""
        ok = isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)
        if ok and self.integer:
            ok = float(value).is_integer()
        if not ok or not self.low <= value <= self.high:
            kind = "a whole number" if self.integer else "a number"
            raise ValueError(
                f"{where}: {self.name} must be {kind} in [{self.low}, {self.high}], got {value!r}"
            )
        return int(value) if self.integer else float(value)


#: Every knob the calibration fits, in a fixed order (the search and the file keep it).
KNOBS: tuple[Knob, ...] = (
    Knob(
        "robocup97", "bad_frames", 0.02, 0.30, 1.0 / 11.0, "share of frames",
        "long-run share of the remote-brain robots' camera frames the UHF link spoils "
        "(paper, section 7: 'the image became black and white so often')",
    ),
    Knob(
        "robocup97", "burst_seconds", 0.1, 1.5, 1.0 / 3.0, "s",
        "mean length of a spell of spoilt frames on the link (a Gilbert-Elliott bad state)",
        log=True,
    ),
    Knob(
        "usc_dreamteam", "aim_cone", 0.15, 0.8, 0.35, "rad",
        "how squarely a USC forward must face its target before it drives (smaller: "
        "straighter pushes, more time turning)",
    ),
    Knob(
        "usc_dreamteam", "think_every", 1, 6, 1, "frames",
        "frames per decision of USC's on-board computers (30 / think_every decisions a second)",
        integer=True,
    ),
    Knob(
        "rmit_raiders", "confusion", 0.0, 8.0, 2.0, "per robot per minute",
        "how often an RMIT swarmer loses the plot and wanders off ('headed off in the wrong "
        "direction')",
    ),
    Knob(
        "rmit_raiders", "speed", 0.4, 1.0, 0.9, "of top speed",
        "the speed RMIT's omnidirectional drives run at",
    ),
    Knob(
        "uttori_united", "speed", 0.4, 1.0, 0.8, "of top speed",
        "the speed UTTORI's omnidirectional drives run at",
    ),
    Knob(
        "uttori_united", "zone_radius", 0.6, 2.0, 1.3, "m",
        "how far a UTTORI zone defender leaves its spot to engage the ball",
    ),
    Knob(
        "spirit_of_bolivia", "aim_cone", 0.2, 1.0, 0.5, "rad",
        "how squarely a Bolivia robot must face the ball before it drives at it",
    ),
    Knob(
        "spirit_of_bolivia", "think_every", 1, 6, 1, "frames",
        "frames per decision of Bolivia's on-board computers",
        integer=True,
    ),
)  # fmt: skip
KNOB_BY_NAME: dict[str, Knob] = {k.name: k for k in KNOBS}


def priors() -> dict[str, float]:
    """Every knob at its hand-set value (the settings before any calibration)."""
    return {k.name: k.prior for k in KNOBS}


def check_values(values: Mapping[str, Any], where: str) -> dict[str, float]:
    """``values`` checked against :data:`KNOBS` (unknown names and out-of-range values are errors)."""
    if not isinstance(values, Mapping):
        raise ValueError(f"{where}: the settings must be a table of knob name -> value, got {values!r}")
    out = {}
    for name, value in values.items():
        if name not in KNOB_BY_NAME:
            raise ValueError(f"{where}: unknown knob {name!r}; knobs: {', '.join(KNOB_BY_NAME)}")
        out[name] = KNOB_BY_NAME[name].check(value, where)
    return out


def data_path() -> Path:
    """Where the shipped calibration file is."""
    return Path(str(resources.files("robocup97").joinpath(DATA_FILE)))


def read(path: str | Path) -> dict[str, Any]:
    """A calibration file's contents, checked (see :func:`write`)."""
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise ValueError(f"{str(path)!r}: not a readable calibration file: {exc}") from exc
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise ValueError(f"{str(path)!r}: expected a calibration file of format {FORMAT}")
    data["settings"] = check_values(data.get("settings", {}), str(path))
    return data


@functools.cache
def shipped() -> dict[str, float]:
    """The shipped calibrated values (knob name -> value); read once per process."""
    path = data_path()
    return read(path)["settings"] if path.is_file() else {}


def default(name: str) -> float:
    """The value a knob takes by default: the shipped calibration's, else its prior."""
    knob = KNOB_BY_NAME[name]
    value = shipped().get(name, knob.prior)
    return int(value) if knob.integer else float(value)


def values(overrides: Mapping[str, float] | None = None) -> dict[str, float]:
    """Every knob's value: the defaults with ``overrides`` (checked) on top."""
    out = {name: default(name) for name in KNOB_BY_NAME}
    out.update(check_values(overrides or {}, "overrides"))
    return out


def team_settings(team: str, settings: Mapping[str, float]) -> dict[str, float]:
    """The constructor keywords of shipped team ``team`` (short name) among ``settings``."""
    return {KNOB_BY_NAME[n].setting: v for n, v in settings.items() if KNOB_BY_NAME[n].owner == team}


def link_parameters(bad_frames: float, burst_seconds: float) -> tuple[float, float]:
    """The Gilbert-Elliott link's per-frame (p_bad, p_good) for a long-run share of spoilt
    frames and a mean spell length (s): a spell lasts 1 / p_good frames on average and the
    stationary share of the bad state is p_bad / (p_bad + p_good)."""
    p_good = 1.0 / (burst_seconds * _FPS)
    return p_good * bad_frames / (1.0 - bad_frames), p_good


def noise_settings(settings: Mapping[str, float]) -> dict[str, float]:
    """The ``robocup97`` profile's link parameters (``p_bad``, ``p_good``) from knob values."""
    get = {**{n: default(n) for n in ("robocup97.bad_frames", "robocup97.burst_seconds")}, **settings}
    p_bad, p_good = link_parameters(get["robocup97.bad_frames"], get["robocup97.burst_seconds"])
    return {"p_bad": p_bad, "p_good": p_good}
