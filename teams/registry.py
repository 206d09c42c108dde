"""Short names of the shipped teams -> ``module:attr`` (what :func:`robocup97.teams.load_team` resolves)."""

from __future__ import annotations

SHIPPED: dict[str, str] = {
    "trackies": "robocup97_teams.trackies:Trackies",
    "usc_dreamteam": "robocup97_teams.usc_dreamteam:UscDreamteam",
    "rmit_raiders": "robocup97_teams.rmit_raiders:RmitRaiders",
    "uttori_united": "robocup97_teams.uttori_united:UttoriUnited",
    "spirit_of_bolivia": "robocup97_teams.spirit_of_bolivia:SpiritOfBolivia",
    # Not a 1997 team: the Trackies with attackers learnt beyond the paper (robocup97.learning.plus).
    "trackies_plus": "robocup97_teams.trackies_plus:TrackiesPlus",
    # Not a 1997 team: the goal-keeping opponent the learned attackers are measured against.
    "lone_keeper": "robocup97_teams.lone_keeper:LoneKeeper",
}
