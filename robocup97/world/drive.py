"""Robot drives: from an action to the ground velocity a robot's tyres try to reach.

Two kinds, each with its own action space:

* **PWS** (power wheeled steering, the Trackies' RC cars): ``Discrete(9)``. Each of the
  two motors is back / stop / forward, so there are nine primitives (paper, section
  4.1). Primitive ``i`` drives the left motor at ``i // 3 - 1`` and the right motor at
  ``i % 3 - 1``: 0 is both back, 4 is stop, 8 is both forward, 2 spins left on the spot.
* **Holonomic** (RMIT Raiders, UTTORI United): ``Box(-1, 1, (3,))`` holding forward,
  leftward and turning speed as fractions of the robot's maxima, in the robot frame.

The result is a *target* velocity; :mod:`robocup97.world.physics` reaches it through
grip-limited joints, so pushes, collisions and acceleration stay physical.
"""

from __future__ import annotations

import math

import numpy as np
from gymnasium import spaces
from numba import njit

from robocup97.field import Drive, RobotSpec

#: Motor commands (left, right) of the nine PWS primitives, each -1 (back), 0 or +1.
PWS_PRIMITIVES: np.ndarray = np.array(
    [(left, right) for left in (-1, 0, 1) for right in (-1, 0, 1)], dtype=np.float64
)
PWS_PRIMITIVE_NAMES: tuple[str, ...] = tuple(
    f"left-{['back', 'stop', 'fwd'][int(left) + 1]}/right-{['back', 'stop', 'fwd'][int(right) + 1]}"
    for left, right in PWS_PRIMITIVES
)
PWS_STOP: int = 4
PWS_FORWARD: int = 8


def action_space(spec: RobotSpec) -> spaces.Space:
    """The action space of a robot with this body."""
    if spec.drive is Drive.PWS:
        return spaces.Discrete(len(PWS_PRIMITIVES))
    return spaces.Box(-1.0, 1.0, shape=(3,), dtype=np.float32)


class DriveTable:
    """Per-robot drive constants as arrays, so all robots are driven in one compiled pass."""

    def __init__(self, specs: tuple[RobotSpec, ...]) -> None:
        self.is_pws = np.array([s.drive is Drive.PWS for s in specs])
        self.max_speed = np.array([s.max_speed for s in specs])
        self.track = np.array([s.track for s in specs])
        self.max_turn_rate = np.array([s.max_turn_rate for s in specs])

    def body_velocity(self, commands: np.ndarray) -> np.ndarray:
        """Target (forward m/s, leftward m/s, turn rad/s) in each robot's frame.

        ``commands`` is ``(N, 3)``: for a PWS robot its first two columns are the
        (left, right) motor commands of its primitive (see :data:`PWS_PRIMITIVES`); for
        a holonomic robot the three are forward, leftward and turn fractions.
        """
        out = np.empty((len(commands), 3))
        for i in range(len(commands)):
            out[i] = target_velocity(
                commands[i], self.is_pws[i], self.max_speed[i], self.track[i], self.max_turn_rate[i]
            )
        return out


@njit(cache=True)
def target_velocity(
    command: np.ndarray, is_pws: bool, max_speed: float, track: float, max_turn_rate: float
) -> tuple[float, float, float]:
    """One robot's target (forward, leftward, turn) for its command (see DriveTable).

    Tank steering moves a PWS body at the mean of its two track speeds and turns it at
    their difference over the track width; it never moves sideways. A holonomic
    translation is clipped to the unit disc, so a diagonal is no faster than straight.
    """
    if is_pws:
        left, right = command[0] * max_speed, command[1] * max_speed
        return 0.5 * (left + right), 0.0, (right - left) / track
    norm = max(math.hypot(command[0], command[1]), 1.0)
    return command[0] / norm * max_speed, command[1] / norm * max_speed, command[2] * max_turn_rate
