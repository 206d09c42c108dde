"""Lone Keeper: a training and benchmark opponent, not a 1997 team.

One rule-based goalie (the Trackies' omnidirectional :class:`~robocup97_teams.trackies.RuleGoalie`)
keeps the goal; the other four robots stand still at their kick-off spots, where they
are obstacles and the black blobs a camera sees, as in a crowded 1997 field. It is the
"goal-keeping opponent" against which the learned attackers are measured in a full
match (``python -m robocup97.bench attackers``), the match-world counterpart of the
training world's keeper (paper, section 5.2: the opponent's skill is limited so that
the learner keeps its confidence).
"""

from __future__ import annotations

from robocup97_teams.trackies import GOALIE_RULES, GoalieRules, RuleGoalie

from robocup97.field import CAR, GOALIE
from robocup97.kit.eyes import eyes_for
from robocup97.lineup import Lineup
from robocup97.teams import Team
from robocup97.world.drive import PWS_STOP


class LoneKeeper(Team):
    """Robot 0 the rule-based mirror goalie (settings ``goalie``); robots 1-4 stop."""

    name = "Lone Keeper"
    colours = ((128, 128, 128), (0, 0, 0))

    def __init__(self, goalie: GoalieRules = GOALIE_RULES) -> None:
        self.goalie = RuleGoalie(goalie)
        self.eyes = eyes_for("blobs", (GOALIE,))

    def lineup(self) -> Lineup:
        return Lineup(self.name, (GOALIE,) + (CAR,) * 4, ("blobs",) * 5)

    def reset(self, seed: int) -> None:
        self.goalie.restart()

    def act(self, observations, infos):
        return [self.goalie.step(self.eyes.points(observations[:1]), infos[0])] + [PWS_STOP] * 4
