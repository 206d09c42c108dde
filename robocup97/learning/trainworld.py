"""The fast training world: one PWS attacker, the ball, the walls and the goals, in numba.

Q-learning needs millions of 33 ms steps, which the pymunk match world cannot give in
minutes. This world is a compact re-implementation of the *same* bodies, built only
from the shared definitions:

* field, goals and walls from :class:`robocup97.field.FieldSpec` (the wall faces are
  :func:`robocup97.world.physics.wall_segments`, the very list pymunk is built from);
* ball size, rolling decay, rest speed and speed cap from :class:`~robocup97.field.BallSpec`;
* robot footprint, top speed, track, grip, plate from :class:`~robocup97.field.RobotSpec`;
* the substeps from :class:`~robocup97.field.World`; elasticities read off the shapes
  of a real :class:`~robocup97.world.physics.Physics`, so they cannot drift apart;
* the primitives from :data:`robocup97.world.drive.PWS_PRIMITIVES` and the tank-steering
  law of :class:`~robocup97.world.drive.DriveTable`.

What is approximate, and why it is good enough for learning to shoot:

* the robot's box is a capsule (two discs of the robot's half-width, spanning its
  length) plus the plate's pieces as thin segments, not pymunk's polygons;
* the robot follows the drive's target velocity with the same grip limits as pymunk's
  pivot and gear joints (linear acceleration <= grip, angular <= grip*track*m/I) but
  without a constraint solver;
* the ball bounces off walls and robot with pymunk's combined elasticities (products of
  the two shapes'); against the robot it also feels pymunk's combined Coulomb friction
  (so a turning plate drags it along), but its spin is not tracked; the robot is treated
  as much heavier than the ball (it gets the ball's momentum change scaled by the mass
  ratio).

A test (``tests/learning/test_transfer.py``) checks that a table learned here scores in
the full pymunk env.

World state arrays: ``robot`` is ``x, y, heading, vx, vy, omega`` and ``ball`` is
``x, y, vx, vy``, as in :class:`robocup97.world.snapshot.Snapshot`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from robocup97.field import ATTACKER, STEP_SECONDS, WORLD, RobotSpec, World
from robocup97.world.drive import PWS_PRIMITIVES
from robocup97.world.physics import BALL_TYPE, ROBOT_TYPE, WALL_TYPE, Physics, wall_segments

#: Outcome codes of :func:`world_step`.
PLAYING, GOAL_SCORED, OWN_GOAL = 0, 1, 2
#: How far in front of its goal line the training world's goal-keeping opponent stands (m, L).
KEEPER_DEPTH: float = 0.35


class TrainParams(NamedTuple):
    """Every number the numba world needs, derived from the shared specs by :func:`train_params`."""

    dt: float
    substeps: int
    half_length: float
    half_width: float
    goal_half_width: float
    goal_depth: float
    corner_panel: float
    ball_radius: float
    ball_decay: float
    ball_rest_speed: float
    ball_max_speed: float
    ball_robot_mass_ratio: float
    e_ball_wall: float
    e_ball_robot: float
    mu_ball_robot: float
    robot_core: float
    robot_half_width: float
    robot_max_speed: float
    robot_track: float
    robot_grip: float
    robot_turn_grip: float
    plate_half_thickness: float
    #: The plate's pieces ``(K, 4)`` as centre lines in the robot frame: ax, ay, bx, by
    #: (:meth:`robocup97.field.RobotSpec.plate_segments`).
    plate: np.ndarray
    #: Wall faces ``(K, 4)``: ax, ay, bx, by.
    walls: np.ndarray
    #: ``(9, 2)`` left/right motor commands of the primitives.
    primitives: np.ndarray


def train_params(robot: RobotSpec = ATTACKER, world: World = WORLD) -> TrainParams:
    """The training world's numbers for ``robot`` in ``world``."""
    field, ball = world.field, world.ball
    probe = Physics((robot,), world)
    elasticity = {shape.collision_type: shape.elasticity for shape in probe.space.shapes}
    friction = {shape.collision_type: shape.friction for shape in probe.space.shapes}
    moment = robot.mass * (robot.length**2 + robot.width**2) / 12.0  # pymunk.moment_for_box
    return TrainParams(
        dt=STEP_SECONDS / world.substeps,
        substeps=world.substeps,
        half_length=field.half_length,
        half_width=field.half_width,
        goal_half_width=field.goal_width / 2.0,
        goal_depth=field.goal_depth,
        corner_panel=field.corner_panel,
        ball_radius=ball.radius,
        ball_decay=math.exp(-ball.rolling_decay * STEP_SECONDS),
        ball_rest_speed=ball.rest_speed,
        ball_max_speed=ball.max_speed,
        ball_robot_mass_ratio=ball.mass / robot.mass,
        e_ball_wall=elasticity[BALL_TYPE] * elasticity[WALL_TYPE],
        e_ball_robot=elasticity[BALL_TYPE] * elasticity[ROBOT_TYPE],
        mu_ball_robot=friction[BALL_TYPE] * friction[ROBOT_TYPE],
        robot_core=max(robot.length - robot.width, 0.0) / 2.0,
        robot_half_width=robot.width / 2.0,
        robot_max_speed=robot.max_speed,
        robot_track=robot.track,
        robot_grip=robot.grip,
        robot_turn_grip=robot.mass * robot.grip * robot.track / moment,
        plate_half_thickness=robot.plate_thickness / 2.0,
        plate=np.array(robot.plate_segments(), dtype=np.float64).reshape(-1, 4),
        walls=np.array([(a[0], a[1], b[0], b[1]) for a, b in wall_segments(field)], dtype=np.float64),
        primitives=np.ascontiguousarray(PWS_PRIMITIVES, dtype=np.float64),
    )


@njit(cache=True)
def _closest_on_segment(px, py, ax, ay, bx, by):
    ex, ey = bx - ax, by - ay
    length2 = ex * ex + ey * ey
    t = 0.0
    if length2 > 0.0:
        t = ((px - ax) * ex + (py - ay) * ey) / length2
        t = min(max(t, 0.0), 1.0)
    return ax + t * ex, ay + t * ey


@njit(cache=True)
def _wall_contact(px, py, radius, p):
    """Deepest wall penetration of a disc: (depth, nx, ny) with n pointing into the field."""
    depth, nx, ny = 0.0, 0.0, 0.0
    if inside_walls(px, py, radius, p):
        return depth, nx, ny  # clear of every wall: the common case, skip the faces
    walls = p.walls
    for k in range(walls.shape[0]):
        cx, cy = _closest_on_segment(px, py, walls[k, 0], walls[k, 1], walls[k, 2], walls[k, 3])
        dx, dy = px - cx, py - cy
        dist = math.sqrt(dx * dx + dy * dy)
        if dist < radius and radius - dist > depth and dist > 1e-12:
            depth, nx, ny = radius - dist, dx / dist, dy / dist
    return depth, nx, ny


@njit(cache=True)
def inside_walls(x: float, y: float, margin: float, p: TrainParams) -> bool:
    """True where a disc of radius ``margin`` at (x, y) is clear of every wall (field or goal box)."""
    hl, hw = p.half_length, p.half_width
    in_field = (
        abs(x) <= hl - margin
        and abs(y) <= hw - margin
        and abs(x) + abs(y) <= hl + hw - p.corner_panel - margin * math.sqrt(2.0)
    )
    return in_field


@njit(cache=True)
def _robot_walls(robot, p):
    """Push the robot's capsule out of the walls and stop its motion into them."""
    for end in (-1.0, 1.0):
        for _ in range(2):
            c, s = math.cos(robot[2]), math.sin(robot[2])
            px, py = robot[0] + end * p.robot_core * c, robot[1] + end * p.robot_core * s
            depth, nx, ny = _wall_contact(px, py, p.robot_half_width, p)
            if depth <= 0.0:
                break
            robot[0] += depth * nx
            robot[1] += depth * ny
            vn = robot[3] * nx + robot[4] * ny
            if vn < 0.0:
                robot[3] -= vn * nx
                robot[4] -= vn * ny


@njit(cache=True)
def _ball_robot(robot, ball, p):
    """Ball against the robot's capsule and plate; True if they touched."""
    c, s = math.cos(robot[2]), math.sin(robot[2])
    rb = p.ball_radius
    # Capsule core segment.
    ax, ay = robot[0] - p.robot_core * c, robot[1] - p.robot_core * s
    bx, by = robot[0] + p.robot_core * c, robot[1] + p.robot_core * s
    qx, qy = _closest_on_segment(ball[0], ball[1], ax, ay, bx, by)
    reach = rb + p.robot_half_width
    d1 = math.hypot(ball[0] - qx, ball[1] - qy) - reach
    # The plate's pieces (thin segments): the deepest contact of all wins.
    plate, thick = p.plate, rb + p.plate_half_thickness
    for k in range(plate.shape[0]):
        ax, ay = robot[0] + plate[k, 0] * c - plate[k, 1] * s, robot[1] + plate[k, 0] * s + plate[k, 1] * c
        bx, by = robot[0] + plate[k, 2] * c - plate[k, 3] * s, robot[1] + plate[k, 2] * s + plate[k, 3] * c
        wx, wy = _closest_on_segment(ball[0], ball[1], ax, ay, bx, by)
        d2 = math.hypot(ball[0] - wx, ball[1] - wy) - thick
        if d2 < d1:
            qx, qy, d1, reach = wx, wy, d2, thick
    if d1 >= 0.0:
        return False
    depth = -d1
    dx, dy = ball[0] - qx, ball[1] - qy
    dist = math.hypot(dx, dy)
    if dist < 1e-12:
        nx, ny = c, s
    else:
        nx, ny = dx / dist, dy / dist
    ball[0] += depth * nx
    ball[1] += depth * ny
    # Velocity of the robot's surface at the contact point.
    cx, cy = ball[0] - reach * nx, ball[1] - reach * ny
    vpx = robot[3] - robot[5] * (cy - robot[1])
    vpy = robot[4] + robot[5] * (cx - robot[0])
    vn = (ball[2] - vpx) * nx + (ball[3] - vpy) * ny
    if vn < 0.0:
        impulse = -(1.0 + p.e_ball_robot) * vn
        # Coulomb friction along the surface: it drags the ball with a turning plate.
        # A rolling ball (disc moment m r^2 / 2, as pymunk's) takes a third of the slip
        # as linear velocity, capped by mu times the normal impulse.
        tx, ty = -ny, nx
        vt = (ball[2] - vpx) * tx + (ball[3] - vpy) * ty
        dvt = -math.copysign(min(abs(vt) / 3.0, p.mu_ball_robot * impulse), vt)
        ball[2] += impulse * nx + dvt * tx
        ball[3] += impulse * ny + dvt * ty
        robot[3] -= p.ball_robot_mass_ratio * (impulse * nx + dvt * tx)
        robot[4] -= p.ball_robot_mass_ratio * (impulse * ny + dvt * ty)
    return True


@njit(cache=True)
def _ball_walls(ball, p):
    depth, nx, ny = _wall_contact(ball[0], ball[1], p.ball_radius, p)
    if depth > 0.0:
        ball[0] += depth * nx
        ball[1] += depth * ny
        vn = ball[2] * nx + ball[3] * ny
        if vn < 0.0:
            ball[2] -= (1.0 + p.e_ball_wall) * vn * nx
            ball[3] -= (1.0 + p.e_ball_wall) * vn * ny


@njit(cache=True)
def _robots_touch(robot, other, p):
    """Push ``robot``'s capsule out of ``other``'s (which does not give way); True if they touched."""
    touched = False
    co, so = math.cos(other[2]), math.sin(other[2])
    ax, ay = other[0] - p.robot_core * co, other[1] - p.robot_core * so
    bx, by = other[0] + p.robot_core * co, other[1] + p.robot_core * so
    reach = 2.0 * p.robot_half_width
    for end in (-1.0, 1.0):
        c, s = math.cos(robot[2]), math.sin(robot[2])
        px, py = robot[0] + end * p.robot_core * c, robot[1] + end * p.robot_core * s
        qx, qy = _closest_on_segment(px, py, ax, ay, bx, by)
        dx, dy = px - qx, py - qy
        dist = math.hypot(dx, dy)
        if dist < reach and dist > 1e-12:
            touched = True
            nx, ny = dx / dist, dy / dist
            robot[0] += (reach - dist) * nx
            robot[1] += (reach - dist) * ny
            vn = robot[3] * nx + robot[4] * ny
            if vn < 0.0:
                robot[3] -= vn * nx
                robot[4] -= vn * ny
    return touched


@njit(cache=True)
def _advance(robot, ball, opponent, with_opponent, primitive, target_sign, p):
    """One control step; returns (outcome, robot touched the opponent)."""
    left = p.primitives[primitive, 0] * p.robot_max_speed
    right = p.primitives[primitive, 1] * p.robot_max_speed
    forward = 0.5 * (left + right)
    turn = (right - left) / p.robot_track
    dt = p.dt
    dv_max, dw_max = p.robot_grip * dt, p.robot_turn_grip * dt
    touched = False
    for _ in range(p.substeps):
        c, s = math.cos(robot[2]), math.sin(robot[2])
        dvx, dvy = forward * c - robot[3], forward * s - robot[4]
        dv = math.hypot(dvx, dvy)
        if dv > dv_max:
            dvx, dvy = dvx * dv_max / dv, dvy * dv_max / dv
        robot[3] += dvx
        robot[4] += dvy
        robot[5] += min(max(turn - robot[5], -dw_max), dw_max)
        robot[0] += robot[3] * dt
        robot[1] += robot[4] * dt
        robot[2] += robot[5] * dt
        if with_opponent:
            opponent[0] += opponent[3] * dt
            opponent[1] += opponent[4] * dt
            if _robots_touch(robot, opponent, p):
                touched = True
        _robot_walls(robot, p)
        ball[0] += ball[2] * dt
        ball[1] += ball[3] * dt
        _ball_robot(robot, ball, p)
        if with_opponent:
            _ball_robot(opponent, ball, p)
        _ball_walls(ball, p)
    robot[2] = (robot[2] + math.pi) % (2.0 * math.pi) - math.pi
    # Rolling resistance and speed cap once per control step, as physics.Physics does.
    speed = math.hypot(ball[2], ball[3]) * p.ball_decay
    if speed < p.ball_rest_speed:
        ball[2] = 0.0
        ball[3] = 0.0
    else:
        scale = p.ball_decay * min(1.0, p.ball_max_speed / speed)
        ball[2] *= scale
        ball[3] *= scale
    # The episode ends when the ball's centre enters the goal mouth. The referee's goal
    # (whole ball over the line) follows a few frames later, but the camera loses a
    # ball behind the goal line at once; ending here credits the reward to the push
    # that scored, not to a "ball unseen, goal large" state that also means "ball lost
    # behind me" (perceptual aliasing the robot would otherwise learn to seek).
    if abs(ball[0]) > p.half_length and abs(ball[1]) < p.goal_half_width:
        return (GOAL_SCORED if ball[0] * target_sign > 0.0 else OWN_GOAL), touched
    return PLAYING, touched


@njit(cache=True)
def world_step(
    robot: np.ndarray, ball: np.ndarray, primitive: int, target_sign: float, p: TrainParams
) -> int:
    """Advance one 33 ms control step holding ``primitive``; returns PLAYING/GOAL_SCORED/OWN_GOAL.

    ``target_sign`` is +1 when the robot attacks the goal at +x (yellow), -1 for blue.
    A goal is the ball's centre entering the mouth (see the comment in :func:`_advance`).
    """
    outcome, _ = _advance(robot, ball, robot, False, primitive, target_sign, p)
    return outcome


@njit(cache=True)
def world_step_keeper(
    robot: np.ndarray,
    ball: np.ndarray,
    keeper: np.ndarray,
    primitive: int,
    target_sign: float,
    skill: float,
    p: TrainParams,
) -> tuple[int, bool]:
    """:func:`world_step` with a goal-keeping opponent; returns (outcome, robot touched the keeper).

    The keeper (a default attacker body) guards the goal the robot attacks: it stands
    :data:`KEEPER_DEPTH` in front of the goal line, turned along it, and drives along
    its line towards where the line from the ball to the goal centre crosses it, at ``skill`` (0..1) of
    the robot top speed; skill 0 is a keeper that never moves. It is driven, not pushed
    (it does not give way to the learner, like a goalie holding its line).
    """
    limit = p.goal_half_width - p.robot_half_width
    # The point of the keeper's line on the way from the ball to the goal centre.
    to_line = max(p.half_length - target_sign * ball[0], KEEPER_DEPTH)
    aim = min(max(ball[1] * KEEPER_DEPTH / to_line, -limit), limit)
    speed = skill * p.robot_max_speed
    # Proportional approach (gain 4/s) capped at the skill's speed: a smooth, beatable keeper.
    vy = min(max(4.0 * (aim - keeper[1]), -speed), speed)
    keeper[0] = target_sign * (p.half_length - KEEPER_DEPTH)
    keeper[2] = 0.5 * math.pi
    keeper[3] = 0.0
    keeper[4] = vy
    keeper[5] = 0.0
    return _advance(robot, ball, keeper, True, primitive, target_sign, p)


@njit(cache=True)
def place_uniform(robot: np.ndarray, ball: np.ndarray, p: TrainParams, rng: np.random.Generator) -> None:
    """Robot pose and ball position uniformly over the field, clear of walls and of each other."""
    robot_reach = p.robot_core + p.robot_half_width + p.plate_half_thickness * 2.0
    while True:
        x = (2.0 * rng.random() - 1.0) * p.half_length
        y = (2.0 * rng.random() - 1.0) * p.half_width
        if inside_walls(x, y, robot_reach, p):
            break
    robot[0], robot[1] = x, y
    robot[2] = (2.0 * rng.random() - 1.0) * math.pi
    robot[3] = robot[4] = robot[5] = 0.0
    # Keep the ball clear of the robot's enclosing circle (plate included).
    clear = robot_reach + p.ball_radius
    while True:
        bx = (2.0 * rng.random() - 1.0) * p.half_length
        by = (2.0 * rng.random() - 1.0) * p.half_width
        if inside_walls(bx, by, p.ball_radius, p) and math.hypot(bx - x, by - y) > clear:
            break
    ball[0], ball[1], ball[2], ball[3] = bx, by, 0.0, 0.0
