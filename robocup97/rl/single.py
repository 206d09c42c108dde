"""One robot learns: a Gymnasium env over a :class:`~robocup97.rl.driven.DrivenEnv` with one learner.

Registered with Gymnasium when :mod:`robocup97.rl` is imported (see
:mod:`robocup97.rl.registration`)::

    import gymnasium as gym
    import robocup97.rl

    env = gym.make("robocup97/Match-v0", robot="home_1", teammates="trackies", opponents="usc_dreamteam")
    env = gym.make("robocup97/Shoot-v0")   # the shooting scenario (robocup97.rl.scenarios)
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym

from robocup97.copying import ActionLog, Resimulated
from robocup97.env import RoboCup97Env
from robocup97.rl.driven import DrivenEnv
from robocup97.vision.observe import StateObservation

#: Every Gymnasium id's infos hold these keys (numbers only), whichever robots see through
#: cameras and whether a team plays: the driven env's own keys, then these where it has none.
INFO_DEFAULTS: dict[str, Any] = {**StateObservation.info_defaults, "team_fault": False}


class SingleRobotEnv(Resimulated, gym.Env):
    """The one learner robot of a :class:`~robocup97.rl.driven.DrivenEnv`, as a Gymnasium env.

    Observation and action spaces, rewards, termination (a goal under
    ``first_goal_ends``) and truncation (full time, or a forfeited team under
    ``on_fault="forfeit"``) are those of its agent in the driven env; so are its infos, with
    every key of :data:`INFO_DEFAULTS` added where the driven env has none (no camera on
    the field: no frame keys; no team: no ``team_fault``), so every id's infos have the
    same keys. Keyword
    arguments are :class:`~robocup97.rl.driven.DrivenEnv`'s; ``learners`` must name one
    robot. Copies and pickles re-simulate, as every robocup97 env does.
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 30}
    _resim_keep = ("spec",)

    def __init__(self, **kwargs: Any) -> None:
        self._init_kwargs = dict(kwargs)
        self.driven = DrivenEnv(**kwargs)
        if len(self.driven.possible_agents) != 1:
            raise ValueError(
                f"SingleRobotEnv drives one robot; learners name {self.driven.possible_agents} "
                "(use DrivenEnv for several)"
            )
        self.agent = self.driven.possible_agents[0]
        self.observation_space = self.driven.observation_space(self.agent)
        self.action_space = self.driven.action_space(self.agent)
        self.render_mode = self.driven.render_mode

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[Any, dict]:
        observations, infos = self.driven.reset(seed=seed, options=options)
        if seed is not None:
            self._np_random_seed = seed
        return observations[self.agent], INFO_DEFAULTS | infos[self.agent]

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict]:
        obs, rewards, terminations, truncations, infos = self.driven.step({self.agent: action})
        a = self.agent
        return obs[a], rewards[a], terminations[a], truncations[a], INFO_DEFAULTS | infos[a]

    def render(self) -> Any:
        return self.driven.render()

    def close(self) -> None:
        self.driven.close()

    # One generator: Gymnasium's ``np_random`` is the match's (a wrapper drawing from it
    # draws from the match's, which copies keep).
    @property
    def np_random(self) -> Any:
        return self.driven.np_random

    @np_random.setter
    def np_random(self, value: Any) -> None:
        self.driven.np_random = value

    _np_random = np_random

    @property
    def np_random_seed(self) -> int:
        """The seed of the last ``reset(seed=...)`` (-1 before any)."""
        return -1 if self._np_random_seed is None else int(self._np_random_seed)

    def state_hash(self) -> str:
        return self.driven.state_hash()

    # --- copies (robocup97.copying) -----------------------------------------------------------

    def _resim_base(self) -> RoboCup97Env:
        return self.driven.env

    def _resim_step(self, log: ActionLog, step: int) -> None:
        self.step(log.actions(step, (self.agent,))[self.agent])


def match_env(
    robot: str = "home_1",
    teammates: Any = "trackies",
    opponents: Any = "usc_dreamteam",
    observation: str | None = None,
    **kwargs: Any,
) -> SingleRobotEnv:
    """One robot of a full match learns; its four teammates and the other side are teams.

    ``robot``: the learner's agent name; ``teammates``, ``opponents``: team references
    (or :class:`~robocup97.teams.Team` s) for its side and the other; ``observation``: the
    learner's mode (default: what the teammates' line-up gives that robot: ``state`` for
    a Trackies attacker such as the default ``home_1``, ``blobs`` for its goalie). Other
    keywords go to :class:`~robocup97.rl.driven.DrivenEnv`.
    """
    side = robot.split("_", 1)[0]
    if side not in ("home", "away"):
        raise ValueError(f"robot must be an agent name such as 'home_1', got {robot!r}")
    home, away = (teammates, opponents) if side == "home" else (opponents, teammates)
    return SingleRobotEnv(home=home, away=away, learners=(robot,), observation=observation, **kwargs)
