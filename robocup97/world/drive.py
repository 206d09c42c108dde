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

import numpy as np
from gymnasium import spaces

from robocup97.field import Drive, RobotSpec

#: Motor commands (left, right) of the nine PWS primitives, each -1 (back), 0 or +1.
PWS_PRIMITIVES: np.ndarray = np.array(
    [(left, right) for left in (-1, 0, 1) for right in (-1, 0, 1)], dtype=np.float64
)
PWS_PRIMITIVE_NAMES: tuple[str, ...] = tuple(
    f"left-{'back stop fwd'.split()[int(left) + 1]}/right-{'back stop fwd'.split()[int(right) + 1]}"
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
    """Per-robot drive constants as arrays, so all robots are driven in one numpy pass."""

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
        Tank steering moves a PWS body at the mean of its track speeds and turns it at
        their difference over the track width; a holonomic translation is clipped to
        the unit disc so a diagonal is no faster than straight.
        """
        out = np.empty_like(commands)
        pws, holo = self.is_pws, ~self.is_pws
        left = commands[pws, 0] * self.max_speed[pws]
        right = commands[pws, 1] * self.max_speed[pws]
        out[pws, 0] = 0.5 * (left + right)
        out[pws, 1] = 0.0
        out[pws, 2] = (right - left) / self.track[pws]
        if holo.any():
            planar = commands[holo, :2]
            norm = np.maximum(np.hypot(planar[:, 0], planar[:, 1]), 1.0)
            out[holo, :2] = planar / norm[:, None] * self.max_speed[holo, None]
            out[holo, 2] = commands[holo, 2] * self.max_turn_rate[holo]
        return out
