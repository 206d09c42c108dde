"""Bumblebees: a complete robocup97 team that lives outside the package (the README example).

Everything it uses is in ``docs/teams.md`` (the team author's reference):

* the four attackers read the ``state`` mode, the paper's discrete state vector
  ``[shooting state, ball, goal, opponent, occluded]``, and steer by the ball's
  position class (left / centre / right) and size;
* the goalie reads the ``blobs`` mode (six slots of 13 fields; slot 0 the ball) through
  its omnidirectional mirror. It starts on its goal line heading along it, its left
  flank (the side plate) to the field, so a ball in front of the goal is at bearing
  +90 degrees (bearings are positive to the left): it drives along the line to keep the
  ball there, once the ball is near enough (distance from the blob's elevation).

Run it against a shipped team::

    python examples/bumblebees.py --opponent spirit_of_bolivia --seconds 60

or load it anywhere a team reference is accepted:
``robocup97.teams.load_team("examples/bumblebees.py:Bumblebees")``.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from robocup97.field import ATTACKER, GOALIE
from robocup97.lineup import Lineup
from robocup97.teams import Team
from robocup97.vision.geometry import BEARING, BLOB_SIZE, ELEVATION, SEEN, SLOT_BALL
from robocup97.vision.states import BALL_LOST_LEFT, BALL_UNSEEN, CENTRE, LARGE, LEFT

# PWS primitives: id = 3 * (left motor + 1) + (right motor + 1), each motor -1 back, 0 stop, +1 forward.
BACK, STOP, SPIN_LEFT, SPIN_RIGHT, ARC_LEFT, ARC_RIGHT, FORWARD = 0, 4, 2, 6, 5, 7, 8

#: Height of the goalie's mirror above the floor and the ball's radius (m): docs/teams.md.
MIRROR_HEIGHT, BALL_RADIUS = 0.45, 0.105


def ball_distance(blob: np.ndarray, camera_height: float) -> float:
    """Horizontal distance (m) from the lens to a seen ball, from its blob's elevation
    (radians above the horizon; the ball on the floor is below it)."""
    return (camera_height - BALL_RADIUS) / math.tan(max(-blob[ELEVATION], 1e-6))


class Bumblebees(Team):
    """Chase the ball by its position in the image; search the way it was lost; keep goal.

    ``patience``: frames an attacker keeps searching one way before it turns the other
    way; ``reach``: how near the ball (m) must be before the goalie moves. Both are
    tunable strength settings.
    """

    name = "Bumblebees"
    colours = ((255, 200, 0), (0, 0, 0))  # optional marker colours (RGB); the cameras see black robots

    def __init__(self, patience: int = 90, reach: float = 2.5) -> None:
        if patience < 1:
            raise ValueError(f"Bumblebees: patience must be >= 1, got {patience!r}")
        if not reach > 0:
            raise ValueError(f"Bumblebees: reach must be > 0 m, got {reach!r}")
        self.patience, self.reach = patience, reach

    def lineup(self) -> Lineup:
        # Robot 0 the goalie (every goalie looks through the mirror), 1-4 wide-lens attackers.
        return Lineup(self.name, (GOALIE,) + (ATTACKER,) * 4, ("blobs",) + ("state",) * 4)

    def reset(self, seed: int) -> None:
        # Per-match state only: how long each robot has searched in one direction.
        self.searching = [0] * 5

    def act(self, observations: Sequence[np.ndarray], infos: Sequence[Mapping[str, Any]]) -> list[int]:
        # observations[0]: float32 (78,) blobs; observations[1..4]: int64 (5,) state vectors.
        actions = [self._keep(observations[0])]
        for k in range(1, 5):
            _shooting_state, ball, _goal, _opponent, _occluded = (int(v) for v in observations[k])
            actions.append(self._chase(k, ball))
        return actions  # five primitive ids, robot 0 first

    def _keep(self, blobs: np.ndarray) -> int:
        ball = blobs[SLOT_BALL * BLOB_SIZE : (SLOT_BALL + 1) * BLOB_SIZE]
        if not ball[SEEN] or ball_distance(ball, MIRROR_HEIGHT) > self.reach:
            return STOP
        # Ahead of the keeper along its line (bearing under +90 degrees): drive forward.
        return FORWARD if ball[BEARING] < math.pi / 2 else BACK

    def _chase(self, k: int, ball: int) -> int:
        if ball < BALL_UNSEEN:  # seen: position * 3 + size
            self.searching[k] = 0
            side, size = divmod(ball, 3)
            if side == CENTRE:
                return FORWARD
            if side == LEFT:
                return SPIN_LEFT if size == LARGE else ARC_LEFT
            return SPIN_RIGHT if size == LARGE else ARC_RIGHT
        self.searching[k] += 1
        flip = (self.searching[k] // self.patience) % 2 == 1
        left = ball in (BALL_LOST_LEFT, BALL_UNSEEN)
        return SPIN_LEFT if left != flip else SPIN_RIGHT


def main(argv: Sequence[str] | None = None) -> int:
    from robocup97.match import play_match
    from robocup97.referee import MatchRules

    parser = argparse.ArgumentParser(description="Play the Bumblebees against a shipped team.")
    parser.add_argument(
        "--opponent", default="spirit_of_bolivia", help="a team reference (default: %(default)s)"
    )
    parser.add_argument("--seconds", type=float, default=60.0, help="match length (default: %(default)s)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    result = play_match(
        Bumblebees(), args.opponent, seed=args.seed, rules=MatchRules(match_seconds=args.seconds)
    )
    print(result.summary())
    print(f"statuses: {result.home_status.value} / {result.away_status.value}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
