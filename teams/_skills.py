"""Scripted-team building blocks: what a robot sees, and compiled skills on it.

Every shipped scripted team reads the world only through its robots' cameras: an
*eyes* object turns the team's observations (``blobs`` mode, or ``truth`` while
developing) into *points*: one row per robot of its sightings in its own frame
(metres, ``x`` forward, ``y`` to the left; columns :data:`BALL_X` etc., NaN where
nothing is seen), or, for reading and tests, into :class:`View` objects.

A robot's controller is a :class:`Brain`: its settings and its memory are one record
of the team's structured array of *brain rows*, and its decision is a numba-compiled
function of its points row and its record. A team's ``act`` runs 18,000 times a match
for five robots; per-robot Python (objects, calls, boxed floats) costs several times
the arithmetic, so :class:`BrainTeam` runs all five brains in one compiled call. The
skills below are compiled too, and callable from Python.

The compiled skills do the same IEEE operations in the same order as plain Python
would, with the same C library for the trigonometry (numba's ``math.hypot`` is the C
library's, which can differ from CPython's in the last bit).
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.field import STEP_SECONDS, WORLD, RobotSpec, Role
from robocup97.teams import Team
from robocup97.world.drive import PWS_PRIMITIVES

_FIELD = WORLD.field
HALF_LENGTH = _FIELD.half_length
HALF_WIDTH = _FIELD.half_width
HALF_GOAL = _FIELD.goal_width / 2.0
GOAL_DEPTH = _FIELD.goal_depth
TAU = 2.0 * math.pi

#: A point in the robot frame (forward m, leftward m), or None when not seen.
Point = tuple[float, float]


# --- keeping numba's cache honest ---------------------------------------------------------


def guard_jit_cache(module_file: str) -> None:
    """Drop ``module_file``'s numba cache when a source its kernels inline has changed.

    The teams' kernels inline the skills here and the eyes' kernels, and freeze
    constants of the field, the drive and the blob layout; called at the import of
    every team module with kernels (see :func:`robocup97.jitcache.guard`).
    """
    here = Path(__file__).resolve().parent
    jitcache.guard(module_file, extra=(here / "_skills.py", here / "_eyes.py"))


guard_jit_cache(__file__)


# --- what a robot sees --------------------------------------------------------------------

#: Columns of a robot's points row: the ball (x, y); the goal it attacks and its own goal,
#: each (centre x, y, north post x, y, south post x, y, complete); the largest robot
#: region (x, y). NaN where not seen; ``complete`` is 1.0 when both posts are known.
BALL_X, TARGET, OWN, ROBOT_X = 0, 2, 9, 16
POINTS = 18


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


def _goal_of(row: list[float], col: int) -> GoalSighting | None:
    if row[col] != row[col]:  # NaN: not seen
        return None
    centre = (row[col], row[col + 1])
    if row[col + 6] == 1.0:
        return GoalSighting(centre, (row[col + 2], row[col + 3]), (row[col + 4], row[col + 5]))
    return GoalSighting(centre, None, None)


def view_of(row: list[float]) -> View:
    """The :class:`View` of one points row (a list of floats: ``points.tolist()[k]``)."""
    ball, robot = row[BALL_X], row[ROBOT_X]
    return View(
        (ball, row[BALL_X + 1]) if ball == ball else None,
        _goal_of(row, TARGET),
        _goal_of(row, OWN),
        (robot, row[ROBOT_X + 1]) if robot == robot else None,
    )


def points_of(views: Sequence[View], out: np.ndarray) -> np.ndarray:
    """Write views into points rows (``out``, shape (n, :data:`POINTS`)) and return it."""
    out[:] = np.nan
    for row, view in zip(out, views, strict=True):
        if view.ball is not None:
            row[BALL_X : BALL_X + 2] = view.ball
        for col, goal in ((TARGET, view.goal), (OWN, view.own_goal)):
            if goal is not None:
                row[col : col + 2] = goal.centre
                row[col + 6] = 0.0
                if goal.complete:
                    row[col + 2 : col + 4], row[col + 4 : col + 6] = goal.north, goal.south
                    row[col + 6] = 1.0
        if view.robot is not None:
            row[ROBOT_X : ROBOT_X + 2] = view.robot
    return out


class Eyes:
    """Turns a team's five observations into points rows (:meth:`points`) or views."""

    def points(self, observations: Sequence[Any]) -> np.ndarray:
        """One points row per robot; the array is the eyes' own, rewritten by the next call."""
        raise NotImplementedError

    def see_all(self, observations: Sequence[Any]) -> list[View]:
        return [view_of(row) for row in self.points(observations).tolist()]


# --- compiled geometry ----------------------------------------------------------------------


@njit(cache=True)
def hypot(x, y):
    """``math.hypot`` for the kernels and for Python callers alike."""
    return math.hypot(x, y)


@njit(cache=True)
def bearing(p):
    """Angle of a robot-frame point, counter-clockwise from straight ahead (rad)."""
    return math.atan2(p[1], p[0])


@njit(cache=True)
def distance(p):
    return hypot(p[0], p[1])


@njit(cache=True)
def wrap(angle):
    """An angle in [-pi, pi)."""
    return (angle + math.pi) % TAU - math.pi


@njit(cache=True)
def clip(v, lo=-1.0, hi=1.0):
    return lo if v < lo else hi if v > hi else v


@njit(cache=True)
def to_world(pose, p):
    """A robot-frame point in the attacking frame, given the robot's pose there."""
    x, y, h = pose
    c, s = math.cos(h), math.sin(h)
    return x + c * p[0] - s * p[1], y + s * p[0] + c * p[1]


@njit(cache=True)
def to_robot(pose, w):
    """An attacking-frame point in the robot frame."""
    x, y, h = pose
    c, s = math.cos(h), math.sin(h)
    dx, dy = w[0] - x, w[1] - y
    return c * dx + s * dy, -s * dx + c * dy


def check_setting(owner: str, name: str, value: float, lo: float, hi: float) -> float:
    """A strength setting within [lo, hi], or a ValueError naming the team and the setting."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not lo <= value <= hi:
        raise ValueError(f"{owner}: {name} must be a number in [{lo}, {hi}], got {value!r}")
    return float(value)


# --- where am I: a pose from the two posts of a goal --------------------------------------


@njit(cache=True)
def pose_from_posts(north, south, target):
    """The robot's (x, y, heading) in the attacking frame, from the posts of one goal.

    Two landmarks fix a pose in the plane: the heading is the angle between the
    posts' world direction (+y) and the direction they appear in; the position
    follows from one post. ``target`` says which goal it is (the one attacked, at
    ``+x``, or the team's own, at ``-x``).
    """
    gx = HALF_LENGTH if target else -HALF_LENGTH
    nx, ny = north
    sx, sy = south
    heading = wrap(math.pi / 2.0 - math.atan2(ny - sy, nx - sx))
    c, s = math.cos(heading), math.sin(heading)
    # world north post = robot + R(heading) @ north
    x = gx - (c * nx - s * ny)
    y = HALF_GOAL - (s * nx + c * ny)
    return x, y, heading


def pose_from_goal(goal: GoalSighting, target: bool) -> tuple[float, float, float]:
    """:func:`pose_from_posts` of a complete :class:`GoalSighting`."""
    return pose_from_posts(goal.north, goal.south, target)


# --- from intents to actions ---------------------------------------------------------------

#: Primitive id of each (left, right) motor pair, indexed by motor + 1 (each in {-1, 0, 1}).
_PRIMITIVE = np.zeros((3, 3), dtype=np.int64)
for _i, (_left, _right) in enumerate(PWS_PRIMITIVES.tolist()):
    _PRIMITIVE[int(_left) + 1, int(_right) + 1] = _i
#: (left, right) motor commands of each primitive id.
_MOTORS = np.ascontiguousarray(PWS_PRIMITIVES, dtype=np.float64)


@njit(cache=True)
def _motor(v):
    return 1 if v > 0.5 else -1 if v < -0.5 else 0


@njit(cache=True)
def pws_primitive(forward, turn):
    """The PWS primitive nearest to a (forward, turn) intent, each in [-1, 1].

    Tank steering: the left track runs at ``forward - turn``, the right at
    ``forward + turn``, each rounded to back/stop/forward. So (1, 0) is both forward,
    (0, 1) spins left on the spot and (1, 0.5) arcs left on the right track alone.
    """
    return _PRIMITIVE[_motor(forward - turn) + 1, _motor(forward + turn) + 1]


@njit(cache=True)
def holonomic(forward, leftward, turn):
    """A holonomic action, each component clipped to [-1, 1]."""
    return (clip(forward), clip(leftward), clip(turn))


# --- skills (intents) ----------------------------------------------------------------------


@njit(cache=True)
def steer_pws(target, aim_cone, turn_gain=2.0):
    """(forward, turn) that drives a PWS robot at ``target``: spin until it lies within
    ``aim_cone`` (rad) of straight ahead, then drive at it correcting the heading."""
    b = bearing(target)
    turn = clip(turn_gain * b)
    if abs(b) > aim_cone:
        return 0.0, 1.0 if b > 0 else -1.0
    return 1.0, turn


@njit(cache=True)
def behind_ball(ball, goal, offset):
    """The point ``offset`` m behind the ball on the line from the goal through the ball:
    standing there, a robot that drives at the ball pushes it at the goal."""
    dx, dy = goal[0] - ball[0], goal[1] - ball[1]
    d = hypot(dx, dy)
    if d == 0.0:
        d = 1.0
    return ball[0] - dx / d * offset, ball[1] - dy / d * offset


@njit(cache=True)
def lined_up(ball, goal, tolerance):
    """True when the robot, the ball and the goal lie on one line within ``tolerance`` (rad)."""
    return abs(wrap(bearing((goal[0] - ball[0], goal[1] - ball[1])) - bearing(ball))) < tolerance


@njit(cache=True)
def seen(p, col):
    """Whether the sighting at column ``col`` of points row ``p`` is in view."""
    return p[col] == p[col]


@njit(cache=True)
def attack_point(p, offset, tolerance):
    """Where an attacker should drive (points row ``p``): through the ball at the goal when
    lined up, else to the point behind the ball; at the ball itself when the goal is not
    in view. (NaN, NaN) when the ball is not in view."""
    if not seen(p, BALL_X):
        return math.nan, math.nan
    ball = (p[BALL_X], p[BALL_X + 1])
    if not seen(p, TARGET):
        return ball
    goal = (p[TARGET], p[TARGET + 1])
    if lined_up(ball, goal, tolerance) or distance(ball) < offset * 0.5:
        return ball
    return behind_ball(ball, goal, offset)


@njit(cache=True)
def clearing_point(ball, distance):
    """Where a keeper drives to clear a ball (attacking frame): ``distance`` beyond it on the
    line from the centre of its own goal through the ball. Coming from the goal side, it
    pushes the ball away from the goal."""
    dx, dy = ball[0] + HALF_LENGTH, ball[1]
    d = hypot(dx, dy)
    if d == 0.0:
        d = 1.0
    return ball[0] + dx / d * distance, ball[1] + dy / d * distance


@njit(cache=True)
def toward(p, speed):
    """A holonomic (forward, leftward) at ``speed`` towards a robot-frame point."""
    d = distance(p)
    if d == 0.0:
        d = 1.0
    return p[0] / d * speed, p[1] / d * speed


# --- odometry: a pose from the robot's own commands and goal fixes -------------------------

#: Weight of a new goal fix against the dead-reckoned pose (L: ours).
FIX_WEIGHT = 0.3


@njit(cache=True)
def _on_the_field(pose):
    """Whether a pose lies where a robot can be: on the field or in a goal box."""
    x, y, _ = pose
    return abs(x) <= HALF_LENGTH + GOAL_DEPTH and abs(y) <= HALF_WIDTH


@njit(cache=True)
def complete(p, col):
    """Whether the goal at column ``col`` of points row ``p`` is in view with both posts."""
    return p[col] == p[col] and p[col + 6] == 1.0


@njit(cache=True)
def fix_pose(r, p):
    """Odometry of brain record ``r``: take a fix from the nearer complete goal in points row
    ``p`` (its posts are the sharper landmark).

    A fix from a pixel-quantised goal is rough, so it is blended into the dead-reckoned
    estimate (weight :data:`FIX_WEIGHT`) rather than replacing it; the first fix after a
    kick-off is taken whole. A fix off the field (posts paired wrongly, a clipped goal)
    is refused. ``r.has_pose`` is False until the first fix of a match and after every
    kick-off (the referee re-places robots, so the old estimate is void).
    """
    goal, own = complete(p, TARGET), complete(p, OWN)
    if goal and (not own or distance((p[TARGET], p[TARGET + 1])) <= distance((p[OWN], p[OWN + 1]))):
        fix = pose_from_posts((p[TARGET + 2], p[TARGET + 3]), (p[TARGET + 4], p[TARGET + 5]), True)
    elif own:
        fix = pose_from_posts((p[OWN + 2], p[OWN + 3]), (p[OWN + 4], p[OWN + 5]), False)
    else:
        return
    if not _on_the_field(fix):
        return
    if not r.has_pose:
        r.x, r.y, r.heading = fix
        r.has_pose = True
        return
    x, y, h = r.x, r.y, r.heading
    w = FIX_WEIGHT
    r.x, r.y, r.heading = x + w * (fix[0] - x), y + w * (fix[1] - y), wrap(h + w * wrap(fix[2] - h))


@njit(cache=True)
def _dead_reckon(r, v, lateral, w):
    x, y, h = r.x, r.y, r.heading
    c, s = math.cos(h), math.sin(h)
    dt = STEP_SECONDS
    r.x, r.y, r.heading = x + (c * v - s * lateral) * dt, y + (s * v + c * lateral) * dt, wrap(h + w * dt)


@njit(cache=True)
def advance_pws(r, primitive):
    """Dead-reckon one step of the PWS primitive just sent."""
    if r.has_pose:
        left, right = _MOTORS[primitive, 0], _MOTORS[primitive, 1]
        _dead_reckon(r, 0.5 * (left + right) * r.max_speed, 0.0, (right - left) * r.max_speed / r.track)


@njit(cache=True)
def advance_holonomic(r, f, lateral, turn):
    """Dead-reckon one step of the holonomic command just sent."""
    if r.has_pose:
        norm = hypot(f, lateral)
        if not norm > 1.0:  # max(1.0, norm)
            norm = 1.0
        _dead_reckon(r, f / norm * r.max_speed, lateral / norm * r.max_speed, turn * r.max_turn)


@njit(cache=True)
def holonomic_turn_begins(r, p, think):
    """The shared start of a holonomic odometry robot's step: a kick-off re-placed it (its
    pose is unknown again); True when it decides this frame (after fixing its pose on
    what it sees). End the step with :func:`holonomic_turn_ends`."""
    if r.kickoff:
        r.kickoff = False
        r.has_pose = False
    if think or not r.has_last:
        if r.odometry:
            fix_pose(r, p)
        r.has_last = True
        return True
    return False


@njit(cache=True)
def holonomic_turn_ends(r, action):
    """Dead-reckon the command ``action`` (forward, leftward, turn) the robot sends this frame."""
    if r.odometry:
        advance_holonomic(r, action[0], action[1], action[2])


def kickoff_in(info: Mapping[str, Any]) -> bool:
    """True if this step's events include a kick-off (robots were re-placed)."""
    return any(getattr(e, "kind", None) == "kickoff" for e in info.get("events", ()))


# --- eyes: observations -> points ----------------------------------------------------------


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
        self._out = np.zeros((len(self.cameras), POINTS))

    def points(self, observations: Sequence[Any]) -> np.ndarray:
        return points_of(self.see_all(observations), self._out)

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
        ball = to_robot(pose, (o[7], o[8]))
        return View(
            ball if self._visible(ball) else None,
            self._goal(pose, HALF_LENGTH, HALF_GOAL),
            self._goal(pose, -HALF_LENGTH, HALF_GOAL),
            self._nearest(pose, o, 11, 9),
        )

    def _nearest(self, pose: tuple[float, float, float], o: list[float], start: int, n: int) -> Point | None:
        best, best_d = None, math.inf
        for k in range(n):
            p = to_robot(pose, (o[start + 4 * k], o[start + 4 * k + 1]))
            d = distance(p)
            if d < best_d and self._visible(p):
                best, best_d = p, d
        return best


def has_mirror(spec: RobotSpec) -> bool:
    """True for a robot that looks through the omnidirectional mirror: every goalie does,
    attackers carry the wide lens (the rule of :class:`robocup97.vision.sight.Sight`)."""
    return spec.role is Role.GOALIE


def eyes_for(mode: str, robots: Sequence[RobotSpec], goals: Sequence[Collection[int]] | None = None) -> Eyes:
    """The eyes that read observation mode ``mode`` for a team of these robots; ``goals[k]``
    (``blobs`` only): the goal columns robot k's brain reads (default both)."""
    if mode == "truth":
        return TruthEyes([OMNIDIRECTIONAL if has_mirror(s) else WIDE_LENS for s in robots])
    if mode == "blobs":
        from robocup97_teams._eyes import BlobEyes

        return BlobEyes([has_mirror(s) for s in robots], [s.camera_height for s in robots], goals=goals)
    raise ValueError(f"scripted teams read the 'truth' or 'blobs' modes, not {mode!r}")


# --- brains ---------------------------------------------------------------------------------

#: Record fields every brain has: which brain it is, whether it holds a decided action,
#: the kick-off flag :meth:`BrainTeam.act` raises, whether it keeps a pose by odometry,
#: and that pose (in the attacking frame) with the body numbers dead reckoning needs.
BRAIN_FIELDS: tuple[tuple[str, Any], ...] = (
    ("kind", np.int64),
    ("has_last", np.bool_),
    ("kickoff", np.bool_),
    ("odometry", np.bool_),
    ("has_pose", np.bool_),
    ("x", np.float64),
    ("y", np.float64),
    ("heading", np.float64),
    ("max_speed", np.float64),
    ("track", np.float64),
    ("max_turn", np.float64),
)


class Brain:
    """One robot's controller inside a scripted team: its settings, in Python, and its
    record (a row of the team's brain rows), which the team's compiled kernel reads.

    Subclasses name the record fields they need (:attr:`fields`: settings and memory),
    say which compiled decision they are (:attr:`kind`, dispatched on by the team's
    kernel) and write their settings and fresh memory in :meth:`reset`. A brain with a
    :attr:`body` keeps a pose by odometry (:func:`fix_pose`, :func:`advance_pws`).
    """

    kind: ClassVar[int] = -1
    fields: ClassVar[tuple[tuple[str, Any], ...]] = ()
    #: The goals (points columns) the brain reads, odometry included: the eyes work out
    #: only these (a wide-lens goal's mouth is most of their cost) and report others unseen.
    goals: ClassVar[tuple[int, ...]] = (TARGET, OWN)
    #: The robot body, for a brain that dead-reckons its pose; None for one that does not.
    body: RobotSpec | None = None

    def reset(self, row: np.void, rng: np.random.Generator) -> None:
        """Start a match: settings and fresh memory into ``row`` (zeroed before)."""
        row["kind"] = self.kind
        if self.body is not None:
            row["odometry"] = True
            row["max_speed"], row["track"] = self.body.max_speed, self.body.track
            row["max_turn"] = self.body.max_turn_rate


def brain_dtype(brains: Sequence[Brain]) -> np.dtype:
    """The record type of a team's brain rows: :data:`BRAIN_FIELDS` and every brain's fields."""
    fields: dict[str, Any] = {}
    for name, kind, *shape in BRAIN_FIELDS + tuple(f for b in brains for f in b.fields):
        if fields.setdefault(name, (kind, *shape)) != (kind, *shape):
            raise ValueError(f"brain record field {name!r} declared with two types")
    return np.dtype([(name, *spec) for name, spec in fields.items()], align=True)


class BrainTeam(Team):
    """A team of five :class:`Brain` s run by one compiled call a step (:attr:`kernel`).

    ``think_every`` (a strength setting, >= 1): a robot decides on every
    ``think_every``-th frame and holds its action in between, like a slower on-board
    computer.

    Subclasses give :meth:`make_brains` and :attr:`kernel`, a compiled function (set as
    ``kernel = staticmethod(_think)``) ``kernel(points, rows, think, actions)`` which for
    each robot ``k``

    1. on ``rows[k].kickoff`` (raised by :meth:`act` when the robot's info reports one)
       forgets where things were (at least the pose: ``has_pose = False``),
    2. when ``think`` (or before its first decision) takes an odometry fix, decides
       from ``points[k]`` and writes the action to ``actions[k]`` (``has_last = True``),
    3. dead-reckons the action held,

    and returns ``(refill, sent)``: True when a brain needs :meth:`refill` (more random
    draws), and the five actions as Python will send them (:func:`pws_actions`,
    :func:`holonomic_actions`: boxing a tuple costs less than converting the array).
    """

    #: The observation mode every robot of the team uses (``"blobs"``; ``"truth"`` to develop).
    observation = "blobs"
    #: True for holonomic robots (actions are 3-tuples), False for PWS (primitive ids).
    holonomic: ClassVar[bool] = False
    kernel: ClassVar[Any] = None

    def __init__(self, think_every: int = 1) -> None:
        if not isinstance(think_every, int) or think_every < 1:
            raise ValueError(f"{type(self).__name__}: think_every must be an int >= 1, got {think_every!r}")
        self.think_every = think_every
        self.brains: list[Brain] = self.make_brains()
        n = len(self.brains)
        self.eyes = eyes_for(self.observation, self.lineup().robots, [b.goals for b in self.brains])
        self.rows = np.zeros(n, dtype=brain_dtype(self.brains))
        self._actions = np.zeros((n, 3)) if self.holonomic else np.zeros(n, dtype=np.int64)
        #: The points of a frame the team does not think on: nothing seen.
        self._blind = np.full((n, POINTS), np.nan)
        # Compile (or load from numba's cache) now, not inside the first timed act().
        self.reset(0)
        self.kernel(self._blind, self.rows, True, self._actions)
        self.reset(0)

    def make_brains(self) -> list[Brain]:
        raise NotImplementedError

    def reset(self, seed: int) -> None:
        self._frame = 0
        self.rows[:] = np.zeros(1, dtype=self.rows.dtype)
        self._actions[:] = 0
        for k, (brain, rng) in enumerate(
            zip(self.brains, np.random.default_rng(seed).spawn(len(self.brains)), strict=True)
        ):
            brain.reset(self.rows[k], rng)

    def refill(self) -> None:
        """Top up what the brains consume (only brains that draw random numbers need it)."""

    def act(self, observations: Sequence[Any], infos: Sequence[Mapping[str, Any]]) -> list[Any]:
        think = self._frame % self.think_every == 0
        self._frame += 1
        for k, info in enumerate(infos):
            if info.get("events") and kickoff_in(info):
                self.rows["kickoff"][k] = True
        points = self.eyes.points(observations) if think else self._blind
        refill, sent = self.kernel(points, self.rows, think, self._actions)
        if refill:
            self.refill()
        return list(sent)


# --- shared robot skills -------------------------------------------------------------------


@njit(cache=True)
def pws_actions(actions):
    """A team's five primitive ids (``actions``, shape (5,)) as a tuple."""
    return actions[0], actions[1], actions[2], actions[3], actions[4]


@njit(cache=True)
def holonomic_actions(actions):
    """A team's five holonomic commands (``actions``, shape (5, 3)) as a tuple of 3-tuples."""
    a = actions
    return (
        (a[0, 0], a[0, 1], a[0, 2]),
        (a[1, 0], a[1, 1], a[1, 2]),
        (a[2, 0], a[2, 1], a[2, 2]),
        (a[3, 0], a[3, 1], a[3, 2]),
        (a[4, 0], a[4, 1], a[4, 2]),
    )


#: :attr:`Brain.kind` of the shared brains (each team module numbers its own after these).
STRIKER, KEEPER = 1, 2


class Striker(Brain):
    """A PWS forward: drive behind the ball and push it at the goal when the goal is in
    view, else straight at the ball; with no ball in view, spin the way it was lost
    (the paper's ball-lost-into-left/right states do the same for the learned attackers).

    What keeps it out of trouble (ours, L; the least a robot that pushes balls needs):

    * it never drives at a ball with its own goal in view beyond it: it goes round the
      ball (:func:`round_the_ball`) to the point ``offset`` m on the own-goal side of it,
      passing ``wide`` m to the side, and keeps turning that way for up to
      ``detour_frames`` frames after its own goal has left the view;
    * within ``close`` m of the ball it pushes whenever the goal lies within
      ``push_cone`` of the ball's direction (turning away to get behind a ball that close
      loses the goal from view, and the robot dithers), and backs off otherwise;
    * a ball that vanishes under the lens while close and nearly straight ahead is still
      there: it drives on for up to ``blind_frames`` frames;
    * when its view has not changed for ``stall_frames`` frames while it drives (jammed
      against a robot or a wall, or pinning the ball), it backs off for ``backoff_frames``,
      swinging its nose away from the ball so that it comes back at another angle.
    """

    kind = STRIKER
    goals = (TARGET, OWN)
    fields = (
        ("aim_cone", np.float64),
        ("offset", np.float64),
        ("line_up", np.float64),
        ("wide", np.float64),
        ("detour_frames", np.int64),
        ("close", np.float64),
        ("push_cone", np.float64),
        ("blind_frames", np.int64),
        ("stall_frames", np.int64),
        ("backoff_frames", np.int64),
        ("side", np.float64),
        ("detour", np.int64),
        ("detour_action", np.int64),
        ("blind", np.int64),
        ("still", np.int64),
        ("backing", np.int64),
        ("last_view", np.float64, (4,)),
    )

    def __init__(
        self,
        aim_cone: float = 0.35,
        offset: float = 0.35,
        line_up: float = 0.35,
        wide: float = 0.45,
        detour_frames: int = 20,
        close: float = 0.6,
        push_cone: float = 0.8,
        blind_frames: int = 10,
        stall_frames: int = 45,
        backoff_frames: int = 15,
    ) -> None:
        self.settings = {
            "aim_cone": aim_cone, "offset": offset, "line_up": line_up, "wide": wide,
            "detour_frames": detour_frames, "close": close, "push_cone": push_cone,
            "blind_frames": blind_frames, "stall_frames": stall_frames, "backoff_frames": backoff_frames,
        }  # fmt: skip

    def reset(self, row: np.void, rng: np.random.Generator) -> None:
        super().reset(row, rng)
        for name, value in self.settings.items():
            row[name] = value
        row["side"] = 1.0  # which way the ball went out of view: search left first
        row["last_view"] = np.nan


@njit(cache=True)
def same_view(r, p):
    """Whether what robot ``r`` sees (ball and both goal centres) is as in its last frame (to
    a centimetre: pixel-quantised blobs of a still scene repeat exactly); remembers it."""
    same = True
    for j, col in enumerate((BALL_X, BALL_X + 1, TARGET, OWN)):
        a, b = p[col], r.last_view[j]
        if not ((a != a and b != b) or abs(a - b) < 0.01):
            same = False
        r.last_view[j] = a
    return same


@njit(cache=True)
def stalled(r, p, moving):
    """Count the frames robot ``r``'s view (``p``) has stood still while it drove (``moving``:
    it sent a command other than stop); True when that reaches its ``stall_frames``. The
    record needs the fields ``last_view`` (4 floats), ``still`` and ``stall_frames``."""
    if same_view(r, p) and moving:
        r.still += 1
    else:
        r.still = 0
    if r.still >= r.stall_frames:
        r.still = 0
        return True
    return False


@njit(cache=True)
def round_the_ball(ball, own, offset, wide):
    """Where a robot that sees the ball and, beyond it, its own goal should drive (robot
    frame): to the point ``offset`` m on the own-goal side of the ball, by way of a point
    ``wide`` m beside that when the robot is not yet on that side; True when it is already
    goal-side (then driving at the ball pushes it away from the goal)."""
    ux, uy = own[0] - ball[0], own[1] - ball[1]
    d = hypot(ux, uy)
    if d == 0.0:
        d = 1.0
    ux, uy = ux / d, uy / d
    # The robot (at the origin) relative to the ball, along and across the ball-to-goal line.
    along, across = -ball[0] * ux - ball[1] * uy, ball[0] * uy - ball[1] * ux
    if along > 0.5 * offset and abs(across) < 0.5 * wide:
        return ball, True
    side = 1.0 if across >= 0.0 else -1.0
    spread = wide if along < 0.5 * offset else 0.0
    return (ball[0] + ux * offset - uy * side * spread, ball[1] + uy * offset + ux * side * spread), False


@njit(cache=True)
def own_goal_beyond(p):
    """Whether points row ``p`` shows the ball and, further away, the robot's own goal
    within 60 degrees of it: driving at the ball would push it goalwards."""
    if not (seen(p, BALL_X) and seen(p, OWN)):
        return False
    ball, own = (p[BALL_X], p[BALL_X + 1]), (p[OWN], p[OWN + 1])
    return distance(own) > distance(ball) and abs(wrap(bearing(own) - bearing(ball))) < 1.05


@njit(cache=True)
def striker(r, p):
    """:class:`Striker` ``r``'s primitive for points row ``p``."""
    if r.backing > 0:
        r.backing -= 1
        same_view(r, p)
        # Back off swinging its nose away from where it last saw the ball, so that the next
        # approach comes from another angle (a ball pinned in a corner stays pinned if
        # pushed the same way again).
        return pws_primitive(-1.0, -0.5 * r.side)
    action = _striker_action(r, p)
    if stalled(r, p, action != _PRIMITIVE[1, 1]):
        r.backing = r.backoff_frames
    return action


@njit(cache=True)
def _striker_action(r, p):
    if seen(p, BALL_X):
        ball = (p[BALL_X], p[BALL_X + 1])
        r.side = 1.0 if ball[1] >= 0 else -1.0
        near = distance(ball) < r.close
        r.blind = r.blind_frames if near and abs(bearing(ball)) < r.aim_cone else 0
    elif r.blind > 0:
        r.blind -= 1  # under the lens, right in front: still there
        return pws_primitive(1.0, 0.0)
    if own_goal_beyond(p) and not seen(p, TARGET):
        target, _ = round_the_ball((p[BALL_X], p[BALL_X + 1]), (p[OWN], p[OWN + 1]), r.offset, r.wide)
        forward, turn = steer_pws(target, r.aim_cone)
        r.detour, r.detour_action = r.detour_frames, pws_primitive(forward, turn)
        return r.detour_action
    if r.detour > 0 and not seen(p, TARGET):
        # Going round the ball; its own goal just left the view: carry on turning away.
        r.detour -= 1
        return r.detour_action
    r.detour = 0
    if not seen(p, BALL_X):
        return pws_primitive(0.0, r.side)
    ball = (p[BALL_X], p[BALL_X + 1])
    if seen(p, TARGET) and distance(ball) < r.close:
        goal = (p[TARGET], p[TARGET + 1])
        if abs(wrap(bearing((goal[0] - ball[0], goal[1] - ball[1])) - bearing(ball))) < r.push_cone:
            forward, turn = steer_pws(ball, r.aim_cone)
            return pws_primitive(forward, turn)
        r.backing = r.backoff_frames  # too close to get behind it: make room first
        return pws_primitive(-1.0, 0.0)
    forward, turn = steer_pws(attack_point(p, r.offset, r.line_up), r.aim_cone)
    return pws_primitive(forward, turn)


@dataclass(frozen=True)
class KeeperSettings:
    """A holonomic line keeper's settings (L: ours). Metres, seconds, fractions of top speed."""

    #: Distance of its line in front of the goal line.
    line_offset: float = 0.3
    #: Fraction of the ball's lateral position it follows (1 = all of it, within the mouth).
    follow: float = 0.6
    #: Predict where a ball coming at the goal faster than this (m/s) will cross the line.
    predict_speed: float = 0.3
    #: Clear a ball within this distance of itself ...
    clear_radius: float = 0.5
    #: ... that is at least this much further from the goal line than the keeper (a ball
    #: beside or behind it would be pushed goalwards), driving through it towards the
    #: :func:`clearing_point` this far beyond it.
    clear_ahead: float = 0.1
    clear_through: float = 0.3
    #: Position gain (fraction of top speed per metre of error) and top speed fraction.
    gain: float = 3.0
    speed: float = 1.0


KEEPER_SETTINGS = KeeperSettings()


class HolonomicKeeper(Brain):
    """A keeper on an omnidirectional drive: it faces the field and strafes along a line
    ``line_offset`` in front of its goal, following the ball's lateral position (or the
    predicted crossing point of a ball coming at the goal), and clears a ball that comes
    within ``clear_radius`` in front of it, driving through it away from the goal (see
    :class:`KeeperSettings`). Its pose comes from odometry with goal fixes; without one
    it turns on the spot to find a goal."""

    kind = KEEPER
    fields = (
        *((name, np.float64) for name in KeeperSettings.__dataclass_fields__),
        ("has_last_ball", np.bool_),
        ("last_bx", np.float64),
        ("last_by", np.float64),
    )

    def __init__(self, spec: RobotSpec, settings: KeeperSettings = KEEPER_SETTINGS) -> None:
        self.body, self.settings = spec, settings

    def reset(self, row: np.void, rng: np.random.Generator) -> None:
        super().reset(row, rng)
        for name in KeeperSettings.__dataclass_fields__:
            row[name] = getattr(self.settings, name)


@njit(cache=True)
def holonomic_keeper(r, p):
    """:class:`HolonomicKeeper` ``r``'s command for points row ``p``."""
    if not r.has_pose:
        return holonomic(0.0, 0.0, 1.0)
    pose = (r.x, r.y, r.heading)
    x, h = r.x, r.heading
    line_x = -HALF_LENGTH + r.line_offset
    target_y = 0.0
    if seen(p, BALL_X):
        ball = (p[BALL_X], p[BALL_X + 1])
        bx, by = to_world(pose, ball)
        if distance(ball) < r.clear_radius and bx > x + r.clear_ahead:
            forward, leftward = toward(to_robot(pose, clearing_point((bx, by), r.clear_through)), r.speed)
            return holonomic(forward, leftward, clip(2.0 * bearing(ball)))
        target_y = r.follow * by
        if r.has_last_ball:
            vx, vy = (bx - r.last_bx) / STEP_SECONDS, (by - r.last_by) / STEP_SECONDS
            if vx < -r.predict_speed and bx > line_x:
                target_y = by + vy * (line_x - bx) / vx
        r.has_last_ball, r.last_bx, r.last_by = True, bx, by
    else:
        r.has_last_ball = False
    target_y = clip(target_y, -HALF_GOAL, HALF_GOAL)
    ex, ey = to_robot(pose, (line_x, target_y))
    forward, leftward = clip(r.gain * ex, -r.speed, r.speed), clip(r.gain * ey, -r.speed, r.speed)
    return holonomic(forward, leftward, clip(-2.0 * h))
