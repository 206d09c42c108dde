"""The Lone Keeper: its goalie keeps goal by the Trackies' rules; its four others never drive."""

from __future__ import annotations

from robocup97.match import play_match
from robocup97.referee import MatchRules
from robocup97.world.drive import PWS_STOP


def test_four_robots_stand_still_and_the_goalie_plays():
    result = play_match(
        "spirit_of_bolivia", "lone_keeper", seed=3, rules=MatchRules(match_seconds=6.0), record=True
    )
    log = result.log
    away = [j for j, agent in enumerate(log.pws_agents) if agent.startswith("away")]
    actions = log.pws_actions[:, away]
    assert (actions[:, 1:] == PWS_STOP).all()
    assert (actions[:, 0] != PWS_STOP).any()
