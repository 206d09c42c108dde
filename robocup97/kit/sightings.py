"""Sightings: one row of floats a robot, what it sees in its own frame this step.

A *points row* holds, in metres in the robot frame (``x`` forward, ``y`` to the left),
the ball, the goal the team attacks and its own goal (each its mouth's centre, both
posts and a ``complete`` flag) and the largest robot region; NaN where nothing is seen.
Eyes (:mod:`robocup97.kit.eyes`) write these rows for a whole team; compiled brains read
them; :class:`View` is the same row as Python objects, for reading and tests.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import njit

from robocup97.kit.geometry import Point

#: A brain record as a kernel gets it (a row of :attr:`robocup97.kit.brains.BrainTeam.rows`:
#: numba's record type; fields by attribute, ``r.x``).
Record = Any

#: Columns of a robot's points row: the ball (x, y); the goal it attacks and its own goal,
#: each (centre x, y, north post x, y, south post x, y, complete); the largest robot
#: region (x, y). NaN where not seen; ``complete`` is 1.0 when both posts are known.
BALL_X, TARGET, OWN, ROBOT_X = 0, 2, 9, 16


POINTS = 18


@dataclass(slots=True)
class GoalSighting:
    """A goal seen by a robot: its mouth's centre and both posts, robot frame.

    ``north``/``south`` are the posts at ``+y``/``-y`` of the attacking frame (the
    frame in which the goal the team attacks lies at ``+x``); None when the camera
    does not see both (the goal cut by the image edge).
    """

    centre: Point
    north: Point | None
    south: Point | None

    @property
    def complete(self) -> bool:
        return self.north is not None and self.south is not None


@dataclass(slots=True)
class View:
    """One robot's sightings this step (robot frame); ``None`` means not in view."""

    ball: Point | None = None
    goal: GoalSighting | None = None
    own_goal: GoalSighting | None = None
    #: The largest black region: a robot of either team (all 1997 robots were black).
    robot: Point | None = None


def _goal_of(row: list[float], col: int) -> GoalSighting | None:
    if row[col] != row[col]:  # NaN: not seen
        return None
    centre = (row[col], row[col + 1])
    if row[col + 6] == 1.0:
        return GoalSighting(centre, (row[col + 2], row[col + 3]), (row[col + 4], row[col + 5]))
    return GoalSighting(centre, None, None)


def view_of(row: list[float]) -> View:
    """The :class:`View` of one points row (a list of floats: ``points.tolist()[k]``)."""
    ball, robot = row[BALL_X], row[ROBOT_X]
    return View(
        (ball, row[BALL_X + 1]) if ball == ball else None,
        _goal_of(row, TARGET),
        _goal_of(row, OWN),
        (robot, row[ROBOT_X + 1]) if robot == robot else None,
    )


def points_of(views: Sequence[View], out: np.ndarray) -> np.ndarray:
    """Write views into points rows (``out``, shape (n, :data:`POINTS`)) and return it."""
    out[:] = np.nan
    for row, view in zip(out, views, strict=True):
        if view.ball is not None:
            row[BALL_X : BALL_X + 2] = view.ball
        for col, goal in ((TARGET, view.goal), (OWN, view.own_goal)):
            if goal is not None:
                row[col : col + 2] = goal.centre
                row[col + 6] = 0.0
                if goal.complete:
                    row[col + 2 : col + 4], row[col + 4 : col + 6] = goal.north, goal.south
                    row[col + 6] = 1.0
        if view.robot is not None:
            row[ROBOT_X : ROBOT_X + 2] = view.robot
    return out


@njit(cache=True)
def seen(p: np.ndarray, col: int) -> bool:
    """Whether the sighting at column ``col`` of points row ``p`` is in view."""
    return p[col] == p[col]


@njit(cache=True)
def complete(p: np.ndarray, col: int) -> bool:
    """Whether the goal at column ``col`` of points row ``p`` is in view with both posts."""
    return p[col] == p[col] and p[col + 6] == 1.0


@njit(cache=True)
def put_point(out: np.ndarray, col: int, forward: float, leftward: float) -> None:
    """Write a robot-frame point into columns ``col``, ``col + 1`` of points row ``out``."""
    out[col] = forward
    out[col + 1] = leftward
