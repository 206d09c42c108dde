"""Copies and pickles of an env, made by re-simulation: exact, at any time.

pymunk cannot copy a space exactly once bodies touch (its cached contacts are lost; see
``RELIABILITY.md``), so an env is never copied field by field. Instead it keeps what made
it: its constructor's arguments, its random generator as it was just before the last
``reset`` (and that reset's options), and every robot's action since, in an
:class:`ActionLog`. ``pickle``, ``cloudpickle`` and ``copy.deepcopy`` all go through
:meth:`Resimulated.__reduce__`: the copy is built from the same arguments, reset from the
same generator and stepped with the same actions. The env being deterministic, the copy
is then in exactly the original's state (physics, referee, vision memories, noise
channels, teams driven inside the env), and :func:`rebuild` checks that by comparing
``state_hash()`` with the original's.

What it costs: pickling is cheap (the log is one ``int8`` per PWS robot per step); a
copy or an unpickle replays the episode so far, about one env step per step played (see
``docs/rl.md`` for measured figures). What a copy does not keep: attributes changed by
hand after construction, an open ``human`` render window, and anything carried from one
episode to the next other than the generator (pass such things as ``reset`` options).
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np


class ActionLog:
    """Every robot's validated action at every step since reset, in preallocated arrays.

    ``primitives[k, j]`` is the primitive of ``pws_agents[j]`` at step ``k``;
    ``holonomic[k, j]`` the (forward, leftward, turn) command of ``holonomic_agents[j]``.
    The env checks a step's actions into row ``steps`` and increments it once all are
    valid; rows past ``steps`` are stale.
    """

    def __init__(self, pws_agents: Sequence[str], holonomic_agents: Sequence[str], capacity: int) -> None:
        self.pws_agents, self.holonomic_agents = tuple(pws_agents), tuple(holonomic_agents)
        self.primitives = np.zeros((capacity, len(self.pws_agents)), dtype=np.int8)
        self.holonomic = np.zeros((capacity if self.holonomic_agents else 0, len(self.holonomic_agents), 3))
        self.steps = 0

    def actions(self, step: int, agents: Sequence[str] | None = None) -> dict[str, Any]:
        """The action dict of step ``step`` (all agents, or only ``agents``), as the env takes it."""
        out: dict[str, Any] = {}
        for j, agent in enumerate(self.pws_agents):
            out[agent] = int(self.primitives[step, j])
        for j, agent in enumerate(self.holonomic_agents):
            out[agent] = self.holonomic[step, j].copy()
        return out if agents is None else {a: out[a] for a in agents}

    def __getstate__(self) -> dict[str, Any]:
        # Only the rows played: a pickle of a fresh episode is small.
        state = dict(self.__dict__)
        state["primitives"] = self.primitives[: self.steps].copy()
        state["holonomic"] = self.holonomic[: self.steps].copy()
        return state


@dataclass(frozen=True)
class Episode:
    """How the current episode began: the generator just before ``reset`` and its options."""

    generator: np.random.Generator
    options: dict | None


class Resimulated:
    """Mixin: ``pickle``, ``cloudpickle`` and ``copy.deepcopy`` by re-simulation (module docstring).

    A class keeps its constructor's keyword arguments in ``self._init_kwargs`` and says
    which :class:`~robocup97.env.RoboCup97Env` holds the episode record
    (:meth:`_resim_base`) and how to step itself with a logged step (:meth:`_resim_step`).
    """

    _init_kwargs: dict[str, Any]
    #: Attributes set on the env from outside (say, Gymnasium's ``spec``) that a copy keeps.
    _resim_keep: tuple[str, ...] = ()

    def _resim_base(self) -> Any:
        """The RoboCup97Env whose ``_episode`` and ``_log`` record this env's episode."""
        raise NotImplementedError

    def _resim_step(self, log: ActionLog, step: int) -> None:
        """Step this env with the actions logged at ``step`` (its own API's form)."""
        raise NotImplementedError

    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]:
        base = self._resim_base()
        kept = {name: getattr(self, name) for name in self._resim_keep if hasattr(self, name)}
        if base._episode is None:
            return rebuild, (type(self), self._init_kwargs, kept, None, None, None, base.np_random)
        record = (base._episode, base._log, base.state_hash(), base.np_random)
        return rebuild, (type(self), self._init_kwargs, kept, *record)


def rebuild(
    cls: type,
    kwargs: dict[str, Any],
    kept: dict[str, Any],
    episode: Episode | None,
    log: ActionLog | None,
    expected_hash: str | None,
    generator: np.random.Generator | None,
) -> Any:
    """A new ``cls(**kwargs)`` brought to the recorded state by replaying its episode.

    ``generator`` is the original's generator now: draws made from it since the reset (by
    wrappers such as SuperSuit's frame skip) shape the next episodes, so the copy takes
    it over after the replay. Raises ``RuntimeError`` if the replay does not end in the
    recorded state (something in the env, or a team driven inside it, is not deterministic).
    """
    env = cls(**kwargs)
    for name, value in kept.items():
        setattr(env, name, value)
    base = env._resim_base()
    if episode is None:
        base.np_random = copy.deepcopy(generator)
        return env
    base.np_random = copy.deepcopy(episode.generator)
    render_mode = base.render_mode
    base.render_mode = None  # a replay draws nothing
    try:
        env.reset(options=episode.options)
        for step in range(log.steps):
            env._resim_step(log, step)
    finally:
        base.render_mode = render_mode
    if base.state_hash() != expected_hash:
        raise RuntimeError(
            f"a copy of {cls.__name__} replayed {log.steps} steps but did not reach the original's state: "
            "the env or a team inside it is not deterministic (a team must rebuild all its match state "
            "in reset(seed) and draw only from generators seeded there)"
        )
    base.np_random = copy.deepcopy(generator)
    return env
