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
    "trackies": "3076e067e0b59db61a081b6bf3cc93d3",
    "usc_dreamteam": "014198e2869c18443085bbbf4db0b1cb",
    "rmit_raiders": "664a6021c34b586b9ce7f94e47741c01",
    "uttori_united": "12b442094d95c878f6c5a03474657f70",
    "spirit_of_bolivia": "46817d0c27f7a27152da9db1515dca99",
    "lone_keeper": "6f60f8202cb14c93b8693944487fb642",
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
