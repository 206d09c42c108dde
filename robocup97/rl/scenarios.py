"""Training scenarios, after Google Research Football's academy and the paper's easy missions.

A :class:`Scenario` says which robots take part (the learner's, a team's, the rest
benched off the field), how an episode starts, how long it may last and whether the
first goal ends it. :func:`scenario_env` builds it as a PettingZoo
:class:`~robocup97.rl.driven.DrivenEnv` whose agents are the learner's robots, and
:func:`scenario_gym` as a Gymnasium env when the learner drives one robot.

========================  =========================================================  ==========
name                      what is on the field                                       episode
========================  =========================================================  ==========
``shoot``                 one attacker (``home_1``) and the ball; an empty goal       15 s, goal
``shoot_keeper``          the same against a team's goalie (``away_0``)               15 s, goal
``small_sided``           3 v 3: the learner's goalie and two attackers against a     90 s, goal
                          team's (``away_0..2``); kick-off
``full_match``            5 v 5 against a team, two halves, goals and kick-offs       600 s
========================  =========================================================  ==========

The shooting starts are drawn as the paper's *Learning from Easy Missions* draws them
(:mod:`robocup97.learning.lem`): the robot and the ball placed uniformly on the field
until the robot's camera sees the ball and sees its target goal *large* (S1), *medium*
(S2) or *small* (S3); the start set is drawn uniformly from ``start_sets`` each episode
(``(S1,)`` alone is the easiest mission). Rewards are the env's zero-sum goal rewards:
+1 for a goal, -1 for an own goal; :mod:`robocup97.rl.shaping` adds optional shaping.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from robocup97.field import ATTACKER, GOALIE, RobotSpec, Side, World
from robocup97.learning.lem import S1, S2, S3, SET_NAMES
from robocup97.lineup import TEAM_SIZE, Lineup
from robocup97.referee import KickoffFormation, MatchRules, StandardKickoff
from robocup97.rl.driven import DrivenEnv

HOME = tuple(f"home_{k}" for k in range(TEAM_SIZE))
AWAY = tuple(f"away_{k}" for k in range(TEAM_SIZE))
#: Robots (or ball) placed closer than this (m) to another robot's edge are drawn again (L).
START_CLEARANCE = 0.15


@dataclass(frozen=True)
class LemStart:
    """Kick-off formation: robot ``robot`` (a world index) and the ball as one of LEM's starts.

    Every other robot takes its :class:`~robocup97.referee.StandardKickoff` pose; the
    shooter and the ball are drawn by the Q-learning trainer's own start function
    (:func:`robocup97.learning.trainer.start_episode`, rejection sampling over uniform
    placements) in a start set drawn uniformly from ``sets``, drawn again while they are
    within :data:`START_CLEARANCE` of a robot in ``keep_clear`` (world indices). The
    trainer's field is attacked toward +x; a shooter whose team attacks -x gets the
    start turned by pi.
    """

    robot: int
    sets: tuple[int, ...] = (S1, S2, S3)
    keep_clear: tuple[int, ...] = ()
    jitter: float = 0.05

    def __post_init__(self) -> None:
        if not self.sets or any(code not in (S1, S2, S3) for code in self.sets):
            raise ValueError(f"start sets must be among S1, S2, S3 ({S1}, {S2}, {S3}), got {self.sets!r}")

    def __call__(
        self,
        kicking_team: int,
        attacks: tuple[Side, Side],
        specs: tuple[RobotSpec, ...],
        team: np.ndarray,
        world: World,
        rng: np.random.Generator,
    ) -> tuple[np.ndarray, tuple[float, float]]:
        from robocup97.learning.trainer import start_episode

        poses = StandardKickoff(self.jitter)(kicking_team, attacks, specs, team, world, rng)
        params = _train_params(specs[self.robot], world)
        code = self.sets[int(rng.integers(len(self.sets)))]
        robot, ball, memory = np.zeros(6), np.zeros(4), np.zeros(2, dtype=np.int64)
        reach = specs[self.robot].radius
        for _ in range(10_000):
            start_episode(robot, ball, memory, code, params, rng)
            clear = all(
                math.hypot(robot[0] - poses[j, 0], robot[1] - poses[j, 1])
                > reach + specs[j].radius + START_CLEARANCE
                and math.hypot(ball[0] - poses[j, 0], ball[1] - poses[j, 1])
                > world.ball.radius + specs[j].radius + START_CLEARANCE
                for j in self.keep_clear
            )
            if clear:
                break
        else:  # pragma: no cover - the field has room: only a broken keep_clear gets here
            raise RuntimeError(
                f"no {SET_NAMES[code]} start clear of robots {self.keep_clear} in 10,000 draws"
            )
        sign = attacks[int(team[self.robot])].sign
        heading = robot[2] if sign > 0 else robot[2] + math.pi
        poses[self.robot] = (sign * robot[0], sign * robot[1], (heading + math.pi) % (2 * math.pi) - math.pi)
        return poses, (float(sign * ball[0]), float(sign * ball[1]))


_PARAMS: dict[tuple[RobotSpec, World], Any] = {}


def _train_params(spec: RobotSpec, world: World) -> Any:
    """The training world's numbers for ``spec`` (built once: it measures a pymunk probe)."""
    from robocup97.learning.trainworld import train_params

    key = (spec, world)
    if key not in _PARAMS:
        _PARAMS[key] = train_params(spec, world)
    return _PARAMS[key]


@dataclass(frozen=True)
class Scenario:
    """One training scenario (see the module docstring's table).

    ``learners`` are the agents the learner drives; ``opponent`` (a team reference)
    drives the away side's robots in ``opponent_robots`` (None: no opponent);
    everybody else is benched. ``start``: ``"lem"`` (the first learner robot and the
    ball drawn from LEM's start sets) or ``"kickoff"`` (the standard formation).
    """

    name: str
    description: str
    learners: tuple[str, ...]
    opponent: str | None = None
    opponent_robots: tuple[str, ...] = ()
    start: str = "kickoff"
    seconds: float = 600.0
    halves: int = 1
    first_goal_ends: bool = True
    #: The referee's stuck-ball rule applies (off where the learner alone moves the ball).
    stuck_restarts: bool = True
    lineup: Lineup = field(default_factory=lambda: Lineup("learner", (GOALIE,) + (ATTACKER,) * 4))

    def bench(self) -> tuple[str, ...]:
        return tuple(a for a in HOME + AWAY if a not in self.learners and a not in self.opponent_robots)


SCENARIOS: dict[str, Scenario] = {
    s.name: s
    for s in (
        Scenario(
            "shoot",
            "One attacker, the ball and an empty goal; LEM's S1/S2/S3 starts; 15 s or the first goal.",
            learners=("home_1",),
            start="lem",
            seconds=15.0,
            stuck_restarts=False,
        ),
        Scenario(
            "shoot_keeper",
            "One attacker and the ball against a team's goalie; LEM's starts; 15 s or the first goal.",
            learners=("home_1",),
            opponent="trackies",
            opponent_robots=("away_0",),
            start="lem",
            seconds=15.0,
            stuck_restarts=False,
        ),
        Scenario(
            "small_sided",
            "3 v 3 (a goalie and two attackers a side) against a team, from a kick-off; 90 s or a goal.",
            learners=("home_0", "home_1", "home_2"),
            opponent="spirit_of_bolivia",
            opponent_robots=("away_0", "away_1", "away_2"),
            seconds=90.0,
        ),
        Scenario(
            "full_match",
            "The 1997 match: 5 v 5 against a team, two ten-minute halves, goals and kick-offs.",
            learners=HOME,
            opponent="usc_dreamteam",
            opponent_robots=AWAY,
            seconds=600.0,
            halves=2,
            first_goal_ends=False,
        ),
    )
}


def scenario(name: str) -> Scenario:
    """The scenario called ``name``; a clear error lists them."""
    try:
        return SCENARIOS[name]
    except KeyError:
        raise ValueError(f"unknown scenario {name!r}; expected one of {', '.join(SCENARIOS)}") from None


def _parts(
    name: str,
    observation: str,
    opponent: str | Any | None,
    start_sets: Sequence[int] | None,
    seconds: float | None,
    first_goal_ends: bool | None,
) -> dict[str, Any]:
    """DrivenEnv keyword arguments of a scenario with the caller's overrides."""
    sc = scenario(name)
    if seconds is not None or first_goal_ends is not None:
        sc = replace(
            sc,
            seconds=sc.seconds if seconds is None else seconds,
            first_goal_ends=sc.first_goal_ends if first_goal_ends is None else first_goal_ends,
        )
    # No stuck-ball restarts: the rule's wait is longer than the episode.
    stuck = MatchRules.stuck_seconds if sc.stuck_restarts else sc.seconds + 1.0
    rules = MatchRules(
        match_seconds=sc.seconds, halves=sc.halves, first_goal_ends=sc.first_goal_ends, stuck_seconds=stuck
    )
    home = Lineup(sc.lineup.name, sc.lineup.robots, ("truth",) * TEAM_SIZE)  # benched robots: cheapest
    everyone = HOME + AWAY
    kickoff: KickoffFormation | None = None
    if sc.start == "lem":
        robot = everyone.index(sc.learners[0])
        keep = tuple(everyone.index(a) for a in sc.opponent_robots + sc.learners[1:])
        kickoff = LemStart(robot, tuple(start_sets or (S1, S2, S3)), keep, rules.kickoff_jitter)
    elif start_sets is not None:
        raise ValueError(f"scenario {name!r} starts from a kick-off: start_sets applies to LEM starts only")
    opponent = sc.opponent if opponent is None else opponent
    away: Any = opponent if sc.opponent_robots else Lineup("nobody")
    return {
        "home": home,
        "away": away,
        "learners": sc.learners,
        "bench": sc.bench(),
        "observation": observation,
        "rules": rules,
        "kickoff": kickoff,
    }


def scenario_env(
    name: str,
    *,
    observation: str = "truth",
    opponent: str | Any | None = None,
    start_sets: Sequence[int] | None = None,
    seconds: float | None = None,
    first_goal_ends: bool | None = None,
    **kwargs: Any,
) -> DrivenEnv:
    """The scenario ``name`` as a PettingZoo ParallelEnv of the learner's robots.

    ``observation``: the learner robots' observation mode (``truth``, ``state``,
    ``blobs``, ``pixels``); ``opponent``: a team reference or :class:`~robocup97.teams.Team`
    instead of the scenario's; ``start_sets``: LEM start sets for the shooting scenarios
    (e.g. ``(S1,)``); ``seconds``, ``first_goal_ends``: override the episode's end. Other
    keywords go to :class:`~robocup97.rl.driven.DrivenEnv` (``noise``, ``render_mode``,
    ``info_mode``, ``on_fault``, ...).
    """
    return DrivenEnv(**_parts(name, observation, opponent, start_sets, seconds, first_goal_ends), **kwargs)


def scenario_gym(
    name: str,
    *,
    observation: str = "truth",
    opponent: str | Any | None = None,
    start_sets: Sequence[int] | None = None,
    seconds: float | None = None,
    first_goal_ends: bool | None = None,
    **kwargs: Any,
) -> Any:
    """The single-learner scenario ``name`` as a Gymnasium env (see :func:`scenario_env`)."""
    from robocup97.rl.single import SingleRobotEnv

    parts = _parts(name, observation, opponent, start_sets, seconds, first_goal_ends)
    if len(parts["learners"]) != 1:
        raise ValueError(
            f"scenario {name!r} has {len(parts['learners'])} learner robots; a Gymnasium env drives one "
            "(use scenario_env for the PettingZoo env)"
        )
    return SingleRobotEnv(**parts, **kwargs)
