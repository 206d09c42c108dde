"""Agent groups for learners that batch agents: one group per side and role.

TorchRL's ``PettingZooWrapper`` stacks the agents of a group into one tensor, so a
group's agents must share their spaces. In ``pixels`` mode they do not across roles: a
goalie's mirror image is 96 x 96, an attacker's wide-lens image 72 x 96. Grouping by
side and role keeps each group homogeneous::

    from torchrl.envs.libs.pettingzoo import PettingZooWrapper
    env = PettingZooWrapper(env=pz_env, group_map=role_group_map(pz_env))
    # {"home_goalie": ["home_0"], "home_attacker": ["home_1", ..., "home_4"], "away_goalie": ...}
"""

from __future__ import annotations

from typing import Any

from robocup97.field import Role
from robocup97.lineup import TEAM_SIZE
from robocup97.referee import TEAM_NAMES


def role_group_map(env: Any) -> dict[str, list[str]]:
    """``{"<side>_<role>": [agents]}`` over ``env.possible_agents`` (a robocup97 PettingZoo env).

    A group whose agents still differ in observation mode (two modes within one role) is
    split further by mode: ``"<side>_<role>_<mode>"``.
    """
    from robocup97.rl.shaping import match_of

    match = match_of(env)
    everyone = match.possible_agents
    by_role: dict[str, list[tuple[str, str]]] = {}
    for agent in env.possible_agents:
        row = everyone.index(agent)
        side, number = divmod(row, TEAM_SIZE)
        role = "goalie" if match.specs[row].role is Role.GOALIE else "attacker"
        mode = match.lineups[side].observations[number]
        by_role.setdefault(f"{TEAM_NAMES[side]}_{role}", []).append((agent, mode))
    groups: dict[str, list[str]] = {}
    for name, members in by_role.items():
        split = len({mode for _, mode in members}) > 1
        for agent, mode in members:
            groups.setdefault(f"{name}_{mode}" if split else name, []).append(agent)
    return groups
