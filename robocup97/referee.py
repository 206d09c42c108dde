"""The referee: match clock, kick-offs, goals and own goals, the stuck-ball rule, events.

**How a goal is credited** (as football credits it): the goal counts for the team that
attacks the goal the ball went into, and is *scored* by the robot whose touch sent it
in. A defender's touch of a ball that was already going into its goal (:func:`heads_into`,
just before the touch) does not take the goal over: a keeper who gets a hand to a shot
that goes in concedes the shooter's goal, or its team-mate's own goal. So an *own goal*
is a goal whose scorer is a defender: its touch sent in a ball that was not already
going in. The last toucher is kept beside it (``Event.last_touch``,
``Event.last_touch_own_goal``), the convention this referee counted by before: it
credits a keeper's touch of a goal-bound shot as an own goal.

Pure match logic over the world: it reads the physics' numpy views and its last-touch
record, and re-places bodies through :class:`~robocup97.world.physics.Physics` at
kick-offs and restarts. Rules the 1997 sources leave open are settings of
:class:`MatchRules`, each documented as an assumption.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
from numba import njit

from robocup97.field import MATCH_SECONDS, NEUTRAL_SPOTS, STEP_SECONDS, WORLD, RobotSpec, Role, Side, World
from robocup97.world.physics import Physics, inside_field
from robocup97.world.snapshot import AWAY, HOME

TEAM_NAMES = ("home", "away")
#: A step's goals (home, away) when nobody scored.
_NO_GOALS = (0, 0)


class EventKind(StrEnum):
    KICKOFF = "kickoff"
    GOAL = "goal"
    HALF_TIME = "half_time"
    STUCK_RESTART = "stuck_restart"
    FULL_TIME = "full_time"


@dataclass(frozen=True)
class Event:
    """Something the referee saw. For a goal, ``team`` is the side credited with it and
    ``robot`` the scorer, as football credits it (module docstring; an opponent of
    ``team`` if ``own_goal``); ``last_touch`` is the agent that touched the ball last and
    ``last_touch_own_goal`` whether that robot defends the goal. For a kick-off, ``team``
    kicks off; for a restart, ``team`` is None."""

    step: int
    time: float
    kind: EventKind
    team: str | None = None
    robot: str | None = None
    own_goal: bool = False
    last_touch: str | None = None
    last_touch_own_goal: bool = False


@dataclass(frozen=True)
class MatchRules:
    """How a match is run. Values not in the 1997 sources are marked L."""

    #: Playing time (H: ten minutes).
    match_seconds: float = MATCH_SECONDS
    #: Number of halves (L). Sides swap at each half-time when ``swap_sides`` is set.
    halves: int = 2
    swap_sides: bool = True
    #: The goal the home team defends in the first half.
    home_defends: Side = Side.BLUE
    #: Stuck-ball rule (L; 1997 referees restarted a pinned ball by hand): if the ball
    #: stays within ``stuck_radius`` metres of one point for ``stuck_seconds``, it is
    #: dropped on the nearest neutral spot (``stuck_spots``) and robots within
    #: ``stuck_clearance`` of the spot are moved back to that distance.
    stuck_seconds: float = 10.0
    stuck_radius: float = 0.25
    stuck_clearance: float = 0.6
    #: The neutral spots (:meth:`~robocup97.field.FieldSpec.neutral_spots`, L): ``"halfway"``,
    #: the centre spot and two points of the halfway line, or ``"quarter"``, the centre and
    #: the four quarter spots. A restart by hand should favour neither side, and a ball the
    #: attackers pinned in a corner, dropped on the quarter spot 2 m in front of that goal
    #: with only the robots near the spot moved back, is a free shot: with quarter spots, 43
    #: of 177 goals of Table 1 x 16 (root seed 2024) came within 10 s of a restart there
    #: (docs/fidelity.md, section 1c).
    stuck_spots: str = "halfway"
    #: A touch counts as a shot when the ball then heads into the mouth of the goal the
    #: toucher attacks at no less than this speed (m/s) (L).
    shot_speed: float = 0.5
    #: A ball at least this fast (m/s) that rolls far enough to cross a goal line between
    #: the posts is going in (:func:`heads_into`): a defender's touch of it then does not
    #: take the goal over from the shooter (L: the slowest ball that still reaches the
    #: line is a judgement call; 0.3 m/s rolls 0.6 m on the carpet).
    heading_speed: float = 0.3
    #: Random offset (m) of kick-off positions, so seeded replays differ (L).
    kickoff_jitter: float = 0.05
    #: The first goal ends the match (sudden death), as the training scenarios'
    #: episodes do (:mod:`robocup97.rl.scenarios`); off for a 1997 match.
    first_goal_ends: bool = False

    def __post_init__(self) -> None:
        checks = {
            "match_seconds": self.match_seconds > 0 and math.isfinite(self.match_seconds),
            "stuck_seconds": self.stuck_seconds > 0,
            "stuck_radius": self.stuck_radius > 0,
            "stuck_clearance": self.stuck_clearance >= 0,
            "shot_speed": self.shot_speed >= 0,
            "heading_speed": self.heading_speed >= 0,
            "kickoff_jitter": 0 <= self.kickoff_jitter <= 0.5,
        }
        for name, ok in checks.items():
            if not ok:
                raise ValueError(f"MatchRules.{name} is {getattr(self, name)!r}: out of range")
        if self.stuck_spots not in NEUTRAL_SPOTS:
            raise ValueError(
                f"MatchRules.stuck_spots must be one of {list(NEUTRAL_SPOTS)}, got {self.stuck_spots!r}"
            )
        if not isinstance(self.halves, int) or isinstance(self.halves, bool) or self.halves < 1:
            raise ValueError(f"MatchRules.halves must be a whole number >= 1, got {self.halves!r}")
        if self.match_steps < self.halves:
            raise ValueError(f"MatchRules: {self.match_seconds} s is too short for {self.halves} halves")
        if not isinstance(self.home_defends, Side):
            raise ValueError(f"MatchRules.home_defends must be a Side, got {self.home_defends!r}")

    @property
    def match_steps(self) -> int:
        return round(self.match_seconds / STEP_SECONDS)

    def half_starts(self) -> tuple[int, ...]:
        """First step of each half."""
        return tuple(self.match_steps * h // self.halves for h in range(self.halves))

    def attacks(self, half: int) -> tuple[Side, Side]:
        """The goals (home, away) attack in ``half`` (0-based)."""
        home_defends = self.home_defends
        if self.swap_sides and half % 2 == 1:
            home_defends = home_defends.other
        return (home_defends.other, home_defends)


def heads_into(
    x: float, y: float, vx: float, vy: float, goal_x: float, min_speed: float, world: World = WORLD
) -> bool:
    """Whether a ball at (x, y) rolling at (vx, vy) is going into the goal on the line
    x = ``goal_x``: on its way to where the goal counts (the whole ball past the line, so a
    ball already half over it still is), at least ``min_speed`` fast, crossing inside the
    mouth, and fast enough to roll that far on the carpet (a ball at speed v rolls
    v / rolling_decay metres before it stops)."""
    speed = math.hypot(vx, vy)
    scoring_x = goal_x + math.copysign(world.ball.radius, goal_x)
    if speed < min_speed or (scoring_x - x) * vx <= 0:
        return False
    path = abs(scoring_x - x) / abs(vx) * speed
    half_mouth = world.field.goal_width / 2
    return abs(y + vy * (scoring_x - x) / vx) < half_mouth and speed / world.ball.rolling_decay >= path


#: ``formation(kicking_team, attacks, specs, team, world, rng) -> poses (N, 3)``, or
#: ``(poses, ball)`` to place the ball too: ``ball`` is ``(x, y)`` or ``(x, y, vx, vy)``
#: (m, m/s); a formation that returns poses alone puts the ball on the centre spot.
KickoffFormation = Callable[
    [int, tuple[Side, Side], tuple[RobotSpec, ...], np.ndarray, World, np.random.Generator],
    np.ndarray | tuple[np.ndarray, Sequence[float]],
]


@dataclass(frozen=True)
class StandardKickoff:
    """Kick-off formation (H for small-size 1997, M for middle-size): every robot in its
    own half, only the kicker near the centre circle, the ball on the centre spot.

    Goalies stand on their goal line, turned along it with the side plate to the field;
    attackers take formation spots (ours, L), the kicking team's first attacker just
    behind the ball facing the goal it attacks. ``jitter`` (m; twice that in radians)
    is a seeded random offset of every pose.
    """

    jitter: float = 0.05

    def __call__(
        self,
        kicking_team: int,
        attacks: tuple[Side, Side],
        specs: tuple[RobotSpec, ...],
        team: np.ndarray,
        world: World,
        rng: np.random.Generator,
    ) -> np.ndarray:
        field, ball = world.field, world.ball
        poses = np.zeros((len(specs), 3))
        for t in (HOME, AWAY):
            attack_sign = attacks[t].sign
            own = -attack_sign  # the sign of x in the team's own half
            members = [i for i in range(len(specs)) if team[i] == t]
            goalies = [i for i in members if specs[i].role is Role.GOALIE]
            attackers = [i for i in members if specs[i].role is not Role.GOALIE]
            for k, i in enumerate(goalies):
                y = (k - (len(goalies) - 1) / 2) * 0.5
                x = own * (field.half_length - specs[i].width / 2 - 0.1)
                # Left flank (heading + 90 degrees) faces the field: -90 deg at -x, +90 at +x.
                poses[i] = (x, y, own * math.pi / 2)
            if t == kicking_team:
                kicker = specs[attackers[0]].length / 2 + ball.radius + 0.05 if attackers else 0.0
                spots = [(kicker, 0.0), (1.0, 1.2), (1.0, -1.2), (2.2, 0.6), (2.2, -0.6)]
            else:
                ring = field.centre_circle_radius + 0.35
                spots = [(ring, 0.6), (ring, -0.6), (1.6, 1.4), (1.6, -1.4), (2.4, 0.0)]
            heading = 0.0 if attack_sign > 0 else math.pi
            for (dx, dy), i in zip(spots, attackers):
                poses[i] = (own * dx, own * dy, heading)
        noise = rng.uniform(-self.jitter, self.jitter, size=poses.shape)
        noise[:, 2] *= 2.0
        return poses + noise


class Referee:
    """Runs one match's rules over a :class:`Physics`; emits :class:`Event` s."""

    def __init__(
        self,
        rules: MatchRules,
        specs: tuple[RobotSpec, ...],
        team: np.ndarray,
        agents: tuple[str, ...],
        world: World = WORLD,
        formation: KickoffFormation | None = None,
    ) -> None:
        self.rules, self.specs, self.team, self.agents, self.world = rules, specs, team, agents, world
        self.formation = formation or StandardKickoff(rules.kickoff_jitter)
        self._half_times = frozenset(rules.half_starts()[1:])
        self._stuck_steps = max(1, round(rules.stuck_seconds / STEP_SECONDS))
        # Read at every step: worked out once (match_steps is a property of the rules).
        self._match_steps, self._stuck_radius = rules.match_steps, rules.stuck_radius
        self._margin = np.array([s.radius for s in specs])
        self._prev_xy = np.zeros((len(specs), 2))
        # The ball (x, y, vx, vy) after the last step, and before the step of the last touch.
        self._ball_last = np.zeros(4)
        self._ball_before = np.zeros(4)
        # A goal: the whole ball past the goal line, between the posts.
        self._goal_line = world.field.half_length + world.ball.radius
        self._half_mouth = world.field.goal_width / 2
        self.reset_counters()

    def reset_counters(self) -> None:
        self.score = [0, 0]
        #: The match is over before full time (a goal under ``rules.first_goal_ends``).
        self.ended = False
        self.half = 0
        #: The goals (home, away) attack now: changes only at half-time.
        self.attacks: tuple[Side, Side] = self.rules.attacks(0)
        self.events: list[Event] = []
        self.distance = np.zeros(len(self.specs))
        self.touches = np.zeros(len(self.specs), dtype=np.int64)
        self.shots = np.zeros(len(self.specs), dtype=np.int64)
        #: The robot a goal would be credited to now (module docstring), or -1.
        self.scorer = -1

    def start(self, physics: Physics, rng: np.random.Generator) -> list[Event]:
        """Start the match: clear counters and kick off (home team)."""
        self.reset_counters()
        self._rng = rng
        return [self._kickoff(physics, 0, HOME)]

    def _event(self, step: int, kind: EventKind, **kw: object) -> Event:
        event = Event(step, step * STEP_SECONDS, kind, **kw)
        self.events.append(event)
        return event

    def _kickoff(self, physics: Physics, step: int, kicking_team: int) -> Event:
        placed = self.formation(kicking_team, self.attacks, self.specs, self.team, self.world, self._rng)
        poses, ball = placed if isinstance(placed, tuple) else (placed, (0.0, 0.0))
        for i, (x, y, h) in enumerate(poses):
            physics.place_robot(i, float(x), float(y), float(h))
        physics.place_ball(*(float(v) for v in ball))
        physics.last_touch = self.scorer = -1
        self._placed(physics)
        self._anchor, self._anchor_step = (float(ball[0]), float(ball[1])), step
        return self._event(step, EventKind.KICKOFF, team=TEAM_NAMES[kicking_team])

    def judge(self, step: int, physics: Physics) -> tuple[list[Event], tuple[int, int]]:
        """Apply the rules after physics step ``step`` (1-based: steps played so far).

        Returns the step's events and the goals credited this step to (home, away).
        """
        events: list[Event] = []
        goals = _NO_GOALS
        if _drive_on(
            physics.robots,
            self._prev_xy,
            self.distance,
            physics.touches,
            physics.ball,
            self._ball_last,
            self._ball_before,
        ):
            self._count_touches(physics)
        bx, by = physics.ball[0].item(), physics.ball[1].item()
        if abs(bx) > self._goal_line and abs(by) < self._half_mouth:
            credited = [0, 0]
            events += self._goal(step, physics, Side.BLUE if bx < 0 else Side.YELLOW, credited)
            goals = (credited[0], credited[1])
        elif math.hypot(bx - self._anchor[0], by - self._anchor[1]) > self._stuck_radius:
            self._anchor, self._anchor_step = (bx, by), step
        elif step - self._anchor_step >= self._stuck_steps:
            events.append(self._restart(step, physics))
        if step in self._half_times and not self.ended:
            self.half += 1
            self.attacks = self.rules.attacks(self.half)
            events.append(self._event(step, EventKind.HALF_TIME))
            # The side that did not kick off the first half kicks off the next (L).
            events.append(self._kickoff(physics, step, self.half % 2))
        if step >= self._match_steps and not self.ended:
            events.append(self._event(step, EventKind.FULL_TIME))
        return events, goals

    def _placed(self, physics: Physics) -> None:
        """Bodies were re-placed: the next step starts from here."""
        self._prev_xy[:] = physics.robots[:, :2]
        self._ball_last[:] = physics.ball[:4]

    def _count_touches(self, physics: Physics) -> None:
        touched = np.flatnonzero(physics.touches)
        self.touches[touched] += physics.touches[touched]
        self._take_over(physics.last_touch)
        vx, vy = physics.ball[2], physics.ball[3]
        if math.hypot(vx, vy) < self.rules.shot_speed:
            return
        field = self.world.field
        for i in touched:
            goal_x = self.attacks[int(self.team[i])].sign * field.half_length
            dx = goal_x - physics.ball[0]
            if dx * vx <= 0:  # moving away from the goal it attacks
                continue
            y_at_line = physics.ball[1] + vy * dx / vx
            if abs(y_at_line) < field.goal_width / 2:
                self.shots[i] += 1

    def _take_over(self, toucher: int) -> None:
        """``toucher`` touched the ball last this step: it becomes the scorer unless the
        ball was already going into the goal it defends. Whoever sent it in keeps it, an
        opponent (the toucher concedes a goal) or a team-mate (the team-mate's own goal)."""
        scorer = self.scorer
        if scorer >= 0 and scorer != toucher:
            goal_x = -self.attacks[int(self.team[toucher])].sign * self.world.field.half_length
            x, y, vx, vy = self._ball_before.tolist()
            if heads_into(x, y, vx, vy, goal_x, self.rules.heading_speed, self.world):
                return
        self.scorer = toucher

    def _goal(self, step: int, physics: Physics, goal: Side, goals: list[int]) -> list[Event]:
        # The team that attacks this goal is credited, whoever scored it.
        credited = HOME if self.attacks[HOME] is goal else AWAY
        toucher, scorer = physics.last_touch, self.scorer
        goals[credited] += 1
        self.score[credited] += 1
        event = self._event(
            step,
            EventKind.GOAL,
            team=TEAM_NAMES[credited],
            robot=self.agents[scorer] if scorer >= 0 else None,
            own_goal=scorer >= 0 and int(self.team[scorer]) != credited,
            last_touch=self.agents[toucher] if toucher >= 0 else None,
            last_touch_own_goal=toucher >= 0 and int(self.team[toucher]) != credited,
        )
        if self.rules.first_goal_ends:
            self.ended = True
            return [event, self._event(step, EventKind.FULL_TIME)]
        return [event, self._kickoff(physics, step, 1 - credited)]  # the conceding side kicks off

    def _restart(self, step: int, physics: Physics) -> Event:
        spots = np.array(self.world.field.neutral_spots(self.rules.stuck_spots))
        bx, by = physics.ball[0], physics.ball[1]
        sx, sy = spots[np.argmin(np.hypot(spots[:, 0] - bx, spots[:, 1] - by))]
        physics.place_ball(float(sx), float(sy))
        clearance = self.rules.stuck_clearance
        for i, (x, y, h) in enumerate(physics.robots[:, :3]):
            dx, dy = x - sx, y - sy
            d = math.hypot(dx, dy)
            if d >= clearance:
                continue
            if d < 1e-9:
                dx, dy, d = 1.0, 0.0, 1.0
            nx, ny = sx + dx / d * clearance, sy + dy / d * clearance
            if not inside_field(self.world.field, np.array([nx]), np.array([ny]), self._margin[i : i + 1])[0]:
                nx, ny = sx - dx / d * clearance, sy - dy / d * clearance
            physics.place_robot(i, nx, ny, float(h))
        self._placed(physics)
        self._anchor, self._anchor_step = (float(sx), float(sy)), step
        return self._event(step, EventKind.STUCK_RESTART)


@njit(cache=True)
def _drive_on(robots, prev_xy, distance, touches, ball, ball_last, ball_before):
    """Add each robot's path this step to ``distance`` and remember where it is, and the
    ball (``ball_last``; into ``ball_before`` the ball before a step with a touch); whether any
    robot touched the ball (one compiled pass instead of a few numpy calls a step)."""
    for i in range(robots.shape[0]):
        dx, dy = robots[i, 0] - prev_xy[i, 0], robots[i, 1] - prev_xy[i, 1]
        distance[i] += math.sqrt(dx * dx + dy * dy)
        prev_xy[i, 0], prev_xy[i, 1] = robots[i, 0], robots[i, 1]
    touched = 0
    for i in range(touches.shape[0]):
        touched += touches[i]
    for k in range(4):
        if touched > 0:
            ball_before[k] = ball_last[k]
        ball_last[k] = ball[k]
    return touched > 0
