"""Reinforcement-learning tools: teams inside the env, training scenarios, shaping, Gymnasium ids.

* :class:`~robocup97.rl.driven.DrivenEnv`: a PettingZoo ParallelEnv in which teams (a
  shipped name, ``module:attr``, ``path/file.py:attr`` or a Team) drive some robots and
  the learner the rest; :func:`opponent_env` is the usual case, the learner's five
  robots against a team.
* :class:`~robocup97.rl.single.SingleRobotEnv`: one robot learns, as a Gymnasium env
  (``gymnasium.make("robocup97/Match-v0")`` after ``import robocup97.rl``).
* :mod:`~robocup97.rl.scenarios`: ``shoot``, ``shoot_keeper``, ``small_sided``,
  ``full_match`` (:func:`scenario_env`, :func:`scenario_gym`).
* :mod:`~robocup97.rl.shaping`: optional reward shaping (ball progress, touches).
* :func:`~robocup97.rl.groups.role_group_map`: a TorchRL ``group_map`` by side and role.

Nothing here needs torch; ``docs/rl.md`` shows SB3, SuperSuit and TorchRL recipes.
"""

from __future__ import annotations

from typing import Any

from robocup97.lineup import Lineup
from robocup97.rl.driven import BENCH_DISTANCE, DrivenEnv, TeamFault
from robocup97.rl.groups import role_group_map
from robocup97.rl.registration import register_envs
from robocup97.rl.scenarios import SCENARIOS, LemStart, Scenario, scenario_env, scenario_gym
from robocup97.rl.shaping import ShapedReward, ShapedRewards
from robocup97.rl.single import SingleRobotEnv, match_env


def opponent_env(
    opponent: Any = "usc_dreamteam", lineup: Lineup | None = None, side: str = "home", **kwargs: Any
) -> DrivenEnv:
    """The learner's five robots (``lineup``, default a goalie and four attackers in
    ``truth``) against ``opponent`` (a team reference or Team), on ``side``: a PettingZoo
    ParallelEnv of five agents. Other keywords go to :class:`DrivenEnv`."""
    mine = lineup or Lineup("learner")
    if side not in ("home", "away"):
        raise ValueError(f"side must be 'home' or 'away', got {side!r}")
    home, away = (mine, opponent) if side == "home" else (opponent, mine)
    return DrivenEnv(home=home, away=away, **kwargs)


register_envs()

__all__ = [
    "BENCH_DISTANCE",
    "SCENARIOS",
    "DrivenEnv",
    "LemStart",
    "Scenario",
    "ShapedReward",
    "ShapedRewards",
    "SingleRobotEnv",
    "TeamFault",
    "match_env",
    "opponent_env",
    "register_envs",
    "role_group_map",
    "scenario_env",
    "scenario_gym",
]
