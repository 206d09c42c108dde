"""The PettingZoo face of the simulator: ``RoboCup97Env`` and ``parallel_env``.

The env owns no physics, rules or vision of its own; it wires the rooms together each
step (actions -> drive commands -> physics -> referee -> snapshot -> observations) and
speaks the PettingZoo Parallel API.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import inspect
import numbers
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from numba import njit
from pettingzoo import ParallelEnv
from pettingzoo.utils import parallel_to_aec, wrappers

from robocup97.copying import ActionLog, Episode, Resimulated
from robocup97.errors import ActionError
from robocup97.field import STEP_SECONDS, WORLD, Drive, RobotSpec, World
from robocup97.lineup import TEAM_SIZE, Lineup
from robocup97.observations import ObservationContext, ObservationMode, mode_class
from robocup97.referee import TEAM_NAMES, Event, EventKind, KickoffFormation, MatchRules, Referee
from robocup97.world.drive import PWS_PRIMITIVE_NAMES, PWS_PRIMITIVES, action_space
from robocup97.world.physics import Physics
from robocup97.world.snapshot import Snapshot

ENV_ID = "robocup97_v0"
#: ``info_mode`` values: numbers only (stackable by tensor libraries), or with the rich objects.
INFO_MODES = ("numeric", "rich")
#: The info keys only ``info_mode="rich"`` has (objects and names, not numbers).
RICH_INFO_KEYS = frozenset({"time", "score", "events", "frame_noise"})
#: What the three numbers of a holonomic robot's action are (fractions of its maxima).
HOLONOMIC_LABELS = ("forward", "leftward", "turn")
#: The types of a step's PWS actions that the all-at-once check takes (none, or plain ints).
_PLAIN_INT = frozenset({int})
#: How many PWS primitives there are (ids 0 .. _N_PWS - 1: robocup97.world.drive).
_N_PWS = len(PWS_PRIMITIVE_NAMES)
#: The PWS primitive ids as bytes (deleting them from a step's primitives leaves the invalid ones).
_PRIMITIVE_IDS = bytes(range(_N_PWS))


def agent_name(side: int, number: int) -> str:
    return f"{TEAM_NAMES[side]}_{number}"


class RoboCup97Env(Resimulated, ParallelEnv):
    """A RoboCup-97 middle-size match: five robots a side, ten minutes, the 1997 field.

    **Agents.** ``home_0`` ... ``home_4`` and ``away_0`` ... ``away_4``; robot ``k`` of a
    :class:`~robocup97.lineup.Lineup` is ``<side>_<k>``. The home side defends the blue
    goal in the first half (``MatchRules.home_defends``); sides swap at half-time.

    **Action space** (per robot, by its drive): PWS robots take ``Discrete(9)``, the
    paper's nine primitives, ``3 * left + right`` with each motor 0 back, 1 stop,
    2 forward (0 both back, 4 stop, 8 both forward; see :mod:`robocup97.world.drive`);
    holonomic robots take ``Box(-1, 1, (3,))`` (forward, leftward, turn, as fractions of
    their maxima). Anything else raises :class:`~robocup97.errors.ActionError` naming the
    robot and the value. Every space carries ``space.labels``, a name for each action.

    **Observation space** (per robot, by the mode its line-up names; ``space.labels``
    names every element, ``docs/rl.md`` tabulates them):

    * ``truth``: ``Box`` of 48 float32 in the robot's attacking frame (+x toward the goal
      it attacks): itself (x, y, cos, sin, vx, vy, omega), the ball (x, y, vx, vy), its
      four teammates and five opponents by number (x, y, cos, sin each), the fraction of
      the half played (:data:`robocup97.observations.TRUTH_LAYOUT`). Privileged.
    * ``state``: ``MultiDiscrete([360, 12, 30, 12, 2])``: the paper's shooting state, then
      the ball, goal and opponent substates and the occluded flag, from its own camera.
    * ``blobs``: ``Box`` of 78 float32: the colour tracker's six slots (ball, target goal,
      own goal, three robots) of 13 fields each (seen, centre, box, area, post heights,
      bearing, elevation, span), image units divided by the image size.
    * ``pixels``: ``Box(0, 255, (H, W, 3), uint8)``, the camera image after the link:
      72 x 96 for an attacker's wide lens, 96 x 96 for a goalie's mirror (so a learner
      batching pixels groups agents by role: :func:`robocup97.rl.role_group_map`).

    **Rewards.** Zero-sum goal rewards: +1 to every robot of the side credited with a
    goal (own goals count for the other side), -1 to every robot of the other side.

    **Starting state.** Kick-off formation (:class:`robocup97.referee.StandardKickoff`),
    home kicking off, positions jittered from the seeded generator.

    **Episode end.** Every agent is truncated at full time (``rules.match_steps``, 18,000
    steps of 1/30 s by default, or ``max_cycles`` if given). With
    ``MatchRules(first_goal_ends=True)`` every agent is terminated at the first goal.

    **Infos** (one dict per agent, the same keys for every agent, numbers only, so a
    tensor library can stack them): ``step`` (steps of 1/30 s since reset), ``half``,
    ``kickoff`` (a kick-off this step), ``goals_for`` and ``goals_against`` (the agent's
    side's score and the other's) and, when any robot sees through a camera, ``frame_corrupted``,
    ``frame_kind`` (0 clean, 1 black and white, 2 snow, 3 repeat:
    :data:`robocup97.vision.noise.FRAME_KINDS`) and ``corrupted_frames`` (since reset;
    0 for ``truth`` robots). ``info_mode="rich"`` adds ``time`` (s), ``score`` ({"home",
    "away"}), ``events`` (this step's :class:`~robocup97.referee.Event` s) and
    ``frame_noise`` (the frame kind's name); :attr:`events` and :attr:`score` hold them in
    either mode.

    **Copies.** ``pickle``, ``cloudpickle`` and ``copy.deepcopy`` work at any time and
    the copy continues exactly as the original would: it is rebuilt from the
    constructor's arguments and replays the episode's actions (:mod:`robocup97.copying`).

    **Arguments.** ``home``, ``away``: :class:`~robocup97.lineup.Lineup` (default: a
    goalie and four attackers, ``truth``); ``rules``: :class:`~robocup97.referee.MatchRules`;
    ``noise``: transmission-noise profile name for the vision modes (``"clean"``,
    ``"robocup97"``); ``observation_options``: settings handed to the observation modes
    (``{"vision_path": "geometric" | "pixels"}``); ``world``:
    :class:`~robocup97.field.World`; ``kickoff``: a kick-off formation strategy (it may
    place the ball too); ``render_mode``: ``"rgb_array"`` or ``"human"``; ``max_cycles``:
    override the match length in steps; ``info_mode``: ``"numeric"`` (default) or
    ``"rich"``.

    **Version history.** v0: first release (numeric infos by default, ``first_goal_ends``,
    copies by re-simulation and ``space.labels`` came within v0: the dynamics are unchanged).
    """

    metadata = {
        "name": ENV_ID,
        "render_modes": ["human", "rgb_array"],
        "render_fps": 30,
        "is_parallelizable": True,
    }

    def __init__(
        self,
        home: Lineup | None = None,
        away: Lineup | None = None,
        rules: MatchRules | None = None,
        noise: str = "clean",
        observation_options: Mapping[str, Any] | None = None,
        world: World = WORLD,
        kickoff: KickoffFormation | None = None,
        render_mode: str | None = None,
        max_cycles: int | None = None,
        info_mode: str = "numeric",
    ) -> None:
        # Kept for copies and pickles, which rebuild the env and replay its episode.
        self._init_kwargs = {
            "home": home, "away": away, "rules": rules, "noise": noise,
            "observation_options": observation_options, "world": world, "kickoff": kickoff,
            "render_mode": render_mode, "max_cycles": max_cycles, "info_mode": info_mode,
        }  # fmt: skip
        self.lineups = (home or Lineup("home"), away or Lineup("away"))
        for side, lineup in zip(TEAM_NAMES, self.lineups):
            if not isinstance(lineup, Lineup):
                raise ValueError(f"{side} must be a robocup97.Lineup, got {lineup!r}")
        self.rules = rules or MatchRules()
        if max_cycles is not None:
            if not isinstance(max_cycles, numbers.Integral) or max_cycles < 1:
                raise ValueError(f"max_cycles must be a whole number >= 1, got {max_cycles!r}")
            self.rules = dataclasses.replace(self.rules, match_seconds=max_cycles * STEP_SECONDS)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}"
            )
        if info_mode not in INFO_MODES:
            raise ValueError(f"info_mode must be one of {INFO_MODES}, got {info_mode!r}")
        self.info_mode = info_mode
        self.render_mode = render_mode
        self.world = world
        self.kickoff = kickoff
        self.possible_agents = [agent_name(t, k) for t in (0, 1) for k in range(TEAM_SIZE)]
        self.agents: list[str] = []
        self.specs = tuple(spec for lineup in self.lineups for spec in lineup.robots)
        self.team = np.repeat(np.arange(2), TEAM_SIZE)
        self._teams = tuple(self.team.tolist())
        pws = [spec.drive is Drive.PWS for spec in self.specs]
        self._pws_agents = [(i, a) for i, a in enumerate(self.possible_agents) if pws[i]]
        self._holonomic_agents = [(i, a) for i, a in enumerate(self.possible_agents) if not pws[i]]
        self._pws_rows = np.array([i for i, _ in self._pws_agents], dtype=np.intp)
        self._pws_names = tuple(a for _, a in self._pws_agents)
        self._holonomic_rows = np.array([i for i, _ in self._holonomic_agents], dtype=np.intp)
        rows = self._holonomic_rows
        # A team's holonomic robots are consecutive rows: a slice takes and writes them for less.
        consecutive = len(rows) > 0 and bool((np.diff(rows) == 1).all())
        self._holonomic_take = slice(int(rows[0]), int(rows[-1]) + 1) if consecutive else rows
        self.action_spaces = {a: _labelled_action_space(s) for a, s in zip(self.possible_agents, self.specs)}
        self._log = ActionLog(
            [a for _, a in self._pws_agents], [a for _, a in self._holonomic_agents], self.rules.match_steps
        )
        self._episode: Episode | None = None
        context = ObservationContext(
            self.specs,
            self.team,
            world,
            noise,
            dict(observation_options or {}),
            rich_infos=info_mode == "rich",
        )
        self.modes: list[ObservationMode] = []
        self._mode_of = [0] * len(self.specs)
        wanted = [mode for lineup in self.lineups for mode in lineup.observations]
        for name in dict.fromkeys(wanted):  # first-seen order: deterministic
            robots = [i for i, m in enumerate(wanted) if m == name]
            for i in robots:
                self._mode_of[i] = len(self.modes)
            self.modes.append(mode_class(name)(context, robots))
        self.observation_spaces = {
            a: self.modes[self._mode_of[i]].space(i) for i, a in enumerate(self.possible_agents)
        }
        # Every agent's infos have the same keys: a mode's keys take their neutral values
        # for the robots of other modes.
        self._info_defaults: dict[str, Any] = {}
        for mode in self.modes:
            self._info_defaults.update(mode.info_defaults)
        self.state_space = spaces.Box(-20.0, 20.0, shape=(4 + 6 * len(self.specs),), dtype=np.float64)
        self._commands = np.zeros((len(self.specs), 3))
        self._half_starts = self.rules.half_starts()
        self._match_steps = self.rules.match_steps  # (a property: worked out once, not every step)
        self._half_steps = self._match_steps / self.rules.halves
        self._sides = (tuple(self.possible_agents[:TEAM_SIZE]), tuple(self.possible_agents[TEAM_SIZE:]))
        # The step's reward and end dicts of almost every step, built once and copied: PettingZoo
        # hands out fresh dicts a step, and a copy costs a fifth of building one. No goal: the
        # home side's 0.0 and the away side's -0.0 (the -diff of a step's goal difference 0.0).
        self._level_rewards = {**dict.fromkeys(self._sides[0], 0.0), **dict.fromkeys(self._sides[1], -0.0)}
        self._flags = {flag: dict.fromkeys(self.possible_agents, flag) for flag in (False, True)}
        # One mode for every robot, in agent order (the usual env): its lists are the env's.
        self._single_mode = len(self.modes) == 1 and self.modes[0].robots == tuple(range(len(self.specs)))
        self.np_random: np.random.Generator | None = None
        self.physics: Physics | None = None
        self._viewer: Any = None

    # --- PettingZoo API -------------------------------------------------------------------

    def observation_space(self, agent: str) -> spaces.Space:
        return self.observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Space:
        return self.action_spaces[agent]

    def reset(
        self, seed: int | None = None, options: dict | None = None
    ) -> tuple[dict[str, Any], dict[str, dict]]:
        if seed is not None or self.np_random is None:
            self.np_random, _ = seeding.np_random(_check_seed(seed))
        # What a copy needs to begin this episode again (the generator before it spawns).
        self._episode = Episode(copy.deepcopy(self.np_random), copy.deepcopy(options))
        self._log.steps = 0
        # Independent child streams: kick-offs and each observation mode (noise) draw
        # from their own, so adding a vision mode never changes the kick-off jitter.
        kickoff_rng, *mode_rngs = self.np_random.spawn(1 + len(self.modes))
        self.physics = Physics(self.specs, self.world)
        self.referee = Referee(
            self.rules, self.specs, self.team, tuple(self.possible_agents), self.world, self.kickoff
        )
        self._step = 0
        self.agents = list(self.possible_agents)
        events = self.referee.start(self.physics, kickoff_rng)
        snapshot = self.snapshot()
        for mode, rng in zip(self.modes, mode_rngs):
            mode.reset(snapshot, rng)
        observations, infos = self._observe(snapshot, events)
        return observations, infos

    def step(
        self, actions: Mapping[str, Any]
    ) -> tuple[dict[str, Any], dict[str, float], dict[str, bool], dict[str, bool], dict[str, dict]]:
        if not self.agents:
            raise RuntimeError("the match is over: call reset() before step()")
        self._set_commands(actions)
        self.physics.step(self._commands)
        self._step += 1
        events, (home_goals, away_goals) = self.referee.judge(self._step, self.physics)
        snapshot = self.snapshot()
        observations, infos = self._observe(snapshot, events)
        if home_goals == away_goals:
            rewards = self._level_rewards.copy()
        else:
            diff = float(home_goals - away_goals)
            rewards = dict.fromkeys(self._sides[0], diff)
            rewards.update(dict.fromkeys(self._sides[1], -diff))
        ended = self.referee.ended  # a goal ended it (rules.first_goal_ends)
        over = self._step >= self._match_steps and not ended
        terminations = self._flags[ended].copy()
        truncations = self._flags[over].copy()
        if over or ended:
            self.agents = []
        if self.render_mode == "human":
            self.render()
        return observations, rewards, terminations, truncations, infos

    def _set_commands(self, actions: Mapping[str, Any]) -> None:
        if type(actions) is not dict and not isinstance(actions, Mapping):
            raise ActionError("<all>", actions, "a dict from agent name to action")
        if type(actions) is not dict or len(actions) != len(self.action_spaces) or self._holonomic_agents:
            self._check_agents(actions)  # else the look-ups below check the names of a dict of the right size
        try:
            values = list(map(actions.__getitem__, self._pws_names))
        except KeyError:
            self._check_agents(actions)
            raise
        # Plain ints in [0, _N_PWS), nearly every step, are checked all at once: as bytes (which
        # refuses a negative int) with no byte left once the valid ids are deleted. Anything
        # else (numpy ints, 0-d integer arrays, bad values) is checked robot by robot; bool
        # is an int subclass but no primitive.
        try:
            primitives = bytes(values) if {*map(type, values)} <= _PLAIN_INT else None
        except ValueError:  # a negative int
            primitives = None
        if primitives is None or primitives.translate(None, _PRIMITIVE_IDS):
            for k, action in enumerate(values):
                if type(action) is not int or not 0 <= action < _N_PWS:
                    values[k] = _primitive(action, self._pws_names[k])
            primitives = bytes(values)
        log = self._log
        if self._holonomic_agents:  # all rows in one numpy assignment
            held = [_holonomic(actions[a], a) for _, a in self._holonomic_agents]
            self._commands[self._holonomic_take] = held
            log.holonomic[log.steps] = self._commands[self._holonomic_take]
        # The checked primitives go into this step's row of the action log (kept for copies);
        # the row counts only once every action is valid.
        _pws_commands(primitives, log.steps, log.primitives, self._pws_rows, PWS_PRIMITIVES, self._commands)
        log.steps += 1

    def _check_agents(self, actions: Mapping[str, Any]) -> None:
        """An ActionError unless ``actions`` holds exactly one action for every agent."""
        if actions.keys() != self.action_spaces.keys():
            missing = [a for a in self.possible_agents if a not in actions]
            unknown = [a for a in actions if a not in self.action_spaces]
            if unknown:
                raise ActionError(str(unknown[0]), actions[unknown[0]], f"agents from {self.possible_agents}")
            raise ActionError(missing[0], None, "an action for every robot (missing)")

    def _observe(self, snapshot: Snapshot, events: list[Event]) -> tuple[dict[str, Any], dict[str, dict]]:
        if self._single_mode:
            obs, extra = self.modes[0].observe(snapshot)
        else:
            obs = [None] * len(self.specs)
            extra = [None] * len(self.specs)
            for mode in self.modes:
                values, infos = mode.observe(snapshot)
                for i, value, info in zip(mode.robots, values, infos):
                    obs[i], extra[i] = value, info
        h, a = self.referee.score
        kickoff = bool(events) and any(e.kind is EventKind.KICKOFF for e in events)
        step, half, d = self._step, self.referee.half, self._info_defaults
        # Each side's base dict, written out: one dict each (the hot path of every step). Five
        # keys, so a truth agent's dict keeps CPython's smallest table (time = step / 30).
        rich = (
            {
                "time": snapshot.time,
                "score": {"home": h, "away": a},
                "events": tuple(events),
            }  # one score dict a step
            if self.info_mode == "rich"
            else {}
        )
        home = {
            **d,
            "step": step,
            "half": half,
            "kickoff": kickoff,
            "goals_for": h,
            "goals_against": a,
            **rich,
        }
        away = {
            **d,
            "step": step,
            "half": half,
            "kickoff": kickoff,
            "goals_for": a,
            "goals_against": h,
            **rich,
        }
        # One dict per agent.
        sides = (home, away)
        infos = {agent: sides[t] | entry for agent, t, entry in zip(self.possible_agents, self._teams, extra)}
        return dict(zip(self.possible_agents, obs)), infos

    # --- copies (robocup97.copying) ---------------------------------------------------------

    def _resim_base(self) -> RoboCup97Env:
        return self

    def _resim_step(self, log: ActionLog, step: int) -> None:
        self.step(log.actions(step))

    # --- beyond PettingZoo -----------------------------------------------------------------

    def snapshot(self) -> Snapshot:
        """A detached copy of the world now (what vision and observations read)."""
        referee, physics = self.referee, self.physics
        step = self._step
        return Snapshot.of_step(
            step,
            step * STEP_SECONDS,
            physics.ball.copy(),
            physics.robots.copy(),
            self.team,
            self.specs,
            referee.attacks,
            (step - self._half_starts[referee.half]) / self._half_steps,
            self.world,
        )

    def _after_reset(self, name: str) -> None:
        # As PettingZoo's order-enforcing wrapper says it: an AttributeError naming the getter.
        if self.physics is None:
            raise AttributeError(f"RoboCup97Env.{name} cannot be accessed before reset()")

    def state(self) -> np.ndarray:
        """Global state: ball (x, y, vx, vy) then each robot's (x, y, heading, vx, vy, omega)."""
        self._after_reset("state()")
        return np.concatenate([self.physics.ball, self.physics.robots.ravel()])

    def state_hash(self) -> str:
        """A digest of the exact physical state and score, for replay checks."""
        self._after_reset("state_hash()")
        digest = hashlib.blake2b(digest_size=16)
        digest.update(self.physics.ball.tobytes())
        digest.update(self.physics.robots.tobytes())
        digest.update(np.array([self._step, *self.referee.score], dtype=np.int64).tobytes())
        return digest.hexdigest()

    @property
    def events(self) -> list[Event]:
        """Every event of the match so far."""
        self._after_reset("events")
        return list(self.referee.events)

    @property
    def score(self) -> dict[str, int]:
        self._after_reset("score")
        return {"home": self.referee.score[0], "away": self.referee.score[1]}

    def robot_stats(self) -> dict[str, np.ndarray]:
        """Per-robot totals so far: ``distance`` driven (m), ball ``touches``, ``shots`` and
        ``frames_corrupted`` (camera frames the video link corrupted, 0 without vision)."""
        self._after_reset("robot_stats()")
        ref = self.referee
        corrupted = np.zeros(len(self.specs), dtype=np.int64)
        for mode in self.modes:
            for robot, count in mode.corrupted_frames().items():
                corrupted[robot] = count
        return {
            "distance": ref.distance.copy(),
            "touches": ref.touches.copy(),
            "shots": ref.shots.copy(),
            "frames_corrupted": corrupted,
        }

    def render(self) -> np.ndarray | None:
        if self.render_mode is None:
            return None
        from robocup97.render import compose_frame, show

        views = sorted((view for mode in self.modes for view in mode.views()), key=lambda view: view[0])
        frame = compose_frame(self.snapshot(), self.score, views, self.possible_agents)
        if self.render_mode == "rgb_array":
            return frame
        self._viewer = show(frame, self._viewer)
        return None

    def close(self) -> None:
        if self._viewer is not None:
            from robocup97.render import close_viewer

            close_viewer(self._viewer)
            self._viewer = None


def _check_seed(seed: Any) -> int | None:
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise ValueError(f"seed must be a whole number >= 0 or None, got {seed!r}")
    return int(seed)


def check_action(agent: str, spec: RobotSpec, action: Any) -> Any:
    """``action`` of robot ``agent`` (body ``spec``) in the form the env's fast path takes (an
    int primitive, or three floats), or an :class:`~robocup97.errors.ActionError`."""
    if spec.drive is Drive.PWS:
        return action if type(action) is int and 0 <= action < _N_PWS else _primitive(action, agent)
    return _holonomic(action, agent)


def _primitive(action: Any, agent: str) -> int:
    """A PWS primitive id from an int, numpy int or 0-d integer array; else a clear error."""
    if type(action) is np.int64 and 0 <= action < _N_PWS:  # what vector envs hand on, from int64 arrays
        return int(action)
    if isinstance(action, np.ndarray) and action.shape == () and np.issubdtype(action.dtype, np.integer):
        action = action.item()
    if isinstance(action, numbers.Integral) and not isinstance(action, bool) and 0 <= action < _N_PWS:
        return int(action)
    raise ActionError(agent, action, f"an int primitive id in [0, {_N_PWS}) (see robocup97.world.drive)")


def _holonomic(action: Any, agent: str) -> Sequence[float]:
    # The usual cases (three Python floats, or a float array), checked on Python floats:
    # NaN fails the comparisons too. Anything else takes the full check below.
    kind = type(action)
    if kind is np.ndarray and action.shape == (3,) and action.dtype.kind == "f":
        action = action.tolist()
        kind = list
    if (kind is tuple or kind is list) and len(action) == 3:
        a, b, c = action
        if (
            type(a) is float and type(b) is float and type(c) is float
            and -1.0 <= a <= 1.0 and -1.0 <= b <= 1.0 and -1.0 <= c <= 1.0
        ):  # fmt: skip
            return action
    expected = "3 finite floats in [-1, 1] (forward, leftward, turn)"
    try:
        value = np.asarray(action, dtype=np.float64)
        # True is not a speed (numpy reads it as 1.0).
        booleans = any(isinstance(x, bool | np.bool_) for x in np.asarray(action, dtype=object).ravel())
    except (TypeError, ValueError):
        raise ActionError(agent, action, expected) from None
    if booleans or value.shape != (3,) or not np.isfinite(value).all() or np.abs(value).max() > 1.0:
        raise ActionError(agent, action, expected)
    return value


def parallel_env(observation: str | None = None, **kwargs: Any) -> RoboCup97Env:
    if observation is not None:
        for side in ("home", "away"):
            if kwargs.get(side) is not None:
                raise ValueError(f"parallel_env: give observation= or a {side} Lineup, not both")
            kwargs[side] = Lineup.uniform(side, observation=observation)
    return RoboCup97Env(**kwargs)


# help(robocup97.parallel_env) shows the whole card, as help() of the class does.
parallel_env.__doc__ = (
    "Build a :class:`RoboCup97Env` (PettingZoo Parallel API) from its keyword arguments.\n\n"
    "``observation``: the mode of all ten robots (``truth``, the default, ``state``,\n"
    '``blobs`` or ``pixels``), e.g. ``parallel_env(observation="state")``; for a mode per\n'
    'robot pass line-ups: ``home=Lineup("me", robots, ("blobs",) + ("state",) * 4)``.\n\n'
    + inspect.cleandoc(RoboCup97Env.__doc__ or "")
)


def _labelled_action_space(spec: Any) -> spaces.Space:
    """The robot's action space, with ``labels`` naming each action (or each number)."""
    space = action_space(spec)
    space.labels = PWS_PRIMITIVE_NAMES if spec.drive is Drive.PWS else HOLONOMIC_LABELS
    return space


def env(**kwargs: Any):
    """The AEC (turn-by-turn) view of :func:`parallel_env`, with PettingZoo's order checks."""
    return wrappers.OrderEnforcingWrapper(parallel_to_aec(parallel_env(**kwargs)))


@njit(cache=True)
def _pws_commands(primitives, step, log, rows, table, commands):
    """The PWS robots' primitives (bytes) into row ``step`` of the action log, and each
    robot's wheel speeds from its primitive (one pass, not a list conversion and two fancy
    indexings)."""
    for k in range(rows.shape[0]):
        primitive = primitives[k]
        log[step, k] = primitive
        commands[rows[k], 0] = table[primitive, 0]
        commands[rows[k], 1] = table[primitive, 1]
