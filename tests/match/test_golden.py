"""Golden matches: a short seeded match per shipped team, pinned by its final state hash.

Each team plays 8 s at home (the Trackies against the Spirit of Bolivia, every other team
against the Trackies) with the 1997 link, seed 1997. The hash (``env.state_hash()``: every
body's exact position and velocity, the step and the score) pins the team's decisions, the
physics, the vision and its noise, the calibration's values and every random draw. A
speed-up or a refactor must leave all of them as they are; a change of behaviour (a new
calibration, a team's tactics, the physics) changes them and must be deliberate:
regenerate with ``python -c "from tests.match.test_golden import golden; print(golden())"``,
check that only the teams you meant to change moved, and say why in the commit.
"""

from __future__ import annotations

import pytest

from robocup97.match import Status, play_match
from robocup97.referee import MatchRules

SEED, SECONDS = 1997, 8.0

#: team -> final state hash of its golden match, from :func:`golden`.
GOLDEN = {
    "trackies": "f1e3fbafc46e647a5936dd67acccfe63",
    "usc_dreamteam": "866f9143cdaabb32997ffc5a78b6ae48",
    "rmit_raiders": "2e343c1558963faf203ea27213319b28",
    "uttori_united": "b3c1358922fddd56030a52018526278f",
    "spirit_of_bolivia": "7c9c2d140f4209a7543a954f6bb14ac9",
    "lone_keeper": "b35445edec7e4f37d0ce1e0d80c76d4f",
}


def _opponent(team: str) -> str:
    return "spirit_of_bolivia" if team == "trackies" else "trackies"


def _final_hash(team: str) -> str:
    result = play_match(
        team, _opponent(team), seed=SEED, rules=MatchRules(match_seconds=SECONDS), record=True
    )
    assert result.home_status is Status.OK and result.away_status is Status.OK, result.error
    assert result.steps == round(SECONDS * 30)
    return result.log.hashes[-1]


def golden(teams: tuple[str, ...] = tuple(GOLDEN)) -> dict[str, str]:
    return {team: _final_hash(team) for team in teams}


@pytest.mark.parametrize("team", sorted(GOLDEN))
def test_a_short_match_of_each_team_ends_in_its_golden_state(team):
    assert _final_hash(team) == GOLDEN[team]
