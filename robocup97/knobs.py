"""Knobs: the tunable settings a team (or the noise profile) declares about itself.

A :class:`Knob` names a constructor keyword, says what it means and in which unit, the
range a search may not leave and the value set by hand (the *prior*). A team lists its
knobs in :attr:`robocup97.teams.Team.knobs`; :mod:`robocup97.calibration` finds them
through the team's entry point, fits them (``python -m robocup97.study.calibrate``) and keeps
the fitted values under ``<entry point name>.<setting>``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Knob:
    """One tunable setting. ``setting`` is the team constructor's keyword (or the noise
    profile's quantity); values are kept within ``[low, high]``; ``integer`` knobs take
    whole numbers, ``log`` ones are searched on a log scale. ``owner`` is empty where a
    team declares it; the calibration fills in the name the team is registered under
    (``"robocup97"`` for the noise profile)."""

    setting: str
    low: float
    high: float
    prior: float
    unit: str
    meaning: str
    integer: bool = False
    log: bool = False
    owner: str = ""

    def __post_init__(self) -> None:
        if not self.setting.isidentifier():
            raise ValueError(f"knob setting must be a Python identifier, got {self.setting!r}")
        if not (self.low < self.high and self.low <= self.prior <= self.high):
            raise ValueError(
                f"knob {self.name}: expected low < high and the prior within them, got "
                f"[{self.low}, {self.high}] and {self.prior}"
            )
        if not self.meaning or not self.unit:
            raise ValueError(f"knob {self.name}: say what it means and its unit")

    @property
    def name(self) -> str:
        """``owner.setting`` (the key of the calibration file), or the setting alone."""
        return f"{self.owner}.{self.setting}" if self.owner else self.setting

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
