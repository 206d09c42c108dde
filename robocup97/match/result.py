"""The outcome of one match (:class:`MatchResult`) and the forfeit rule it applies."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from robocup97.match.guard import Status

if TYPE_CHECKING:
    from robocup97.match.log import MatchLog
    from robocup97.referee import Event

SIDES = ("home", "away")


@dataclass(frozen=True, eq=False)
class MatchResult:
    """The outcome of one match.

    ``robots`` holds one dict per robot (home 0-4 then away 0-4) with keys ``agent``,
    ``team`` (name), ``side`` (``"home"``/``"away"``), ``number`` (0-4), ``role``,
    ``drive``, ``vision`` (link), ``observation`` (mode), ``distance`` (m driven),
    ``touches``, ``shots``, ``frames_corrupted`` (camera frames the link
    corrupted, the kick-off frame included) and ``dropout`` (that count over ``steps``).
    ``home_act_seconds``/``away_act_seconds`` are the wall-clock seconds spent in the
    team's ``act``; ``wall_time`` is the whole call.
    """

    home: str
    away: str
    seed: int
    home_goals: int
    away_goals: int
    home_status: Status
    away_status: Status
    forfeit: str | None
    error: str | None
    events: list[Event]
    robots: list[dict[str, Any]]
    steps: int
    wall_time: float
    home_uses_truth: bool
    away_uses_truth: bool
    home_marks: tuple[str, ...] = ()
    away_marks: tuple[str, ...] = ()
    home_act_seconds: float = 0.0
    away_act_seconds: float = 0.0
    noise: str = "clean"
    vision_path: str = "geometric"
    match_seconds: float = 0.0
    log: MatchLog | None = None

    @property
    def winner(self) -> str | None:
        """``"home"``, ``"away"`` or ``None`` (a draw, or both forfeited), after the forfeit rule."""
        if self.forfeit == "both":
            return None
        if self.forfeit in SIDES:
            return SIDES[1 - SIDES.index(self.forfeit)]
        if self.home_goals == self.away_goals:
            return None
        return "home" if self.home_goals > self.away_goals else "away"

    @property
    def uses_truth(self) -> dict[str, bool]:
        return {"home": self.home_uses_truth, "away": self.away_uses_truth}

    def status(self, side: str) -> Status:
        return self.home_status if side == "home" else self.away_status

    def summary(self) -> str:
        """One line: ``"Trackies 1-0 RMIT Raiders"`` plus statuses and forfeit when not OK."""
        text = f"{self.home} {self.home_goals}-{self.away_goals} {self.away}"
        if self.forfeit:
            text += f" (forfeit: {self.forfeit}; {self.home_status.value}/{self.away_status.value})"
        return text
