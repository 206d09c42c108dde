"""Osaka University "Trackies" (RoboCup-97): four learned attackers and a rule-based goalie.

Known (the paper; ``shared/design/FACTS.md`` 11-18, 21):

* Five radio-controlled PWS cars under the *remote brain*: every camera image goes
  over a UHF video link to a PC (so the link noise of 1997 applies, ``REMOTE``).
* Four attackers (Nikko "Black Beast"): a wide-lens forward camera, a plate in front,
  driven by the Q-learned policies of sections 4 and 5: *shooting*, and *shooting while
  avoiding an opponent* when one is in view; each action is one of the nine
  primitives held until the observed state changes.
* One goalie (Kyosho "Blizzard"): omnidirectional vision, plate on its side, "a set
  of rules ... as a goal keeping behavior". The rules themselves are not published.

Ours (assumptions): the goalie's rules below, its parameters, and, while no learned
table is shipped in ``teams/data/``, the hand-written attacker stand-in, which the
results mark as such (:attr:`Trackies.marks`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numba import njit
from robocup97_teams._attackers import ATTACKER_MEMORY, LearnedAttacker, StandInShooter, decide  # noqa: F401 (the stand-in, re-exported)

from robocup97 import jitcache
from robocup97.field import ATTACKER, GOALIE, STEP_SECONDS
from robocup97.kit.actions import pws_primitive
from robocup97.kit.brains import Brain, brain_dtype, kickoff_in
from robocup97.kit.eyes import eyes_for
from robocup97.kit.geometry import HALF_GOAL, HALF_LENGTH, clip, hypot, to_robot, to_world, wrap
from robocup97.kit.localise import advance_pws, fix_pose
from robocup97.kit.mirror import ranged_from
from robocup97.kit.sightings import BALL_X, OWN, POINTS, complete, seen
from robocup97.kit.skills import clearing_point, steer_pws
from robocup97.learning.policy import MEMORY
from robocup97.lineup import Lineup
from robocup97.teams import Team
from robocup97.vision.camera import GOALIE_CAMERA
from robocup97.world.drive import PWS_STOP

jitcache.guard(__file__)

#: The nearest (m) the goalie's mirror ranges its own goal from (:func:`ranged_from`: 0.26 m).
RANGED_FROM = ranged_from(GOALIE_CAMERA, GOALIE.camera_height)


@dataclass(frozen=True)
class GoalieRules:
    """Settings of the goalie's rules (all L: ours). Distances in metres, angles in rad."""

    #: How far in front of the goal line the goalie keeps its centre. Two bounds pin it:
    #: nearer than :data:`RANGED_FROM` (0.26 m) its mirror cannot range its goal and reads
    #: 0.26 m wherever it stands, so a goalie kept at 0.25 m and pushed back read "on my
    #: line" and stayed deep for minutes (docs/fidelity.md, "the goalie's own goals"); with
    #: its back more than a ball's width (0.21 m) from the goal line, a ball rolls through
    #: behind it, from 0.15 + 0.21 = 0.36 m. 0.33 m leaves 0.07 m (L) to a push before it
    #: loses the range, and reads any deeper stand as too deep (``back_distance``).
    line_offset: float = 0.33
    #: Lateral error it tolerates before moving along the line.
    deadband: float = 0.06
    #: Heading error beyond which it stops and turns back along the line.
    realign: float = math.radians(35.0)
    #: How strongly it steers back onto the line while moving (rad per metre off it) ...
    line_gain: float = 1.5
    #: ... with an arc on one track, whenever its heading is further than this from the one
    #: that leads back (L: 5 degrees; a frame of that arc turns it 6.6, so one frame cannot
    #: swing it past the tolerance the other way).
    steer_tolerance: float = math.radians(5.0)
    #: Smoothing of the ball-velocity estimate from successive frames (0-1, 1 = none).
    velocity_smoothing: float = 0.5
    #: Ball speed (m/s) towards the goal above which it blocks the predicted crossing.
    shot_speed: float = 0.3
    #: A ball slower than this (m/s) ...
    stopped_speed: float = 0.08
    #: ... within this distance of the goalie ...
    clear_radius: float = 0.7
    #: ... and at least this much further from the goal line than the goalie is cleared
    #: (a ball level with it or behind it can only be driven goalwards).
    clear_ahead: float = 0.2
    #: A clearance drives through the ball at a point this far beyond it, on the line from
    #: the goal's centre through the ball (so the push sends the ball away from the goal).
    clear_through: float = 0.4
    #: A clearance ends when the ball is this far from the goal line, or after
    clear_distance: float = 1.2
    clear_steps: int = 60
    #: It neither turns on the spot nor drives towards a ball this close (m, centre to
    #: centre) that is not in front of it: a turning car's corners, or its end, knock the
    #: ball along the goal line and in. A ball this close in front of it is turned away
    #: from, never towards the goal (:func:`_keep_off`).
    sweep_radius: float = 0.45
    #: Steps it keeps its last action when it cannot see its own goal.
    blind_hold: int = 5
    #: Steps without its own goal in view after which it takes itself to be in its goal,
    #: and drives out towards the field by dead reckoning for at most ``lost_drive`` steps.
    #: A goalie pushed back over its goal line sees nothing of the field (the camera looks
    #: from behind the goal's plane, docs/vision.md), so without this it stood blind in the
    #: goal for minutes while the ball was knocked in off it (docs/fidelity.md). 30 steps
    #: is 1 s: the link's colour dropouts last 0.14 s on average (the calibrated burst).
    lost_after: int = 30
    lost_drive: int = 45
    #: Further than this in front of its line (or beyond a post), it drives straight back ...
    return_distance: float = 0.35
    #: ... and so it does from further than this behind its line (nearer its goal line).
    #: Its drive along the line cannot steer it back: the primitives have no turn gentler
    #: than one track stopped, so a goalie pushed back stayed where it was pushed (L: 0.06 m,
    #: its ``deadband`` along the line; a stand too deep to range reads 0.08 m behind).
    back_distance: float = 0.06


GOALIE_RULES = GoalieRules()
#: Seconds without the ball in view after which an attacker turns on the spot to look for
#: it (L: ours; the paper says nothing of a lost ball in a match). The learnt table alone
#: drives on, backs or stops in most "ball unseen" and "lost" states: in the training
#: world's 15 s episodes those states mostly meant a ball at the plate, in a match they
#: mean a ball somewhere else, and attackers without this saw the ball in about a tenth of
#: their frames (docs/fidelity.md). A ball that vanished at the plate does not count while
#: the robot pushes straight on (a blind dribble).
SEARCH_AFTER = 2.0
#: Aim cones of a clearance and of the drive back to the line.
CLEAR_CONE, RETURN_CONE = math.radians(25.0), math.radians(30.0)
_COUNTS = ("clear_steps", "blind_hold", "lost_after", "lost_drive")


class RuleGoalie(Brain):
    """The goalie's rules, applied every frame to what the omnidirectional camera shows.

    It keeps a pose by dead reckoning its own commands, blended with fixes from the two
    posts of its own goal (always in view: the mirror sees all round; a fix off the field
    is refused), and places the ball in the same frame. Then, in order:

    1. **Blind.** If its own goal is not in view (a corrupted frame), it keeps its last
       action for up to ``blind_hold`` frames, then stops. After ``lost_after`` frames it
       takes itself to be inside its goal (pushed over the line, where its camera sees
       nothing) and drives out towards the field by dead reckoning for up to
       ``lost_drive`` frames, then stops until it sees its goal again.
    2. **Clear.** If the ball has stopped (slower than ``stopped_speed``) within
       ``clear_radius`` of it and at least ``clear_ahead`` further out from the goal line
       than itself, it drives through the ball towards a point ``clear_through`` beyond
       it on the line from the goal's centre (approaching from the goal side, the push
       sends the ball away from the goal), until the ball is ``clear_distance`` out or
       ``clear_steps`` have passed; then it returns to its line. A ball level with it or
       behind it is left alone: any push would send it goalwards.
    3. **Return.** Further than ``return_distance`` in front of its line, ``back_distance``
       behind it or ``return_distance`` beyond a post, it turns to the nearest point of its
       line within the mouth and drives there; a ball in its path nearer the goal than
       itself is passed wide on the side the goalie is on, not driven into the goal.
    4. **Realign.** Its heading must run along the goal line with the side plate facing
       the field; if it is off by more than ``realign``, it turns on the spot.

    While a ball that is not in front of it lies within ``sweep_radius`` it neither turns on
    the spot nor drives towards the ball (it stops instead): a turning car's corners, or
    its end, knock a ball beside it along the goal line and in. A ball that close in front
    of it is turned away from the goal, whichever way round is longer.
    5. **Block.** Otherwise it drives along its line (``line_offset`` in front of the
       goal line) to the point between the ball and the goal centre; when the ball comes
       at the goal faster than ``shot_speed`` it goes to where the ball will cross the
       line instead; a ball behind its line (between it and the goal line) and close by
       makes it hold where it is. Either target is kept within the goal mouth. It steers
       back onto the line as it moves, by arcs on one track (``steer_tolerance``), and
       stops within ``deadband`` of the target.

    The rules are compiled (:func:`rule_goalie`); its record lives in :attr:`rows`.
    """

    kind = 7
    fields = (
        *((name, np.int64 if name in _COUNTS else np.float64) for name in GoalieRules.__dataclass_fields__),
        ("has_last_ball", np.bool_),
        ("last_bx", np.float64),
        ("last_by", np.float64),
        ("vx", np.float64),
        ("vy", np.float64),
        ("clearing", np.int64),
        ("blind", np.int64),
        ("last_action", np.int64),
    )

    def __init__(self, rules: GoalieRules = GOALIE_RULES) -> None:
        self.rules = rules
        # A single fix from a goal seen at a steep angle can be off by metres (measured:
        # it drove a goalie into the side wall), so the pose is odometry with blended fixes.
        self.body = GOALIE
        self.rows = np.zeros(1, dtype=brain_dtype([self]))
        self.restart()
        _goalie_step(np.full((1, POINTS), np.nan), self.rows)  # compile now, not in a timed act()
        self.restart()

    def restart(self) -> None:
        """Start a match: its settings and fresh memory in :attr:`rows`."""
        self.rows[:] = np.zeros(1, dtype=self.rows.dtype)
        self.reset(self.rows[0], None)

    def reset(self, row: np.void, rng: object) -> None:
        super().reset(row, rng)
        for name in GoalieRules.__dataclass_fields__:
            row[name] = getattr(self.rules, name)
        row["last_action"] = PWS_STOP

    def step(self, points: np.ndarray, info: dict) -> int:
        """This frame's primitive, from the goalie's points row (``points[0]``)."""
        if info.get("events") and kickoff_in(info):
            self.rows["kickoff"][0] = True
        return _goalie_step(points, self.rows)


@njit(cache=True)
def _goalie_step(points, rows):
    r, p = rows[0], points[0]
    if r.kickoff:  # the referee re-placed everybody: the pose is void
        r.kickoff = False
        r.has_pose = False
    fix_pose(r, p)
    action = rule_goalie(r, p)
    r.last_action = action
    advance_pws(r, action)
    return action


@njit(cache=True)
def rule_goalie(r, p):
    """:class:`RuleGoalie` ``r``'s primitive for points row ``p`` (after its odometry fix)."""
    if not complete(p, OWN):
        r.blind += 1
        if r.blind <= r.blind_hold:
            return r.last_action
        if r.has_pose and r.lost_after < r.blind <= r.lost_after + r.lost_drive:
            # Out of the goal: towards a point a metre into the field, by its own pose.
            forward, turn = steer_pws(to_robot((r.x, r.y, r.heading), (r.x + 1.0, r.y)), RETURN_CONE)
            return pws_primitive(forward, turn)
        return PWS_STOP
    r.blind = 0
    if not r.has_pose:
        return PWS_STOP
    x, y, heading = r.x, r.y, r.heading
    pose = (x, y, heading)
    has_ball = seen(p, BALL_X)
    ball = to_world(pose, (p[BALL_X], p[BALL_X + 1])) if has_ball else (math.nan, math.nan)
    _track(r, has_ball, ball)
    line_x = -HALF_LENGTH + r.line_offset
    # A ball close enough for a turning car's corners to sweep it; beside or behind it, or not.
    near = has_ball and hypot(ball[0] - x, ball[1] - y) < r.sweep_radius
    behind = near and ball[0] < x + r.clear_ahead
    if has_ball:
        speed = hypot(r.vx, r.vy)
        near = hypot(ball[0] - x, ball[1] - y) < r.clear_radius
        ahead = ball[0] > x + r.clear_ahead
        if r.clearing == 0 and speed < r.stopped_speed and near and ahead:
            r.clearing = r.clear_steps
        if r.clearing > 0:
            r.clearing -= 1
            if ball[0] > -HALF_LENGTH + r.clear_distance or ball[0] < x:
                r.clearing = 0  # cleared, or it got past the goalie: back to the line
            else:
                through = clearing_point(ball, r.clear_through)
                forward, turn = steer_pws(to_robot(pose, through), CLEAR_CONE)
                return _keep_off(forward, turn, pose, ball, near, behind)
    else:
        r.clearing = 0
    # Drawn out of its area (after a clearance, or pushed): drive back to its line first.
    home_y = clip(y, -HALF_GOAL, HALF_GOAL)
    if x - line_x > r.return_distance or line_x - x > r.back_distance or abs(y - home_y) > r.return_distance:
        goal = (line_x, home_y)
        if has_ball:
            goal = _round_ball(pose, goal, ball)
        forward, turn = steer_pws(to_robot(pose, goal), RETURN_CONE)
        return _keep_off(forward, turn, pose, ball, near, behind)
    # Along the line with the plate (left flank) to the field: heading -90 degrees.
    error = wrap(heading + math.pi / 2.0)
    if abs(error) > r.realign:
        return _keep_off(0.0, -1.0 if error > 0 else 1.0, pose, ball, near, behind)
    target_y = _target_y(r, has_ball, ball, line_x)
    dy = target_y - y
    # Facing -y, driving forward moves towards -y.
    forward = 0.0 if abs(dy) < r.deadband else -1.0 if dy > 0 else 1.0
    # Steer back onto the line: facing -y, turning left (CCW) heads towards +x.
    moving = forward if forward != 0.0 else 1.0  # (forward or 1.0)
    wanted = -math.pi / 2.0 + clip(r.line_gain * (line_x - x), -0.6, 0.6) * moving
    miss = wrap(wanted - heading)
    if forward == 0.0:
        turn = 0.0 if abs(error) < r.realign / 2 else clip(2.0 * miss)
    else:
        # Its gentlest turn on the move is an arc on one track (a smaller turn rounds to
        # none, and it drifted off its line unchecked): steer with it, or not at all.
        turn = 0.0 if abs(miss) < r.steer_tolerance else 1.0 if miss > 0 else -1.0
    return _keep_off(forward, turn * 0.6, pose, ball, near, behind)


@njit(cache=True)
def _keep_off(forward, turn, pose, ball, near, behind):
    """The primitive of ``(forward, turn)``, kept from knocking a ball within ``sweep_radius``
    (``near``) goalwards.

    Beside or behind the goalie (``behind``), any touch can only send the ball goalwards: it
    stops instead of turning on the spot or driving its body towards the ball. In front of
    it, a turn on the spot goes the way that meets the ball moving out of the goal: wherever
    the car's corners touch it, a turn at rate w pushes a ball at (dx, dy) from the car's
    centre along w x (dx, dy), towards the goal (-x) when w and dy have the same sign (seen
    in logged matches: a clearance begun with the ball at the plate swung the car's back
    corner into the ball and the ball into the goal)."""
    if near and behind:
        if forward == 0.0:
            return PWS_STOP
        c, s = math.cos(pose[2]), math.sin(pose[2])
        towards = (ball[0] - pose[0]) * c + (ball[1] - pose[1]) * s
        if towards * forward > 0.0:
            return PWS_STOP
    elif near and forward == 0.0 and turn * (ball[1] - pose[1]) > 0.0:
        turn = -turn
    return pws_primitive(forward, turn)


#: Width (m) of the corridor along the goalie's way back in which a ball counts as in its
#: path, and how far to the side of such a ball it passes.
RETURN_CORRIDOR, RETURN_WIDE = 0.35, 0.5
#: A ball behind the goalie's line (between it and the goal line) nearer than this along
#: the line (m) makes it hold its position instead of driving into the ball.
BEHIND_HOLD = 0.6


@njit(cache=True)
def _round_ball(pose, goal, ball):
    """Where to drive on the way back to ``goal`` (a point of the line): the point itself, or,
    when the ball lies in the way and nearer the goal line than the goalie, a point beside
    the ball on its field side."""
    x, y = pose[0], pose[1]
    dx, dy = goal[0] - x, goal[1] - y
    length = hypot(dx, dy)
    if length == 0.0 or ball[0] > x:
        return goal
    ux, uy = dx / length, dy / length
    bx, by = ball[0] - x, ball[1] - y
    along, across = bx * ux + by * uy, -bx * uy + by * ux
    if along <= 0.0 or along >= length + 0.2 or abs(across) >= RETURN_CORRIDOR:
        return goal
    # Pass on the field side of the ball: never between it and the goal line.
    nx, ny = (-uy, ux) if -uy >= 0.0 else (uy, -ux)
    return ball[0] + nx * RETURN_WIDE, ball[1] + ny * RETURN_WIDE


@njit(cache=True)
def _track(r, has_ball, ball):
    """The ball-velocity estimate from successive frames (smoothed), and the last ball."""
    a = r.velocity_smoothing
    if has_ball and r.has_last_ball:
        vx = (ball[0] - r.last_bx) * 30.0
        vy = (ball[1] - r.last_by) * 30.0
        r.vx, r.vy = a * vx + (1 - a) * r.vx, a * vy + (1 - a) * r.vy
    elif not has_ball:
        r.vx, r.vy = 0.0, 0.0
    r.has_last_ball, r.last_bx, r.last_by = has_ball, ball[0], ball[1]


@njit(cache=True)
def _target_y(r, has_ball, ball, line_x):
    if not has_ball:
        return 0.0
    bx, by = ball
    if bx < line_x and abs(by - r.y) < BEHIND_HOLD:
        # A ball between its line and the goal line, close by: driving along the line into
        # it could only knock it in. Hold the line where it is.
        return clip(r.y, -HALF_GOAL, HALF_GOAL)
    vx, vy = r.vx, r.vy
    if vx < -r.shot_speed and bx > line_x:
        target = by + vy * (line_x - bx) / vx
    elif bx > line_x + 1e-6:
        # On the segment from the goal centre to the ball, where it crosses the line.
        target = by * (line_x + HALF_LENGTH) / (bx + HALF_LENGTH)
    else:
        target = by
    return clip(target, -HALF_GOAL, HALF_GOAL)


#: Where the learning room writes the trained tables (``python -m robocup97.train``).
DATA = Path(__file__).resolve().parent / "data"
SHOOT_TABLE = "trackies_shoot.npz"
AVOID_TABLE = "trackies_avoid.npz"


def _table(name: str, state_space: str, data: Path) -> object | None:
    path = data / name
    if not path.is_file():
        return None
    from robocup97.learning.policy import load_table

    return load_table(path, state_space=state_space)


class Trackies(Team):
    """Osaka "Trackies": robot 0 the rule-based goalie, robots 1-4 learned attackers.

    Settings: ``goalie`` (:class:`GoalieRules`); ``data`` (folder of the Q-tables,
    default ``teams/data``) holding ``trackies_shoot.npz`` (state space ``"shooting"``);
    ``avoid_table``: the file name there of the shoot-and-avoid table (``"shoot_avoid"``)
    used while an opponent is in view (default ``trackies_avoid.npz``, the combined table
    of section 5 that the learning room ships: against the training world's goal keeper it
    scores 61.8 % of episodes to the shooter's 28.2 %, docs/learning.md), or None to shoot
    only, as in section 4; ``search_after``: seconds without the ball in view after which
    an attacker turns on the spot towards where it lost the ball until it sees it again
    (default :data:`SEARCH_AFTER`, L), or None for the tables alone (marked ``"no search"``).
    The default is the paper's 1997 configuration (both behaviours) and carries no mark;
    shooting only is marked ``"shooting only"``.
    Without a shooting table the attackers run :class:`StandInShooter` and the results
    say so.
    """

    name = "Trackies"
    #: What each robot plays (robots 0-4), for analyses such as :mod:`robocup97.study.forensics`.
    positions = ("goalie", "attacker", "attacker", "attacker", "attacker")
    colours = ((255, 255, 255), (200, 0, 0))

    def __init__(
        self,
        goalie: GoalieRules = GOALIE_RULES,
        data: str | Path = DATA,
        avoid_table: str | None = AVOID_TABLE,
        search_after: float | None = SEARCH_AFTER,
    ) -> None:
        if search_after is not None and not (
            isinstance(search_after, (int, float)) and 0.0 < search_after <= 60.0
        ):
            raise ValueError(
                f"Trackies: search_after must be seconds in (0, 60] or None, got {search_after!r}"
            )
        self.goalie_rules = goalie
        self.search_after = search_after
        data = Path(data)
        shoot = _table(SHOOT_TABLE, "shooting", data)
        avoid = None
        if shoot is not None and avoid_table is not None:
            avoid = _table(avoid_table, "shoot_avoid", data)
            if avoid is None and avoid_table != AVOID_TABLE:
                raise ValueError(f"Trackies: no shoot-and-avoid table {avoid_table!r} in {str(data)!r}")
        self.learned = shoot is not None
        self.avoids = avoid is not None
        self.goalie = RuleGoalie(goalie)
        self.goalie_eyes = eyes_for("blobs", (GOALIE,))
        frames = None if search_after is None else round(search_after / STEP_SECONDS)
        # The attackers' records, one row each, so that one compiled call decides for all four.
        self._rows, self._memory = np.zeros(4, ATTACKER_MEMORY), np.zeros((4, 2), MEMORY)
        self.attackers = [
            LearnedAttacker(shoot, avoid, frames, self._rows[k : k + 1], self._memory[k : k + 1])
            for k in range(4)
        ]

    def lineup(self) -> Lineup:
        return Lineup(self.name, (GOALIE,) + (ATTACKER,) * 4, ("blobs",) + ("state",) * 4)

    def reset(self, seed: int) -> None:
        rngs = np.random.default_rng(seed).spawn(5)
        self.goalie.restart()
        for attacker, rng in zip(self.attackers, rngs[1:], strict=True):
            attacker.reset(rng)

    def act(self, observations, infos):
        actions = [self.goalie.step(self.goalie_eyes.points(observations[:1]), infos[0])]
        if not self.learned:
            return actions + [
                a.act(o, i) for a, o, i in zip(self.attackers, observations[1:], infos[1:], strict=True)
            ]
        kickoffs = 0
        for k, info in enumerate(infos[1:]):
            if info.get("events") and kickoff_in(info):
                kickoffs |= 1 << k
        return actions + decide(self.attackers, self._rows, self._memory, observations[1:], kickoffs)

    @property
    def marks(self) -> tuple[str, ...]:
        if not self.learned:
            return ("stand-in attackers",)
        marks = () if self.avoids else ("shooting only",)
        return marks if self.search_after is not None else (*marks, "no search")
