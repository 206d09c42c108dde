"""Teams inside the env: a match in which teams drive some robots and the learner the rest.

:class:`DrivenEnv` is a PettingZoo ParallelEnv over a :class:`~robocup97.env.RoboCup97Env`
whose agents are only the learner's robots. Each side is either a
:class:`~robocup97.lineup.Lineup` (its robots are the learner's) or a team (a
:func:`~robocup97.teams.load_team` reference: a shipped name, ``module:attr``,
``path/to/file.py:attr``, or a :class:`~robocup97.teams.Team`), which drives every robot
of its side that is not listed in ``learners``. Robots listed in ``bench`` stand still
off the field (see :data:`BENCH_DISTANCE`), so a scenario can be one attacker and a ball.

A team plays as in :func:`robocup97.match.play_match`, through the same guard: it is
reset with a seed derived from the env's generator, gets its five observations and
(rich) infos every step, and a team that raises, returns an invalid action or is too slow
(1/30 s a step plus a 10 s bank; a hang is interrupted on the main thread) is a
:class:`TeamFault`. ``on_fault="raise"`` (default) raises it from ``step``;
``on_fault="forfeit"`` ends the episode instead (every learner agent truncated, a
``RuntimeWarning``, ``info["team_fault"]`` true and the fault kept in :attr:`faults`).
Either way nothing is silently ignored.

Copies and pickles re-simulate (:mod:`robocup97.copying`): the teams are rebuilt, reset
and replayed too, so a team must keep the Team protocol (all match state made in
``reset``) for a copy to be exact; the copy checks it.
"""

from __future__ import annotations

import math
import signal
import threading
import time
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from robocup97.copying import ActionLog, Resimulated
from robocup97.env import RICH_INFO_KEYS, RoboCup97Env, check_action
from robocup97.errors import ActionError
from robocup97.field import WORLD, Drive, RobotSpec, Side, World
from robocup97.lineup import TEAM_SIZE, Lineup
from robocup97.match.guard import DEFAULT_OVERAGE_S, DEFAULT_STEP_BUDGET_S, Guard, Status, TeamHang
from robocup97.referee import TEAM_NAMES, KickoffFormation, MatchRules, StandardKickoff
from robocup97.teams import Team, load_team
from robocup97.world.drive import PWS_STOP

#: How far below the field (m, along -y) benched robots stand, one metre apart. At 10 km a
#: robot is below a hundredth of a pixel in every camera, while the tracker needs a region
#: of 2 pixels (``geometry.MIN_AREA``): no robot on the field ever sees one. ``truth``
#: shows a benched robot clipped to its position bound (6 m).
BENCH_DISTANCE = 10_000.0
ON_FAULT = ("raise", "forfeit")
#: A side: the learner's robots (a line-up) or a team that drives them.
SideSpec = Lineup | Team | str


class TeamFault(RuntimeError):
    """A team driven inside the env raised, returned an invalid action or was too slow."""

    def __init__(self, side: str, team: str, status: Status, message: str) -> None:
        self.side, self.team, self.status, self.message = side, team, status, message
        super().__init__(f"{status.value}: {message}")


@dataclass(frozen=True)
class BenchedKickoff:
    """A kick-off formation with some robots standing off the field (``bench``: world indices)."""

    formation: KickoffFormation
    bench: tuple[int, ...]

    def __call__(
        self,
        kicking_team: int,
        attacks: tuple[Side, Side],
        specs: tuple[RobotSpec, ...],
        team: np.ndarray,
        world: World,
        rng: np.random.Generator,
    ) -> np.ndarray | tuple[np.ndarray, Sequence[float]]:
        placed = self.formation(kicking_team, attacks, specs, team, world, rng)
        poses, ball = placed if isinstance(placed, tuple) else (placed, (0.0, 0.0))
        poses = np.array(poses, dtype=np.float64)
        for k, i in enumerate(self.bench):
            poses[i] = bench_pose(world, k)
        return poses, ball


def bench_pose(world: World, k: int) -> tuple[float, float, float]:
    """Where the ``k``-th benched robot stands (see :data:`BENCH_DISTANCE`)."""
    return (-world.field.half_length + k, -(world.field.half_width + BENCH_DISTANCE), 0.0)


class _StepWatchdog:
    """Interrupts a team's ``act`` that runs past its hang limit, one step at a time.

    The interrupt of :class:`robocup97.match.guard.Watchdog` (``TeamHang`` raised inside the
    act and caught by the guard as TIMEOUT), armed around each act rather than for a
    whole match, since an env's steps are interleaved with the learner's own code: a
    one-shot real-time timer at the limit (then every 0.1 s until cleared). The handler
    is installed once per process, at the first reset where the main thread's timer is
    free; if anyone replaces it, acts are only timed (as on other threads).
    """

    PERIOD_S = 0.1
    #: The guard whose act is running now (one at a time: acts run on the main thread).
    running: Guard | None = None

    @classmethod
    def install(cls) -> bool:
        """Install the handler if possible; whether acts can be interrupted."""
        if not hasattr(signal, "setitimer") or threading.current_thread() is not threading.main_thread():
            return False
        if signal.getsignal(signal.SIGALRM) is not cls._on_alarm:
            if signal.getitimer(signal.ITIMER_REAL) != (0.0, 0.0):
                return False  # someone else's timer is running
            signal.signal(signal.SIGALRM, cls._on_alarm)
        return True

    @classmethod
    def act(cls, guard: Guard, observations: tuple, infos: tuple, armed: bool) -> dict | None:
        if not armed or signal.getsignal(signal.SIGALRM) is not cls._on_alarm:
            return guard.act(observations, infos)
        cls.running = guard
        signal.setitimer(signal.ITIMER_REAL, guard.hang_limit_s + 0.01, cls.PERIOD_S)
        try:
            return guard.act(observations, infos)
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0.0, 0.0)
            cls.running = None

    @staticmethod
    def _on_alarm(signum: int, frame: Any) -> None:
        guard = _StepWatchdog.running
        if guard is None or guard.running_since is None:
            return
        if time.perf_counter() - guard.running_since > guard.hang_limit_s:
            guard.running_since = None
            raise TeamHang


def _placeholder(space: spaces.Space) -> Any:
    """A fixed element of ``space``: what a team sees in a slot the learner drives in another mode."""
    if isinstance(space, spaces.Discrete):
        return int(space.start)
    if isinstance(space, spaces.MultiDiscrete):
        return np.zeros(space.shape, dtype=space.dtype)
    return np.clip(np.zeros(space.shape, dtype=space.dtype), space.low, space.high)


class DrivenEnv(Resimulated, ParallelEnv):
    """A match in which teams drive some robots and the learner the others (module docstring).

    **Agents.** The learner's robots: ``learners`` (default: every robot of a side given
    as a :class:`~robocup97.lineup.Lineup`, less the benched), named as in
    :class:`~robocup97.env.RoboCup97Env` (``home_1``, ``away_0``, ...).

    **Spaces, rewards, episode end** as in :class:`~robocup97.env.RoboCup97Env` for those
    agents. **Infos** as there (numbers only by default), plus ``team_fault`` when a team
    drives robots.

    **Arguments.** ``home``, ``away``: a :class:`~robocup97.lineup.Lineup` (the learner's
    robots) or a team reference / :class:`~robocup97.teams.Team`; ``learners``: agent
    names the learner drives (robots of a team's side may be among them: the team's action
    for them is dropped); ``bench``: agent names that stand still off the field;
    ``observation``: the observation mode of every learner robot (default: its side's
    line-up's; a team whose robot the learner drives in another mode sees a fixed
    placeholder in that slot); ``on_fault``: ``"raise"`` or ``"forfeit"``;
    ``step_budget_s``, ``overage_s``: a team's time budget (as in
    :func:`robocup97.match.play_match`); ``rules``, ``noise``, ``observation_options``,
    ``world``, ``kickoff``, ``render_mode``, ``info_mode``: as for
    :class:`~robocup97.env.RoboCup97Env`.
    """

    metadata = {"name": "robocup97_driven_v0", "render_modes": ["human", "rgb_array"], "render_fps": 30}

    def __init__(
        self,
        home: SideSpec | None = None,
        away: SideSpec = "usc_dreamteam",
        learners: Sequence[str] | None = None,
        bench: Sequence[str] = (),
        observation: str | None = None,
        rules: MatchRules | None = None,
        noise: str = "clean",
        observation_options: Mapping[str, Any] | None = None,
        world: World = WORLD,
        kickoff: KickoffFormation | None = None,
        render_mode: str | None = None,
        info_mode: str = "numeric",
        on_fault: str = "raise",
        step_budget_s: float = DEFAULT_STEP_BUDGET_S,
        overage_s: float = DEFAULT_OVERAGE_S,
    ) -> None:
        self._init_kwargs = {
            "home": home, "away": away, "learners": learners, "bench": bench, "observation": observation,
            "rules": rules, "noise": noise, "observation_options": observation_options, "world": world,
            "kickoff": kickoff, "render_mode": render_mode, "info_mode": info_mode, "on_fault": on_fault,
            "step_budget_s": step_budget_s, "overage_s": overage_s,
        }  # fmt: skip
        if on_fault not in ON_FAULT:
            raise ValueError(f"on_fault must be one of {ON_FAULT}, got {on_fault!r}")
        if not (step_budget_s > 0 and math.isfinite(step_budget_s)) or not overage_s >= 0:
            raise ValueError(
                f"step_budget_s must be > 0 and overage_s >= 0, got {step_budget_s!r}, {overage_s!r}"
            )
        self.on_fault, self.step_budget_s, self.overage_s = on_fault, step_budget_s, overage_s
        sides = (home if home is not None else Lineup("learner"), away)
        self.teams: list[Team | None] = [None, None]
        lineups = []
        for t, spec in enumerate(sides):
            if isinstance(spec, Lineup):
                lineups.append(spec)
            elif isinstance(spec, (str, Team)) or hasattr(spec, "act"):
                self.teams[t] = load_team(spec)
                lineups.append(self.teams[t].lineup())
            else:
                raise ValueError(
                    f"{TEAM_NAMES[t]} must be a robocup97.Lineup (the learner's robots) or a team "
                    f"reference (shipped name, module:attr, path/file.py:attr, or a Team), got {spec!r}"
                )
        everyone = [f"{TEAM_NAMES[t]}_{k}" for t in (0, 1) for k in range(TEAM_SIZE)]
        self.bench = _agent_names(bench, everyone, "bench")
        if learners is None:
            learners = [a for t, a in enumerate(everyone) if self.teams[t // TEAM_SIZE] is None]
            learners = [a for a in learners if a not in self.bench]
        self.possible_agents = _agent_names(learners, everyone, "learners")
        if not self.possible_agents:
            raise ValueError("DrivenEnv: the learner drives no robot (learners is empty)")
        if set(self.possible_agents) & set(self.bench):
            both = sorted(set(self.possible_agents) & set(self.bench))
            raise ValueError(f"DrivenEnv: {both} are both learners and benched")
        for i, agent in enumerate(everyone):
            if self.teams[i // TEAM_SIZE] is None and agent not in self.possible_agents + self.bench:
                raise ValueError(
                    f"DrivenEnv: {agent} has no driver: its side is a Lineup, so list it in learners or bench"
                )
        # The learner's robots see in ``observation``; a team's robot the learner drives in
        # another mode shows the team a placeholder in that slot.
        self._placeholders: dict[str, Any] = {}
        if observation is not None:
            lineups = [
                _with_mode(lu, TEAM_NAMES[t], observation, self.possible_agents)
                for t, lu in enumerate(lineups)
            ]
        self.lineups = tuple(lineups)
        driven = any(team is not None for team in self.teams)
        bench_rows = tuple(everyone.index(a) for a in self.bench)
        rules = rules or MatchRules()
        formation = kickoff or StandardKickoff(rules.kickoff_jitter)
        self.env = RoboCup97Env(
            home=lineups[0], away=lineups[1], rules=rules, noise=noise, world=world,
            observation_options=observation_options, render_mode=render_mode,
            kickoff=BenchedKickoff(formation, bench_rows) if bench_rows else formation,
            info_mode="rich" if driven else info_mode,  # teams read the events
        )  # fmt: skip
        if observation is not None:
            for t, team in enumerate(self.teams):
                if team is None:
                    continue
                wanted = team.lineup().observations
                for k in range(TEAM_SIZE):
                    agent = f"{TEAM_NAMES[t]}_{k}"
                    if lineups[t].observations[k] != wanted[k]:
                        space = _team_space(team, t, k, self.env)
                        self._placeholders[agent] = _placeholder(space)
        self.info_mode, self.render_mode = info_mode, render_mode
        self._strip = driven and info_mode == "numeric"
        self._driven = driven
        self._team_agents = [
            tuple(f"{TEAM_NAMES[t]}_{k}" for k in range(TEAM_SIZE)) if team is not None else ()
            for t, team in enumerate(self.teams)
        ]
        self._specs = dict(zip(everyone, self.env.specs))
        # The global state leaves the benched robots out (they take no part, 10 km away):
        # the ball, then each robot on the field in world order, named in ``state_robots``.
        self.state_robots = tuple(a for a in everyone if a not in self.bench)
        self._state_rows = np.array([everyone.index(a) for a in self.state_robots], dtype=np.int64)
        self.state_space = spaces.Box(-20.0, 20.0, shape=(4 + 6 * len(self.state_robots),), dtype=np.float64)
        self._still = {a: _still_action(self._specs[a]) for a in self.bench}
        self.agents: list[str] = []
        self.faults: list[TeamFault] = []
        self._guards: list[Guard] = []

    # --- PettingZoo API ---------------------------------------------------------------------

    def observation_space(self, agent: str) -> spaces.Space:
        if agent not in self.possible_agents:
            raise KeyError(f"{agent!r} is not a learner agent; expected one of {self.possible_agents}")
        return self.env.observation_space(agent)

    def action_space(self, agent: str) -> spaces.Space:
        if agent not in self.possible_agents:
            raise KeyError(f"{agent!r} is not a learner agent; expected one of {self.possible_agents}")
        return self.env.action_space(agent)

    @property
    def np_random(self) -> np.random.Generator | None:
        """The match's generator (wrappers that draw from ``unwrapped.np_random`` draw from it)."""
        return self.env.np_random

    @np_random.setter
    def np_random(self, value: np.random.Generator) -> None:
        self.env.np_random = value

    def reset(
        self, seed: int | None = None, options: dict | None = None
    ) -> tuple[dict[str, Any], dict[str, dict]]:
        observations, infos = self.env.reset(seed=seed, options=options)
        self._guards = []
        team_seeds = self.env.np_random.spawn(1)[0].integers(0, 2**63, size=2)
        for t, team in enumerate(self.teams):
            if team is None:
                continue
            guard = Guard(TEAM_NAMES[t], team, self.step_budget_s, self.overage_s)
            guard.agents = self._team_agents[t]
            guard.reset(int(team_seeds[t]))
            self._guards.append(guard)
        self._armed = self._driven and _StepWatchdog.install()
        self._observations, self._infos = observations, infos
        self.agents = list(self.possible_agents)
        self._fault = False
        for guard in self._guards:
            self._check_guard(guard)
        return self._mine(observations), self._my_infos(infos)

    def step(
        self, actions: Mapping[str, Any]
    ) -> tuple[dict[str, Any], dict[str, float], dict[str, bool], dict[str, bool], dict[str, dict]]:
        if not self.agents:
            raise RuntimeError("the episode is over: call reset() before step()")
        if not isinstance(actions, Mapping) or actions.keys() != set(self.agents):
            expected = f"a dict with an action for each of {self.agents}"
            if not isinstance(actions, Mapping):
                raise ActionError("<all>", actions, expected)
            unknown = [a for a in actions if a not in self.agents]
            missing = [a for a in self.agents if a not in actions]
            agent = unknown[0] if unknown else missing[0]
            raise ActionError(str(agent), actions.get(agent), expected)
        # The learner's actions are checked before any team acts: a refused step leaves
        # every team as it was.
        specs = self._specs
        checked = {a: check_action(a, specs[a], v) for a, v in actions.items()}
        full = dict(self._still)
        for guard in self._guards:
            view = guard.agents
            obs = tuple(self._placeholders.get(a, self._observations[a]) for a in view)
            got = _StepWatchdog.act(guard, obs, tuple(self._infos[a] for a in view), self._armed)
            if got is None:
                return self._faulted(guard)
            full.update(got)
        full.update(checked)
        try:
            observations, rewards, terminations, truncations, infos = self.env.step(full)
        except ActionError as exc:
            guard = next(
                (g for g in self._guards if exc.agent in g.agents and exc.agent not in actions), None
            )
            if guard is None:
                raise  # the learner's own action
            guard.fault(Status.INVALID, f"{guard.side} team {guard.team.name!r}: {exc}")
            return self._faulted(guard)
        self._observations, self._infos = observations, infos
        if not self.env.agents:
            self.agents = []
        mine = self.possible_agents
        return (
            self._mine(observations),
            {a: rewards[a] for a in mine},
            {a: terminations[a] for a in mine},
            {a: truncations[a] for a in mine},
            self._my_infos(infos),
        )

    def _mine(self, observations: Mapping[str, Any]) -> dict[str, Any]:
        return {a: observations[a] for a in self.possible_agents}

    def _my_infos(self, infos: Mapping[str, dict]) -> dict[str, dict]:
        if not self._driven:
            return {a: infos[a] for a in self.possible_agents}
        fault = self._fault
        if self._strip:
            return {
                a: {k: v for k, v in infos[a].items() if k not in RICH_INFO_KEYS} | {"team_fault": fault}
                for a in self.possible_agents
            }
        return {a: infos[a] | {"team_fault": fault} for a in self.possible_agents}

    def _check_guard(self, guard: Guard) -> None:
        if guard.status is not Status.OK:
            self._faulted(guard, at_reset=True)

    def _faulted(self, guard: Guard, at_reset: bool = False) -> Any:
        fault = TeamFault(guard.side, guard.team.name, guard.status, guard.error or "")
        if self.on_fault == "raise":
            raise fault
        self.faults.append(fault)
        warnings.warn(str(fault), RuntimeWarning, stacklevel=3)
        self._fault = True
        self.agents = []
        if at_reset:
            return None
        mine = self.possible_agents
        infos = self._my_infos(self._infos)
        return (
            self._mine(self._observations),
            dict.fromkeys(mine, 0.0),
            dict.fromkeys(mine, False),
            dict.fromkeys(mine, True),
            infos,
        )

    def render(self) -> np.ndarray | None:
        return self.env.render()

    def state(self) -> np.ndarray:
        """Global state (``state_space``): the ball (x, y, vx, vy), then (x, y, heading, vx, vy,
        omega) of each robot of ``state_robots`` (every robot but the benched), heading
        wrapped to [-pi, pi)."""
        physics = self.env.physics
        if physics is None:
            raise RuntimeError("DrivenEnv: call reset() before state()")
        robots = physics.robots[self._state_rows].copy()
        robots[:, 2] = (robots[:, 2] + math.pi) % (2.0 * math.pi) - math.pi
        return np.concatenate([physics.ball, robots.ravel()])

    def close(self) -> None:
        self.env.close()

    # --- beyond PettingZoo ------------------------------------------------------------------

    @property
    def score(self) -> dict[str, int]:
        return self.env.score

    @property
    def events(self) -> list:
        return self.env.events

    def state_hash(self) -> str:
        return self.env.state_hash()

    # --- copies (robocup97.copying) -----------------------------------------------------------

    def _resim_base(self) -> RoboCup97Env:
        return self.env

    def _resim_step(self, log: ActionLog, step: int) -> None:
        self.step(log.actions(step, self.agents))


def _agent_names(names: Sequence[str], everyone: list[str], what: str) -> list[str]:
    if isinstance(names, str):
        names = [names]
    out = []
    for name in names:
        if name not in everyone:
            raise ValueError(f"DrivenEnv: {what} names {name!r}; expected agent names from {everyone}")
        if name not in out:
            out.append(name)
    return sorted(out, key=everyone.index)


def _with_mode(lineup: Lineup, side: str, mode: str, learners: Sequence[str]) -> Lineup:
    observations = tuple(
        mode if f"{side}_{k}" in learners else lineup.observations[k] for k in range(TEAM_SIZE)
    )
    return Lineup(lineup.name, lineup.robots, observations)


def _team_space(team: Team, side: int, k: int, env: RoboCup97Env) -> spaces.Space:
    """The observation space robot ``k`` of ``team`` (playing ``side``) has in the team's own mode."""
    from robocup97.observations import ObservationContext, mode_class

    context = ObservationContext(env.specs, env.team, env.world)
    robot = side * TEAM_SIZE + k
    return mode_class(team.lineup().observations[k])(context, [robot]).space(robot)


def _still_action(spec: RobotSpec) -> Any:
    return PWS_STOP if spec.drive is Drive.PWS else np.zeros(3)
