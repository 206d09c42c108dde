"""Bumblebees: a complete robocup97 team that lives outside the package (the README example).

Four attackers read the paper's discrete states (observation mode ``state``: shooting
state id, ball substate, goal substate, opponent substate, occluded flag; numbering in
``robocup97.vision.states``) and steer by the ball's position class; the goalie (it
looks through the omnidirectional mirror, as every goalie does) turns to keep the ball
in front of its plate and otherwise waits.

Run it against a shipped team::

    python examples/bumblebees.py --opponent spirit_of_bolivia --seconds 60

or load it anywhere a team reference is accepted:
``robocup97.teams.load_team("examples/bumblebees.py:Bumblebees")``.
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping, Sequence
from typing import Any

from robocup97.field import ATTACKER, GOALIE
from robocup97.lineup import Lineup
from robocup97.teams import Team
from robocup97.vision.states import BALL_LOST_LEFT, BALL_UNSEEN, CENTRE, LARGE, LEFT

# PWS primitives (robocup97.world.drive): id = 3 * (left motor + 1) + (right motor + 1).
BOTH_FORWARD, STOP, SPIN_LEFT, SPIN_RIGHT, ARC_LEFT, ARC_RIGHT = 8, 4, 2, 6, 5, 7


class Bumblebees(Team):
    """Chase the ball by its position in the image; search the way it was lost.

    ``patience``: frames an attacker keeps searching one way before it turns the other
    way (a tunable strength setting).
    """

    name = "Bumblebees"
    colours = ((255, 200, 0), (0, 0, 0))

    def __init__(self, patience: int = 90) -> None:
        if patience < 1:
            raise ValueError(f"Bumblebees: patience must be >= 1, got {patience!r}")
        self.patience = patience

    def lineup(self) -> Lineup:
        return Lineup(self.name, (GOALIE,) + (ATTACKER,) * 4, ("state",) * 5)

    def reset(self, seed: int) -> None:
        # Per-match state only: how long each robot has searched in one direction.
        self.searching = [0] * 5

    def act(self, observations: Sequence[Any], infos: Sequence[Mapping[str, Any]]) -> list[int]:
        actions = []
        for k, observation in enumerate(observations):
            _, ball, _, _, _ = (int(v) for v in observation)
            if k == 0:
                actions.append(self._keep(ball))
            else:
                actions.append(self._chase(k, ball))
        return actions

    def _keep(self, ball: int) -> int:
        if ball >= BALL_UNSEEN or ball // 3 == CENTRE:
            return STOP
        return SPIN_LEFT if ball // 3 == LEFT else SPIN_RIGHT

    def _chase(self, k: int, ball: int) -> int:
        if ball < BALL_UNSEEN:
            self.searching[k] = 0
            side, size = divmod(ball, 3)
            if side == CENTRE:
                return BOTH_FORWARD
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
