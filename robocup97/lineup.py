"""A team's line-up: its name and, for each of its five robots, the body and what it observes."""

from __future__ import annotations

from dataclasses import dataclass

from robocup97.field import ATTACKER, GOALIE, RobotSpec

TEAM_SIZE = 5  # H: "five robots to a team"


@dataclass(frozen=True)
class Lineup:
    """Five robots: their bodies (role, drive, vision link, plate) and observation modes.

    Robot ``k`` of the line-up becomes the env agent ``"<side>_<k>"``.
    """

    name: str = "team"
    robots: tuple[RobotSpec, ...] = (GOALIE, ATTACKER, ATTACKER, ATTACKER, ATTACKER)
    observations: tuple[str, ...] = ("truth",) * TEAM_SIZE

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"Lineup.name must be a non-empty string, got {self.name!r}")
        for what, items in (("robots", self.robots), ("observations", self.observations)):
            if len(items) != TEAM_SIZE:
                raise ValueError(
                    f"Lineup {self.name!r}: {what} must have {TEAM_SIZE} entries, got {len(items)}"
                )
        for k, spec in enumerate(self.robots):
            if not isinstance(spec, RobotSpec):
                raise ValueError(f"Lineup {self.name!r}: robots[{k}] must be a RobotSpec, got {spec!r}")
        for k, mode in enumerate(self.observations):
            if not isinstance(mode, str):
                raise ValueError(f"Lineup {self.name!r}: observations[{k}] must be a mode name, got {mode!r}")

    @classmethod
    def uniform(
        cls, name: str, robots: tuple[RobotSpec, ...] | None = None, observation: str = "truth"
    ) -> Lineup:
        """A line-up whose five robots all use one observation mode."""
        return cls(name, robots or cls.robots, (observation,) * TEAM_SIZE)
