"""Optional reward shaping for learning to score: ball progress toward the goal, and touches.

Off unless an env is wrapped: the envs' own rewards stay the zero-sum goal rewards. Each
step, every agent of the wrapper gets, on top of the env's reward,

* ``progress`` x (how many metres nearer the ball came to the centre of the goal that the
  agent's team attacks this step). It is potential-based shaping (the potential is minus
  that distance), so it does not change which policies are optimal in an episodic task
  (Ng, Harada and Russell 1999); a step with a kick-off (the ball re-placed) adds none;
* ``touch`` x (times the agent's own robot started touching the ball this step). Not
  potential-based: a large weight pays for dribbling in circles.

The bonus is also reported as ``info["shaping"]``. :class:`ShapedRewards` wraps a
PettingZoo env (:class:`~robocup97.env.RoboCup97Env`, :class:`~robocup97.rl.driven.DrivenEnv`,
or a wrapper of one), :class:`ShapedReward` a Gymnasium one
(:class:`~robocup97.rl.single.SingleRobotEnv`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import gymnasium as gym
from pettingzoo.utils.wrappers import BaseParallelWrapper

from robocup97.env import RoboCup97Env
from robocup97.lineup import TEAM_SIZE
from robocup97.referee import TEAM_NAMES

#: Default weights: reward per metre of ball progress, and per touch (ours, L).
PROGRESS, TOUCH = 0.25, 0.02


def match_of(env: Any) -> RoboCup97Env:
    """The RoboCup97Env under ``env`` (through ``.env`` / ``.driven`` of wrappers)."""
    seen = env
    for _ in range(32):
        if isinstance(seen, RoboCup97Env):
            return seen
        seen = getattr(seen, "driven", None) or getattr(seen, "env", None)
        if seen is None:
            break
    raise ValueError(f"{env!r} does not wrap a robocup97 RoboCup97Env")


class _Shaper:
    """The shaping terms of some agents of one match (see the module docstring)."""

    def __init__(self, match: RoboCup97Env, agents: Sequence[str], progress: float, touch: float) -> None:
        for name, value in (("progress", progress), ("touch", touch)):
            if not math.isfinite(value):
                raise ValueError(f"shaping weight {name} must be a finite number, got {value!r}")
        self.match, self.progress, self.touch = match, float(progress), float(touch)
        everyone = match.possible_agents
        self.agents = tuple(agents)
        self.rows = [everyone.index(a) for a in self.agents]
        self.sides = sorted({TEAM_NAMES.index(a.split("_", 1)[0]) for a in self.agents})

    def start(self) -> None:
        self._distance = self._distances()

    def _distances(self) -> dict[int, float]:
        m = self.match
        bx, by = float(m.physics.ball[0]), float(m.physics.ball[1])
        hl = m.world.field.half_length
        attacks = m.referee.attacks
        return {t: math.hypot(attacks[t].sign * hl - bx, by) for t in self.sides}

    def bonus(self, kickoff: bool) -> dict[str, float]:
        now = self._distances()
        before, self._distance = self._distance, now
        touches = self.match.physics.touches
        out = {}
        for agent, row in zip(self.agents, self.rows):
            t = row // TEAM_SIZE
            gained = 0.0 if kickoff else before[t] - now[t]
            out[agent] = self.progress * gained + self.touch * int(touches[row])
        return out


class ShapedRewards(BaseParallelWrapper):
    """A PettingZoo env whose rewards carry the shaping terms (module docstring)."""

    def __init__(self, env: Any, progress: float = PROGRESS, touch: float = TOUCH) -> None:
        super().__init__(env)
        self.shaper = _Shaper(match_of(env), env.possible_agents, progress, touch)

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        observations, infos = self.env.reset(seed=seed, options=options)
        self.shaper.start()
        return observations, {a: info | {"shaping": 0.0} for a, info in infos.items()}

    def step(self, actions: dict) -> tuple[dict, dict, dict, dict, dict]:
        observations, rewards, terminations, truncations, infos = self.env.step(actions)
        kickoff = any(info.get("kickoff", False) for info in infos.values())
        bonus = self.shaper.bonus(kickoff)
        rewards = {a: r + bonus[a] for a, r in rewards.items()}
        infos = {a: info | {"shaping": bonus[a]} for a, info in infos.items()}
        return observations, rewards, terminations, truncations, infos


class ShapedReward(gym.Wrapper):
    """A single-robot Gymnasium env whose reward carries the shaping terms (module docstring)."""

    def __init__(self, env: gym.Env, progress: float = PROGRESS, touch: float = TOUCH) -> None:
        super().__init__(env)
        self.agent = env.unwrapped.agent
        self.shaper = _Shaper(match_of(env.unwrapped), (self.agent,), progress, touch)

    def reset(self, **kwargs: Any) -> tuple[Any, dict]:
        observation, info = self.env.reset(**kwargs)
        self.shaper.start()
        return observation, info | {"shaping": 0.0}

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict]:
        observation, reward, terminated, truncated, info = self.env.step(action)
        bonus = self.shaper.bonus(bool(info.get("kickoff", False)))[self.agent]
        return observation, reward + bonus, terminated, truncated, info | {"shaping": bonus}
