"""Scripted-team building blocks: what a robot sees (a :class:`View`) and simple skills on it.

Every shipped scripted team reads the world only through its robots' cameras: an
*eyes* object turns one robot's observation (``blobs`` mode, or ``truth`` while
developing) into a :class:`View` of sightings in the robot's own frame (metres,
``x`` forward, ``y`` to the left). Skills then map a view to drive intents
(forward, leftward, turn, each in [-1, 1]) and :func:`pws_primitive` /
:func:`holonomic` turn intents into the env's actions.

Everything here is written for speed in plain Python floats: a team's ``act`` runs
18,000 times a match for five robots, and numpy's per-call overhead on 2-vectors
costs more than the arithmetic.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from robocup97.field import STEP_SECONDS, WORLD, Drive, RobotSpec, Role
from robocup97.teams import Team
from robocup97.world.drive import PWS_PRIMITIVES

_FIELD = WORLD.field
HALF_LENGTH = _FIELD.half_length
HALF_GOAL = _FIELD.goal_width / 2.0
TAU = 2.0 * math.pi

#: A point in the robot frame (forward m, leftward m), or None when not seen.
Point = tuple[float, float]


@dataclass(slots=True)
class GoalSighting:
    """A goal seen by a robot: its mouth's centre and both posts, robot frame.

    ``north``/``south`` are the posts at ``+y``/``-y`` of the attacking frame (the
    frame in which the goal the team attacks lies at ``+x``); None when the camera
    does not see both (the goal cut by the image edge).
    """

    centre: Point
    north: Point | None
    south: Point | None

    @property
    def complete(self) -> bool:
        return self.north is not None and self.south is not None


@dataclass(slots=True)
class View:
    """One robot's sightings this step (robot frame); ``None`` means not in view."""

    ball: Point | None = None
    goal: GoalSighting | None = None
    own_goal: GoalSighting | None = None
    #: The largest black region: a robot of either team (all 1997 robots were black).
    robot: Point | None = None


class Eyes:
    """Turns a team's five observations into five :class:`View` s."""

    def see_all(self, observations: Sequence[Any]) -> list[View]:
        raise NotImplementedError


def bearing(p: Point) -> float:
    """Angle of a robot-frame point, counter-clockwise from straight ahead (rad)."""
    return math.atan2(p[1], p[0])


def distance(p: Point) -> float:
    return math.hypot(p[0], p[1])


def wrap(angle: float) -> float:
    """An angle in [-pi, pi)."""
    return (angle + math.pi) % TAU - math.pi


def check_setting(owner: str, name: str, value: float, lo: float, hi: float) -> float:
    """A strength setting within [lo, hi], or a ValueError naming the team and the setting."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not lo <= value <= hi:
        raise ValueError(f"{owner}: {name} must be a number in [{lo}, {hi}], got {value!r}")
    return float(value)


def clip(v: float, lo: float = -1.0, hi: float = 1.0) -> float:
    return lo if v < lo else hi if v > hi else v


# --- where am I: a pose from the two posts of a goal --------------------------------------


def pose_from_goal(goal: GoalSighting, target: bool) -> tuple[float, float, float]:
    """The robot's (x, y, heading) in the attacking frame, from the posts of one goal.

    Two landmarks fix a pose in the plane: the heading is the angle between the
    posts' world direction (+y) and the direction they appear in; the position
    follows from one post. ``target`` says which goal it is (the one attacked, at
    ``+x``, or the team's own, at ``-x``).
    """
    gx = HALF_LENGTH if target else -HALF_LENGTH
    (nx, ny), (sx, sy) = goal.north, goal.south
    heading = wrap(math.pi / 2.0 - math.atan2(ny - sy, nx - sx))
    c, s = math.cos(heading), math.sin(heading)
    # world north post = robot + R(heading) @ north
    x = gx - (c * nx - s * ny)
    y = HALF_GOAL - (s * nx + c * ny)
    return x, y, heading


def to_world(pose: tuple[float, float, float], p: Point) -> tuple[float, float]:
    """A robot-frame point in the attacking frame, given the robot's pose there."""
    x, y, h = pose
    c, s = math.cos(h), math.sin(h)
    return x + c * p[0] - s * p[1], y + s * p[0] + c * p[1]


def to_robot(pose: tuple[float, float, float], w: tuple[float, float]) -> Point:
    """An attacking-frame point in the robot frame."""
    x, y, h = pose
    c, s = math.cos(h), math.sin(h)
    dx, dy = w[0] - x, w[1] - y
    return c * dx + s * dy, -s * dx + c * dy


# --- from intents to actions ---------------------------------------------------------------

#: (left, right) motor commands of each primitive id, as Python floats (fast to index).
_MOTORS: list[list[float]] = PWS_PRIMITIVES.tolist()
#: Primitive id of each (left, right) motor pair, each in {-1, 0, 1}.
_PRIMITIVE = {(int(left), int(right)): i for i, (left, right) in enumerate(PWS_PRIMITIVES.tolist())}


def _motor(v: float) -> int:
    return 1 if v > 0.5 else -1 if v < -0.5 else 0


def pws_primitive(forward: float, turn: float) -> int:
    """The PWS primitive nearest to a (forward, turn) intent, each in [-1, 1].

    Tank steering: the left track runs at ``forward - turn``, the right at
    ``forward + turn``, each rounded to back/stop/forward. So (1, 0) is both forward,
    (0, 1) spins left on the spot and (1, 0.5) arcs left on the right track alone.
    """
    return _PRIMITIVE[(_motor(forward - turn), _motor(forward + turn))]


def holonomic(forward: float, leftward: float, turn: float) -> tuple[float, float, float]:
    """A holonomic action, each component clipped to [-1, 1]."""
    return (clip(forward), clip(leftward), clip(turn))


# --- skills (intents) ----------------------------------------------------------------------


def steer_pws(target: Point, aim_cone: float, turn_gain: float = 2.0) -> tuple[float, float]:
    """(forward, turn) that drives a PWS robot at ``target``: spin until it lies within
    ``aim_cone`` (rad) of straight ahead, then drive at it correcting the heading."""
    b = bearing(target)
    turn = clip(turn_gain * b)
    if abs(b) > aim_cone:
        return 0.0, 1.0 if b > 0 else -1.0
    return 1.0, turn


def behind_ball(ball: Point, goal: Point, offset: float) -> Point:
    """The point ``offset`` m behind the ball on the line from the goal through the ball:
    standing there, a robot that drives at the ball pushes it at the goal."""
    dx, dy = goal[0] - ball[0], goal[1] - ball[1]
    d = math.hypot(dx, dy) or 1.0
    return ball[0] - dx / d * offset, ball[1] - dy / d * offset


def lined_up(ball: Point, goal: Point, tolerance: float) -> bool:
    """True when the robot, the ball and the goal lie on one line within ``tolerance`` (rad)."""
    return abs(wrap(bearing((goal[0] - ball[0], goal[1] - ball[1])) - bearing(ball))) < tolerance


def attack_point(view: View, offset: float, tolerance: float) -> Point | None:
    """Where an attacker should drive: through the ball at the goal when lined up,
    else to the point behind the ball; at the ball itself when the goal is not in view."""
    ball = view.ball
    if ball is None:
        return None
    if view.goal is None:
        return ball
    goal = view.goal.centre
    if lined_up(ball, goal, tolerance) or distance(ball) < offset * 0.5:
        return ball
    return behind_ball(ball, goal, offset)


#: Weight of a new goal fix against the dead-reckoned pose (L: ours).
FIX_WEIGHT = 0.3


def _on_the_field(pose: tuple[float, float, float]) -> bool:
    """Whether a pose lies where a robot can be: on the field or in a goal box."""
    x, y, _ = pose
    return abs(x) <= HALF_LENGTH + _FIELD.goal_depth and abs(y) <= _FIELD.half_width


class Odometry:
    """A robot's pose estimate in its attacking frame: dead reckoning from its own
    commands, reset to a goal fix whenever the posts of a goal are in view.

    ``pose`` is None until the first fix of a match and after every kick-off (the
    referee re-places robots, so the old estimate is void).
    """

    __slots__ = ("dt", "is_pws", "max_speed", "max_turn", "pose", "track")

    def __init__(self, spec: RobotSpec) -> None:
        self.is_pws = spec.drive is Drive.PWS
        self.max_speed, self.track, self.max_turn = spec.max_speed, spec.track, spec.max_turn_rate
        self.dt = STEP_SECONDS
        self.pose: tuple[float, float, float] | None = None

    def kickoff(self) -> None:
        self.pose = None

    def fix(self, view: View) -> None:
        """Take a fix from the nearer goal in view (its posts are the sharper landmark).

        A fix from a pixel-quantised goal is rough, so it is blended into the dead-reckoned
        estimate (weight ``FIX_WEIGHT``) rather than replacing it; the first fix after a
        kick-off is taken whole.
        """
        goal = view.goal if view.goal is not None and view.goal.complete else None
        own = view.own_goal if view.own_goal is not None and view.own_goal.complete else None
        if goal is not None and (own is None or distance(goal.centre) <= distance(own.centre)):
            fix = pose_from_goal(goal, target=True)
        elif own is not None:
            fix = pose_from_goal(own, target=False)
        else:
            return
        if not _on_the_field(fix):  # posts paired wrongly or a clipped goal: no fix
            return
        if self.pose is None:
            self.pose = fix
            return
        x, y, h = self.pose
        w = FIX_WEIGHT
        self.pose = (x + w * (fix[0] - x), y + w * (fix[1] - y), wrap(h + w * wrap(fix[2] - h)))

    def advance(self, action: object) -> None:
        """Dead-reckon one step of the action just sent."""
        if self.pose is None:
            return
        x, y, h = self.pose
        if self.is_pws:
            left, right = _MOTORS[int(action)]  # type: ignore[call-overload]
            v = 0.5 * (left + right) * self.max_speed
            lateral = 0.0
            w = (right - left) * self.max_speed / self.track
        else:
            f, lateral, turn = action  # type: ignore[misc]
            norm = max(1.0, math.hypot(f, lateral))
            v, lateral = f / norm * self.max_speed, lateral / norm * self.max_speed
            w = turn * self.max_turn
        c, s = math.cos(h), math.sin(h)
        dt = self.dt
        self.pose = (x + (c * v - s * lateral) * dt, y + (s * v + c * lateral) * dt, wrap(h + w * dt))


def kickoff_in(info: dict) -> bool:
    """True if this step's events include a kick-off (robots were re-placed)."""
    return any(getattr(e, "kind", None) == "kickoff" for e in info.get("events", ()))


class SearchMemory:
    """Which way the ball went out of view, so a search turns that way first (the
    paper's ball-lost-into-left/right states do the same for the learned attackers)."""

    __slots__ = ("side",)

    def __init__(self) -> None:
        self.side = 1.0

    def update(self, ball: Point | None) -> None:
        if ball is not None:
            self.side = 1.0 if ball[1] >= 0 else -1.0


# --- eyes: observations -> views -----------------------------------------------------------


@dataclass(frozen=True)
class CameraModel:
    """What a camera can see, for eyes that build a view from privileged ``truth``:
    a field of view (rad) around the heading and a range (m). Used only while a team
    is developed on ``truth``; shipped scripted teams see through ``blobs``."""

    field_of_view: float = math.radians(100.0)
    max_range: float = 6.0


#: The wide-lens forward camera (L: FACTS.md says about 90-120 degrees).
WIDE_LENS = CameraModel()
#: The omnidirectional mirror camera of the Trackies goalie.
OMNIDIRECTIONAL = CameraModel(field_of_view=TAU, max_range=5.0)


class TruthEyes(Eyes):
    """Views from the ``truth`` observation (see :data:`robocup97.observations.TRUTH_LAYOUT`),
    masked to what each robot's ``camera`` could see. For development and tests only."""

    def __init__(self, cameras: Sequence[CameraModel]) -> None:
        self.cameras = tuple(cameras)

    def see_all(self, observations: Sequence[Any]) -> list[View]:
        out = []
        for camera, observation in zip(self.cameras, observations, strict=True):
            self.half_fov, self.max_range = camera.field_of_view / 2.0, camera.max_range
            out.append(self.see(observation))
        return out

    def _visible(self, p: Point) -> bool:
        return distance(p) <= self.max_range and abs(bearing(p)) <= self.half_fov

    def _goal(self, pose: tuple[float, float, float], gx: float, north_y: float) -> GoalSighting | None:
        centre = to_robot(pose, (gx, 0.0))
        if not self._visible(centre):
            return None
        return GoalSighting(centre, to_robot(pose, (gx, north_y)), to_robot(pose, (gx, -north_y)))

    def see(self, observation: object) -> View:
        o = observation.tolist()  # type: ignore[attr-defined]
        pose = (o[0], o[1], math.atan2(o[3], o[2]))
        view = View()
        ball = to_robot(pose, (o[7], o[8]))
        view.ball = ball if self._visible(ball) else None
        view.goal = self._goal(pose, HALF_LENGTH, HALF_GOAL)
        view.own_goal = self._goal(pose, -HALF_LENGTH, HALF_GOAL)
        view.robot = self._nearest(pose, o, 11, 9)
        return view

    def _nearest(self, pose: tuple[float, float, float], o: list[float], start: int, n: int) -> Point | None:
        best, best_d = None, math.inf
        for k in range(n):
            p = to_robot(pose, (o[start + 4 * k], o[start + 4 * k + 1]))
            d = distance(p)
            if d < best_d and self._visible(p):
                best, best_d = p, d
        return best


class Brain:
    """One robot's controller inside a scripted team.

    Subclasses implement :meth:`decide` (view -> action) and keep their per-match state
    in :meth:`reset`; :meth:`step` (called by :class:`BrainTeam`) handles what every
    brain shares: kick-offs, holding the last action between decisions, odometry.
    """

    #: Set by subclasses that keep a pose estimate.
    odometry: Odometry | None = None

    def __init__(self) -> None:
        self.last: object = None

    def reset(self, rng: object) -> None:
        """Forget the last match. ``rng`` is a ``numpy.random.Generator`` for this robot."""
        self.last = None
        if self.odometry is not None:
            self.odometry.kickoff()

    def on_kickoff(self) -> None:
        """The referee re-placed everybody: forget where things were."""
        if self.odometry is not None:
            self.odometry.kickoff()

    def decide(self, view: View, info: dict) -> object:
        raise NotImplementedError

    def step(self, view: View | None, info: dict) -> object:
        """This frame's action; ``view`` is None on frames the team does not think on."""
        if info.get("events") and kickoff_in(info):
            self.on_kickoff()
        if view is not None or self.last is None:
            view = view or View()
            if self.odometry is not None:
                self.odometry.fix(view)
            self.last = self.decide(view, info)
        if self.odometry is not None:
            self.odometry.advance(self.last)
        return self.last


class BrainTeam(Team):
    """A team of five :class:`Brain` s. ``think_every`` (a strength setting, >= 1): a
    robot decides on every ``think_every``-th frame and holds its action in between,
    like a slower on-board computer."""

    #: The observation mode every robot of the team uses (``"blobs"``; ``"truth"`` to develop).
    observation = "blobs"

    def __init__(self, think_every: int = 1) -> None:
        if not isinstance(think_every, int) or think_every < 1:
            raise ValueError(f"{type(self).__name__}: think_every must be an int >= 1, got {think_every!r}")
        self.think_every = think_every
        self.brains: list[Brain] = self.make_brains()
        self.eyes = eyes_for(self.observation, self.lineup().robots)
        self._frame = 0

    def make_brains(self) -> list[Brain]:
        raise NotImplementedError

    def reset(self, seed: int) -> None:
        self._frame = 0
        for brain, rng in zip(self.brains, np.random.default_rng(seed).spawn(len(self.brains)), strict=True):
            brain.reset(rng)

    def act(self, observations: Sequence[Any], infos: Sequence[Mapping[str, Any]]) -> list[Any]:
        think = self._frame % self.think_every == 0
        self._frame += 1
        views = self.eyes.see_all(observations) if think else (None,) * len(self.brains)
        return [b.step(v, i) for b, v, i in zip(self.brains, views, infos, strict=True)]


# --- shared robot skills -------------------------------------------------------------------


class Striker(Brain):
    """A PWS forward: drive behind the ball and push it at the goal when the goal is in
    view, else straight at the ball; with no ball in view, spin the way it was lost."""

    def __init__(self, aim_cone: float = 0.35, offset: float = 0.35, line_up: float = 0.35) -> None:
        super().__init__()
        self.aim_cone, self.offset, self.line_up = aim_cone, offset, line_up
        self.memory = SearchMemory()

    def reset(self, rng: object) -> None:
        super().reset(rng)
        self.memory = SearchMemory()

    def decide(self, view: View, info: dict) -> int:
        self.memory.update(view.ball)
        target = attack_point(view, self.offset, self.line_up)
        if target is None:
            return pws_primitive(0.0, self.memory.side)
        return pws_primitive(*steer_pws(target, self.aim_cone))


@dataclass(frozen=True)
class KeeperSettings:
    """A holonomic line keeper's settings (L: ours). Metres, seconds, fractions of top speed."""

    #: Distance of its line in front of the goal line.
    line_offset: float = 0.3
    #: Fraction of the ball's lateral position it follows (1 = all of it, within the mouth).
    follow: float = 0.6
    #: Predict where a ball coming at the goal faster than this (m/s) will cross the line.
    predict_speed: float = 0.3
    #: Clear a ball within this distance of itself.
    clear_radius: float = 0.5
    #: Position gain (fraction of top speed per metre of error) and top speed fraction.
    gain: float = 3.0
    speed: float = 1.0


KEEPER_SETTINGS = KeeperSettings()


class HolonomicKeeper(Brain):
    """A keeper on an omnidirectional drive: it faces the field and strafes along a line
    ``line_offset`` in front of its goal, following the ball's lateral position (or the
    predicted crossing point of a ball coming at the goal), and drives at a ball that
    comes within ``clear_radius``. Its pose comes from :class:`Odometry` with goal fixes;
    without one it turns on the spot to find a goal."""

    def __init__(self, spec: RobotSpec, settings: KeeperSettings = KEEPER_SETTINGS) -> None:
        super().__init__()
        self.settings = settings
        self.odometry = Odometry(spec)
        self.last_ball: tuple[float, float] | None = None

    def reset(self, rng: object) -> None:
        super().reset(rng)
        self.last_ball = None

    def decide(self, view: View, info: dict) -> tuple[float, float, float]:
        k, pose = self.settings, self.odometry.pose
        if pose is None:
            return holonomic(0.0, 0.0, 1.0)
        x, _, h = pose
        line_x = -HALF_LENGTH + k.line_offset
        target_y = 0.0
        if view.ball is not None:
            bx, by = to_world(pose, view.ball)
            if distance(view.ball) < k.clear_radius and bx > x - 0.1:
                return holonomic(*_toward(view.ball, k.speed), clip(2.0 * bearing(view.ball)))
            target_y = k.follow * by
            if self.last_ball is not None:
                vx, vy = (bx - self.last_ball[0]) / STEP_SECONDS, (by - self.last_ball[1]) / STEP_SECONDS
                if vx < -k.predict_speed and bx > line_x:
                    target_y = by + vy * (line_x - bx) / vx
            self.last_ball = (bx, by)
        else:
            self.last_ball = None
        target_y = clip(target_y, -HALF_GOAL, HALF_GOAL)
        ex, ey = to_robot(pose, (line_x, target_y))
        forward, leftward = clip(k.gain * ex, -k.speed, k.speed), clip(k.gain * ey, -k.speed, k.speed)
        return holonomic(forward, leftward, clip(-2.0 * h))


def _toward(p: Point, speed: float) -> tuple[float, float]:
    """A holonomic (forward, leftward) at ``speed`` towards a robot-frame point."""
    d = distance(p) or 1.0
    return p[0] / d * speed, p[1] / d * speed


def has_mirror(spec: RobotSpec) -> bool:
    """True for a robot that looks through the omnidirectional mirror: every goalie does,
    attackers carry the wide lens (the rule of :class:`robocup97.vision.sight.Sight`)."""
    return spec.role is Role.GOALIE


def eyes_for(mode: str, robots: Sequence[RobotSpec]) -> Eyes:
    """The eyes that read observation mode ``mode`` for a team of these robots."""
    if mode == "truth":
        return TruthEyes([OMNIDIRECTIONAL if has_mirror(s) else WIDE_LENS for s in robots])
    if mode == "blobs":
        from robocup97_teams._eyes import BlobEyes

        return BlobEyes([has_mirror(s) for s in robots], [s.camera_height for s in robots])
    raise ValueError(f"scripted teams read the 'truth' or 'blobs' modes, not {mode!r}")
