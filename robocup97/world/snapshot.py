"""The read-only picture of the world that the referee, vision and observations read.

A snapshot is plain numpy data, detached from pymunk, so that vision can never reach
into the physics and a snapshot can be pickled, compared or built by hand in tests.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robocup97.field import WORLD, RobotSpec, Side, World

#: Columns of :attr:`Snapshot.robots`.
X, Y, HEADING, VX, VY, OMEGA = range(6)

HOME, AWAY = 0, 1


@dataclass(frozen=True, eq=False)
class Snapshot:
    """The state of one match at one step.

    ``robots`` is ``(N, 6)`` float64 with columns ``x, y, heading, vx, vy, omega``
    (world frame, see :mod:`robocup97.field`); ``ball`` is ``x, y, vx, vy``.
    ``team[i]`` is ``HOME`` (0) or ``AWAY`` (1); ``attacks[t]`` is the goal team ``t``
    shoots at now (the sides swap at half-time).
    """

    step: int
    time: float
    ball: np.ndarray
    robots: np.ndarray
    team: np.ndarray
    specs: tuple[RobotSpec, ...]
    attacks: tuple[Side, Side]
    #: Fraction of the current half already played, in [0, 1].
    half_fraction: float = 0.0
    world: World = WORLD

    @classmethod
    def of_step(
        cls,
        step: int,
        time: float,
        ball: np.ndarray,
        robots: np.ndarray,
        team: np.ndarray,
        specs: tuple[RobotSpec, ...],
        attacks: tuple[Side, Side],
        half_fraction: float,
        world: World,
    ) -> Snapshot:
        """The same snapshot as the constructor's, every field given, built the way the env
        builds one a step: the frozen dataclass's ``__init__`` sets each field through
        ``object.__setattr__`` (measured: 4.2 us against 1.6 us for nine fields)."""
        snapshot = object.__new__(cls)
        vars(snapshot).update(
            step=step, time=time, ball=ball, robots=robots, team=team, specs=specs, attacks=attacks,
            half_fraction=half_fraction, world=world,
        )  # fmt: skip
        return snapshot

    def target_goal(self, robot: int) -> Side:
        """The goal robot ``robot`` attacks."""
        return self.attacks[int(self.team[robot])]

    def own_goal(self, robot: int) -> Side:
        """The goal robot ``robot`` defends."""
        return self.target_goal(robot).other
