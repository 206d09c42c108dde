"""Optional reward shaping for learning to score: ball progress toward the goal, and touches.

Off unless an env is wrapped: the envs' own rewards stay the zero-sum goal rewards. Each
step, every agent of the wrapper gets, on top of the env's reward,

* ``progress`` x (how many metres nearer the ball came to the centre of the goal that the
  agent's team attacks this step). It is potential-based shaping (the potential is minus
  that distance), so it does not change which policies are optimal in an episodic task
  (Ng, Harada and Russell 1999); a step with a kick-off (the ball re-placed) adds none;
* ``approach`` x (how many metres nearer the agent's robot came to the ball): the same
  kind of potential, which pays for going to the ball before there is any to push;
* ``touch`` x (times the agent's own robot started touching the ball this step). Not
  potential-based: a large weight pays for dribbling in circles.

A step in which the referee re-placed the ball or the robots (a kick-off, a stuck-ball
restart) adds no progress or approach.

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
from robocup97.referee import EventKind

#: Default weights: reward per metre of ball progress, per metre of approach, per touch (ours, L).
PROGRESS, APPROACH, TOUCH = 0.5, 0.1, 0.02
#: Referee events that re-place bodies: no shaping across them.
_REPLACED = (EventKind.KICKOFF, EventKind.STUCK_RESTART)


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
    """The shaping terms of some agents of one match (see the module docstring).

    It finds the match through ``env`` at every call rather than keeping it: a copy of
    the env is a re-simulated new one (:mod:`robocup97.copying`).
    """

    def __init__(
        self, env: Any, agents: Sequence[str], progress: float, approach: float, touch: float
    ) -> None:
        for name, value in (("progress", progress), ("approach", approach), ("touch", touch)):
            if not (isinstance(value, (int, float)) and math.isfinite(value)):
                raise ValueError(f"shaping weight {name} must be a finite number, got {value!r}")
        self.env, self.weights = env, (float(progress), float(approach), float(touch))
        everyone = match_of(env).possible_agents
        self.agents = tuple(agents)
        self.rows = [everyone.index(a) for a in self.agents]

    def start(self) -> None:
        self._last = self._distances(match_of(self.env))

    def _distances(self, m: RoboCup97Env) -> tuple[list[float], list[float]]:
        """Per agent: the ball's distance to the goal it attacks, and its robot's to the ball."""
        ball, robots = m.physics.ball, m.physics.robots
        bx, by = float(ball[0]), float(ball[1])
        hl, attacks = m.world.field.half_length, m.referee.attacks
        to_goal = [math.hypot(attacks[row // TEAM_SIZE].sign * hl - bx, by) for row in self.rows]
        to_ball = [math.hypot(float(robots[row, 0]) - bx, float(robots[row, 1]) - by) for row in self.rows]
        return to_goal, to_ball

    def bonus(self) -> dict[str, float]:
        m = match_of(self.env)
        now = self._distances(m)
        (goal_before, ball_before), (goal_now, ball_now) = self._last, now
        self._last = now
        events = m.referee.events
        replaced = any(e.step == m._step and e.kind in _REPLACED for e in events[-3:])
        progress, approach, touch = self.weights
        touches = m.physics.touches
        out = {}
        for k, (agent, row) in enumerate(zip(self.agents, self.rows)):
            value = touch * int(touches[row])
            if not replaced:
                value += progress * (goal_before[k] - goal_now[k]) + approach * (ball_before[k] - ball_now[k])
            out[agent] = value
        return out


class ShapedRewards(BaseParallelWrapper):
    """A PettingZoo env whose rewards carry the shaping terms (module docstring)."""

    def __init__(
        self, env: Any, progress: float = PROGRESS, approach: float = APPROACH, touch: float = TOUCH
    ) -> None:
        match_of(env)  # a clear error for anything else
        super().__init__(env)
        self.shaper = _Shaper(env, env.possible_agents, progress, approach, touch)

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        observations, infos = self.env.reset(seed=seed, options=options)
        self.shaper.start()
        return observations, {a: info | {"shaping": 0.0} for a, info in infos.items()}

    def step(self, actions: dict) -> tuple[dict, dict, dict, dict, dict]:
        observations, rewards, terminations, truncations, infos = self.env.step(actions)
        bonus = self.shaper.bonus()
        rewards = {a: r + bonus[a] for a, r in rewards.items()}
        infos = {a: info | {"shaping": bonus[a]} for a, info in infos.items()}
        return observations, rewards, terminations, truncations, infos


class ShapedReward(gym.Wrapper):
    """A single-robot Gymnasium env whose reward carries the shaping terms (module docstring)."""

    def __init__(
        self, env: gym.Env, progress: float = PROGRESS, approach: float = APPROACH, touch: float = TOUCH
    ) -> None:
        super().__init__(env)
        self.agent = env.unwrapped.agent
        self.shaper = _Shaper(env.unwrapped, (self.agent,), progress, approach, touch)

    def reset(self, **kwargs: Any) -> tuple[Any, dict]:
        observation, info = self.env.reset(**kwargs)
        self.shaper.start()
        return observation, info | {"shaping": 0.0}

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict]:
        observation, reward, terminated, truncated, info = self.env.step(action)
        bonus = self.shaper.bonus()[self.agent]
        return observation, reward + bonus, terminated, truncated, info | {"shaping": bonus}
