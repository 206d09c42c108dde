"""UTTORI United (Utsunomiya Univ., Toyo Univ., RIKEN; RoboCup-97): omnidirectional positional play.

Known (``shared/design/FACTS.md``, opponents): the Engineering Challenge Award for
omnidirectional driving mechanisms (``HOLONOMIC``). Their strategy is not documented
(**L**). They lost 0-1 to the Trackies in an exhibition match.

Ours (assumptions, all of it): the robots keep a pose estimate (odometry from their own
commands, fixed whenever a goal's two posts are in view) and play positions, which an
omnidirectional drive makes cheap, since a robot can face the ball while it moves
anywhere. A keeper (with a mirror, like every goalie here) strafes along its line
predicting shots; two defenders hold zones in
their own half and engage only a ball that enters them; two attackers *orbit*: they
strafe round the ball to the point behind it on the line to the goal, facing the ball
all the while, then push through it. Vision: a remote brain with a radio video link like
the Trackies' (``REMOTE``, L: the Japanese 1997 teams we know of worked that way).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.calibration import team_defaults
from robocup97.field import CAR, Drive, Role, VisionLink
from robocup97.kit.actions import holonomic, holonomic_actions
from robocup97.kit.brains import Brain, BrainTeam, check_setting, holonomic_turn_begins, holonomic_turn_ends
from robocup97.kit.geometry import HALF_LENGTH, bearing, clip, distance, hypot, to_robot, to_world
from robocup97.kit.keeper import HolonomicKeeper, KeeperSettings, holonomic_keeper
from robocup97.kit.sightings import BALL_X, seen
from robocup97.kit.skills import attack_point, same_view, stalled
from robocup97.knobs import Knob
from robocup97.lineup import Lineup

jitcache.guard(__file__)

#: The settings :mod:`robocup97.calibration` may fit (``python -m robocup97.study.calibrate``).
KNOBS = (
    Knob("speed", 0.4, 1.0, 0.8, "of top speed", "the speed UTTORI's omnidirectional drives run at"),
    Knob(
        "zone_radius", 0.6, 2.0, 1.3, "m",
        "how far a UTTORI zone defender leaves its spot to engage the ball",
    ),
)  # fmt: skip
#: Their defaults: the shipped calibration's values, else the priors.
DEFAULTS = team_defaults(__name__, KNOBS)

#: An omnidirectional-drive robot watched over a radio video link (body numbers as the generic car's, L).
UTTORI_ROBOT = dataclasses.replace(CAR, drive=Drive.HOLONOMIC, vision=VisionLink.REMOTE)
UTTORI_KEEPER = dataclasses.replace(UTTORI_ROBOT, role=Role.GOALIE)
UTTORI_KEEPER_SETTINGS = KeeperSettings()

ORBITER = 6
#: A stalled orbiter (its view unchanged this many frames while it moves: 1.5 s) backs off
#: for BACKOFF_FRAMES (0.5 s) (L).
STALL_FRAMES, BACKOFF_FRAMES = 45, 15


class Orbiter(Brain):
    """Attacker (or a defender with a ``zone``): strafe to the point ``offset`` m behind the
    ball on the goal line through it, facing the ball, then push through at ``speed``.

    With a ``zone`` ((x, y) in the attacking frame, radius m) it engages only a ball
    inside the zone and otherwise returns to the zone's centre, facing the ball. A stalled
    orbiter backs off (:func:`orbiter`).
    """

    kind = ORBITER
    fields = (
        ("speed", np.float64),
        ("offset", np.float64),
        ("has_zone", np.bool_),
        ("zone_x", np.float64),
        ("zone_y", np.float64),
        ("zone_r", np.float64),
        ("stall_frames", np.int64),
        ("backoff_frames", np.int64),
        ("still", np.int64),
        ("backing", np.int64),
        ("last_view", np.float64, (4,)),
    )

    def __init__(
        self,
        speed: float,
        offset: float = 0.4,
        zone: tuple[float, float, float] | None = None,
    ) -> None:
        self.body = UTTORI_ROBOT
        self.speed, self.offset, self.zone = speed, offset, zone

    def reset(self, row: np.void, rng: np.random.Generator) -> None:
        super().reset(row, rng)
        row["speed"], row["offset"] = self.speed, self.offset
        row["stall_frames"], row["backoff_frames"] = STALL_FRAMES, BACKOFF_FRAMES
        row["last_view"] = np.nan
        if self.zone is not None:
            row["has_zone"] = True
            row["zone_x"], row["zone_y"], row["zone_r"] = self.zone


@njit(cache=True)
def _move(r, target, face):
    d = distance(target)
    if d == 0.0:
        d = 1.0
    near = 2.5 * d
    scale = (near if near < 1.0 else 1.0) * r.speed / d  # min(1.0, 2.5 d): slow down close in
    return holonomic(target[0] * scale, target[1] * scale, clip(2.0 * face))


@njit(cache=True)
def orbiter(r, p):
    """:class:`Orbiter` ``r``'s command for points row ``p`` (after its odometry fix): its
    orbit, unless it is stalled (its view unchanged for ``stall_frames`` while it moves, as
    when two robots' corners lock as one turns): then it backs straight off."""
    if r.backing > 0:
        r.backing -= 1
        same_view(r, p)
        return holonomic(-r.speed, 0.0, 0.0)
    action = _orbit(r, p)
    if stalled(r, p, abs(action[0]) + abs(action[1]) + abs(action[2]) > 0.0):
        r.backing = r.backoff_frames
    return action


@njit(cache=True)
def _orbit(r, p):
    pose = (r.x, r.y, r.heading)
    if not seen(p, BALL_X):
        if r.has_pose and r.has_zone:
            return _move(r, to_robot(pose, (r.zone_x, r.zone_y)), 0.8)
        return holonomic(0.0, 0.0, 0.8)
    ball = (p[BALL_X], p[BALL_X + 1])
    if not r.has_pose:  # no pose yet: plain egocentric attack
        return _move(r, attack_point(p, r.offset, 0.3), bearing(ball))
    bx, by = to_world(pose, ball)
    if r.has_zone and hypot(bx - r.zone_x, by - r.zone_y) > r.zone_r:
        return _move(r, to_robot(pose, (r.zone_x, r.zone_y)), bearing(ball))
    gx, gy = HALF_LENGTH - bx, -by
    g = hypot(gx, gy)
    if g == 0.0:
        g = 1.0
    ux, uy = gx / g, gy / g
    # Where the robot stands along and across the ball-to-goal line.
    rx, ry = pose[0] - bx, pose[1] - by
    along, across = rx * ux + ry * uy, -rx * uy + ry * ux
    if along < -0.5 * r.offset and abs(across) < 0.25:
        # Behind the ball and on the line: push through it towards the goal.
        return _move(r, to_robot(pose, (bx + ux * 0.3, by + uy * 0.3)), bearing(ball))
    # Orbit: go to the point behind the ball, passing wide of it when on the wrong side.
    side = 1.0 if across >= 0 else -1.0
    wide = r.offset if along > -0.5 * r.offset else 0.0
    px = bx - ux * r.offset - uy * side * wide
    py = by - uy * r.offset + ux * side * wide
    return _move(r, to_robot(pose, (px, py)), bearing(ball))


@njit(cache=True)
def _think(points, rows, think, actions):
    """The team's step (see :class:`~robocup97.kit.brains.BrainTeam`)."""
    for k in range(rows.shape[0]):
        r, p = rows[k], points[k]
        if holonomic_turn_begins(r, p, think):
            actions[k] = orbiter(r, p) if r.kind == ORBITER else holonomic_keeper(r, p)
        holonomic_turn_ends(r, actions[k])
    return False, holonomic_actions(actions)


class UttoriUnited(BrainTeam):
    """Robot 0 keeper, robots 1-2 zone defenders, robots 3-4 orbiting attackers.

    Strength settings: ``speed`` (fraction of top speed), ``zone_radius`` (m, how far a
    defender leaves its spot), ``keeper`` (:class:`KeeperSettings`), ``think_every``.
    The defaults of ``speed`` and ``zone_radius`` are the shipped calibration's
    (:mod:`robocup97.calibration`).
    """

    name = "UTTORI United"
    knobs = KNOBS
    positions = ("keeper", "defender", "defender", "attacker", "attacker")
    colours = ((255, 140, 0), (0, 0, 128))
    holonomic = True
    kernel = staticmethod(_think)

    def __init__(
        self,
        speed: float = DEFAULTS["speed"],
        zone_radius: float = DEFAULTS["zone_radius"],
        keeper: KeeperSettings = UTTORI_KEEPER_SETTINGS,
        think_every: int = 1,
    ) -> None:
        check_setting(self.name, "speed", speed, 0.05, 1.0)
        check_setting(self.name, "zone_radius", zone_radius, 0.0, 5.0)
        self.speed, self.zone_radius, self.keeper = speed, zone_radius, keeper
        super().__init__(think_every)

    def lineup(self) -> Lineup:
        return Lineup(self.name, (UTTORI_KEEPER,) + (UTTORI_ROBOT,) * 4, (self.observation,) * 5)

    def make_brains(self) -> list[Brain]:
        spots = ((-2.4, 0.9), (-2.4, -0.9))
        return [
            HolonomicKeeper(UTTORI_KEEPER, self.keeper),
            *(Orbiter(self.speed, zone=(x, y, self.zone_radius)) for x, y in spots),
            Orbiter(self.speed),
            Orbiter(self.speed),
        ]
