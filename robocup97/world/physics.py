"""The pymunk world: walls, goal boxes, the ball and the robots, stepped deterministically.

Determinism rests on pymunk's own guarantees (RELIABILITY.md): bodies and shapes are
added in one fixed order, every step uses the same substeps and dt, and the solver
settings never change. Nothing here draws random numbers.

Ground contact is modelled the way tank-steered cars behave: each robot is tied to an
invisible kinematic *control body* by a pivot joint (linear grip) and a gear joint
(turning grip) whose forces are capped by the tyres' grip. Setting the control body's
velocity to the drive's target makes the robot follow it without sliding sideways,
while a harder push than the grip allows still shoves it.
"""

from __future__ import annotations

import math

import numpy as np
import pymunk
import pymunk.batch as batch
from numba import njit

from robocup97 import jitcache
from robocup97.field import STEP_SECONDS, WORLD, FieldSpec, RobotSpec, World
from robocup97.world.drive import DriveTable, target_velocity

# The velocity kernel inlines the drive's target_velocity.
jitcache.guard(__file__)

BALL_TYPE, ROBOT_TYPE, WALL_TYPE = 1, 2, 3
_NO_ROBOT = -1
_Fields = batch.BodyFields
#: Everything read back after a step, and what is written before one, in one batch call
#: each (pymunk.batch), instead of ~60 attribute accesses a step.
_READ = _Fields.BODY_ID | _Fields.POSITION | _Fields.ANGLE | _Fields.VELOCITY | _Fields.ANGULAR_VELOCITY
_WRITE = _Fields.VELOCITY | _Fields.ANGULAR_VELOCITY


def wall_segments(field: FieldSpec) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """Inner faces of every wall as (a, b) pairs: field walls, corner panels, goal boxes.

    The end walls leave a mouth of ``goal_width`` open; behind each mouth a goal box of
    ``goal_depth`` has two side walls and a back wall.
    """
    outline = field.wall_outline()
    hl, gw = field.half_length, field.goal_width / 2.0
    faces = []
    for a, b in zip(outline, outline[1:] + outline[:1]):
        if a[0] == b[0] and abs(a[0]) == hl:  # an end wall: split it at the goal mouth
            lo, hi = sorted((a[1], b[1]))
            faces += [((a[0], lo), (a[0], -gw)), ((a[0], gw), (a[0], hi))]
        else:
            faces.append((a, b))
    for sign in (-1, 1):
        line, back = sign * hl, sign * (hl + field.goal_depth)
        faces += [((line, -gw), (back, -gw)), ((back, -gw), (back, gw)), ((back, gw), (line, gw))]
    return faces


def inside_field(field: FieldSpec, x: np.ndarray, y: np.ndarray, margin: np.ndarray) -> np.ndarray:
    """True where a point keeps ``margin`` from the walls (field or goal box interior)."""
    hl, hw, gw = field.half_length, field.half_width, field.goal_width / 2.0
    # The corner panels cut the corners: |x| + |y| <= hl + hw - c, tightened by margin*sqrt2.
    in_field = (
        (np.abs(x) <= hl - margin)
        & (np.abs(y) <= hw - margin)
        & (np.abs(x) + np.abs(y) <= hl + hw - field.corner_panel - margin * math.sqrt(2.0))
    )
    in_goal = (np.abs(x) <= hl + field.goal_depth - margin) & (np.abs(y) <= gw - margin)
    return in_field | in_goal


class Physics:
    """The pymunk space of one match, with numpy views of its bodies after every step."""

    def __init__(self, specs: tuple[RobotSpec, ...], world: World = WORLD) -> None:
        self.world = world
        self.specs = specs
        self.drive = DriveTable(specs)
        self.space = pymunk.Space()
        self.space.iterations = world.iterations
        self._dt = STEP_SECONDS / world.substeps
        self._build_walls(world.field)
        self.ball_body = self._build_ball()
        self.bodies: list[pymunk.Body] = []
        self.controls: list[pymunk.Body] = []
        for index, spec in enumerate(specs):
            self._build_robot(index, spec)
        #: Robot index of the last robot to start touching the ball, or -1.
        self.last_touch = _NO_ROBOT
        #: 1 for each robot that started touching the ball during the current step: a robot
        #: whose body, plate or wing already touches the ball does not start a new touch with
        #: another piece, and a ball that parts and meets the robot again within one 33 ms
        #: step (between substeps) is one touch, as a camera or a referee would see it.
        self.touches = np.zeros(len(specs), dtype=np.int64)
        self._in_contact = np.zeros(len(specs), dtype=np.int64)  # pieces touching the ball
        self.space.on_collision(
            BALL_TYPE, ROBOT_TYPE, begin=self._on_ball_touch, separate=self._on_ball_parted
        )
        self.robots = np.zeros((len(specs), 6))
        self.ball = np.zeros(4)
        self._decay = math.exp(-world.ball.rolling_decay * STEP_SECONDS)
        self._setup_batches()
        self.read()

    # --- construction -------------------------------------------------------------------

    def _build_walls(self, field: FieldSpec) -> None:
        radius = field.wall_thickness / 2.0
        static = self.space.static_body
        shapes = []
        for (ax, ay), (bx, by) in wall_segments(field):
            # Offset each face outward by the radius so its inner face lies on the wall.
            length = math.hypot(bx - ax, by - ay)
            nx, ny = (by - ay) / length, -(bx - ax) / length  # right-hand normal
            probe_x, probe_y = (ax + bx) / 2 + nx * 1e-3, (ay + by) / 2 + ny * 1e-3
            if inside_field(field, np.array([probe_x]), np.array([probe_y]), np.array([0.0]))[0]:
                nx, ny = -nx, -ny
            a = (ax + nx * radius, ay + ny * radius)
            b = (bx + nx * radius, by + ny * radius)
            seg = pymunk.Segment(static, a, b, radius)
            seg.elasticity, seg.friction, seg.collision_type = 0.5, 0.6, WALL_TYPE
            shapes.append(seg)
        self.space.add(*shapes)

    def _build_ball(self) -> pymunk.Body:
        spec = self.world.ball
        body = pymunk.Body(spec.mass, pymunk.moment_for_circle(spec.mass, 0, spec.radius))
        shape = pymunk.Circle(body, spec.radius)
        shape.elasticity, shape.friction, shape.collision_type = spec.elasticity, spec.friction, BALL_TYPE
        self.space.add(body, shape)
        return body

    def _build_robot(self, index: int, spec: RobotSpec) -> None:
        body = pymunk.Body(spec.mass, pymunk.moment_for_box(spec.mass, (spec.length, spec.width)))
        hull = pymunk.Poly.create_box(body, (spec.length, spec.width))
        shapes = [hull] + [pymunk.Poly(body, piece) for piece in spec.plate_pieces()]
        for shape in shapes:
            shape.elasticity, shape.friction, shape.collision_type = 0.2, 0.7, ROBOT_TYPE
            shape.robot_index = index
        control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        grip = pymunk.PivotJoint(control, body, (0, 0), (0, 0))
        grip.max_bias, grip.max_force = 0.0, spec.mass * spec.grip
        turn = pymunk.GearJoint(control, body, 0.0, 1.0)
        turn.max_bias, turn.max_force = 0.0, spec.mass * spec.grip * spec.track
        self.space.add(body, *shapes, control, grip, turn)
        self.bodies.append(body)
        self.controls.append(control)

    def _on_ball_touch(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        robot = arbiter.shapes[1].robot_index
        self._in_contact[robot] += 1
        if self._in_contact[robot] == 1:
            self.last_touch = robot
            self.touches[robot] = 1

    def _on_ball_parted(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        robot = arbiter.shapes[1].robot_index
        self._in_contact[robot] = max(self._in_contact[robot] - 1, 0)

    # --- placement ----------------------------------------------------------------------

    def place_robot(self, index: int, x: float, y: float, heading: float) -> None:
        """Put a robot at rest at a pose (used by kick-offs and restarts)."""
        body, control = self.bodies[index], self.controls[index]
        body.position, body.angle = (x, y), heading
        body.velocity, body.angular_velocity = (0.0, 0.0), 0.0
        control.position, control.angle = (x, y), heading
        control.velocity, control.angular_velocity = (0.0, 0.0), 0.0
        self.space.reindex_shapes_for_body(body)
        self.read()

    def place_ball(self, x: float, y: float, vx: float = 0.0, vy: float = 0.0) -> None:
        """Put the ball at a point, at rest or rolling with velocity (vx, vy) (m/s)."""
        self.ball_body.position = (x, y)
        self.ball_body.velocity = (vx, vy)
        self.ball_body.angular_velocity = 0.0
        self.space.reindex_shapes_for_body(self.ball_body)
        self.read()

    # --- batched state exchange ------------------------------------------------------------

    def _setup_batches(self) -> None:
        """Find each body's row in pymunk's native body order, the field columns, and bind
        the native calls of the exchange (one read and one write a step)."""
        self._read_buffer = batch.Buffer()
        batch.get_space_bodies(self.space, _READ, self._read_buffer)
        self._ids = np.frombuffer(self._read_buffer.int_buf(), dtype=np.uintp).copy()
        row = {int(body_id): k for k, body_id in enumerate(self._ids)}
        self._ball_row = row[self.ball_body.id]
        self._robot_rows = np.array([row[b.id] for b in self.bodies], dtype=np.intp)
        self._control_rows = np.array([row[b.id] for b in self.controls], dtype=np.intp)
        layout = batch.get_body_layout(_READ)
        self._stride = layout.float_stride
        px, _ = layout[_Fields.POSITION]
        angle, _ = layout[_Fields.ANGLE]
        vel, _ = layout[_Fields.VELOCITY]
        omega, _ = layout[_Fields.ANGULAR_VELOCITY]
        #: Columns of a read record giving x, y, heading, vx, vy, omega (snapshot order).
        self._robot_columns = np.array([px, px + 1, angle, vel, vel + 1, omega])
        self._ball_columns = np.array([px, px + 1, vel, vel + 1])
        self._velocity_columns = np.array([vel, vel + 1, omega])
        write = batch.get_body_layout(_WRITE)
        wv, _ = write[_Fields.VELOCITY]
        wo, _ = write[_Fields.ANGULAR_VELOCITY]
        self._write_order = np.argsort([wv, wv + 1, wo])
        self._velocities = np.zeros((len(self._ids), write.float_stride))
        self._write_buffer = batch.Buffer()
        self._write_buffer.set_float_buf(self._velocities)
        # What the velocity kernel reads besides the step's commands and bodies, as three
        # arrays (a compiled call's cost grows with its arguments: 15 of them cost ~3 us more):
        # each robot's drive (PWS flag, max speed, track, max turn rate), the ball's rolling
        # (decay a step, rest speed, top speed), and the records' layout (see _prepare_velocities).
        d, ball = self.drive, self.world.ball
        drive = [d.is_pws, d.max_speed, d.track, d.max_turn_rate]
        self._drive_table = np.column_stack(drive).astype(np.float64)
        self._rolling = np.array([self._decay, ball.rest_speed, ball.max_speed])
        self._layout = np.concatenate(
            [self._velocity_columns, self._write_order, [self._ball_row], self._control_rows]
        ).astype(np.intp)
        # pymunk.batch's get/set and Space.step, each a native call bound once: their Python
        # wrappers build a request struct a call, and Space.step's bookkeeping (bodies added
        # or removed inside a step, new bodies' mass checks) has nothing to do in a space
        # that never changes after it is built (measured: 5.2 us -> 1.8 us a write, 2.5 us
        # less a substep). The same C functions run on the same data: the same results.
        self._space_ptr = self.space._space
        self._get_request = _request(_READ, self._read_buffer)
        self._set_request = _request(_WRITE, self._write_buffer)
        self._raw_ptr = None

    def read(self) -> None:
        """Copy every body's state from pymunk into :attr:`robots` (N, 6) and :attr:`ball` (4,)."""
        floats, ints = self._read_buffer._float_arr, self._read_buffer._int_arr
        floats.num = ints.num = 0  # Buffer.clear
        pymunk.cp.cpSpaceEachBody(self._space_ptr, _GET_BODIES, self._get_request)
        if floats.arr != self._raw_ptr:  # pymunk's own arrays (re)allocated: view them anew
            count = len(self._ids)
            self._raw_ptr = floats.arr
            records = pymunk.ffi.buffer(floats.arr, 8 * count * self._stride)
            self._raw = np.frombuffer(records).reshape(count, -1)
            self._id_view = np.frombuffer(pymunk.ffi.buffer(ints.arr, 8 * count), dtype=np.uintp)
        # _raw is the read records themselves (pymunk refills them at the next read only).
        if not _unpack(
            self._raw,
            self._id_view,
            self._ids,
            self._robot_rows,
            self._robot_columns,
            self._ball_row,
            self._ball_columns,
            self.robots,
            self.ball,
        ):
            raise RuntimeError("pymunk body order changed; the batched read would mix bodies up")

    # --- stepping -----------------------------------------------------------------------

    def step(self, commands: np.ndarray) -> None:
        """Advance one control step (1/30 s) with drive commands ``(N, 3)``.

        See :meth:`DriveTable.body_velocity` for what the columns mean. The control
        bodies get the drive's target velocity (turned into the world frame by each
        robot's heading), the ball loses speed to rolling resistance, and pymunk takes
        ``world.substeps`` equal substeps.
        """
        _prepare_velocities(
            commands, self._drive_table, self.robots, self._raw, self._layout, self._rolling, self._velocities
        )
        floats = self._write_buffer._float_arr
        floats.num = 0  # pymunk.batch.set_space_bodies: the records are read from the start
        cp, space = pymunk.cp, self._space_ptr
        cp.cpSpaceEachBody(space, _SET_BODIES, self._set_request)
        floats.num = len(self._ids)
        self.touches[:] = 0
        space_step, dt = cp.cpSpaceStep, self._dt
        for _ in range(self.world.substeps):
            space_step(space, dt)
        self.read()


#: pymunk.batch's native body iterators (what get_space_bodies and set_space_bodies pass).
_GET_BODIES = pymunk.ffi.addressof(pymunk.cp, "pmSpaceBodyGetIteratorFuncBatched")
_SET_BODIES = pymunk.ffi.addressof(pymunk.cp, "pmSpaceBodySetIteratorFuncBatched")


def _request(fields: batch.BodyFields, buffer: batch.Buffer) -> object:
    """The native request of a batched get or set of ``fields`` through ``buffer``."""
    request = pymunk.ffi.new("pmBatchedData *")
    request.fields = fields.value
    request.floatArray = buffer._float_arr
    request.intArray = buffer._int_arr
    return request


@njit(cache=True)
def _unpack(raw, ids, expected_ids, robot_rows, robot_columns, ball_row, ball_columns, robots, ball):
    """Batched records -> snapshot arrays; headings wrapped to [-pi, pi) (pymunk winds them up).
    False (and nothing unpacked) when the records are not in the expected body order."""
    for b in range(len(expected_ids)):
        if ids[b] != expected_ids[b]:
            return False
    for i in range(len(robot_rows)):
        for k in range(6):
            robots[i, k] = raw[robot_rows[i], robot_columns[k]]
        robots[i, 2] = (robots[i, 2] + math.pi) % (2.0 * math.pi) - math.pi
    for k in range(4):
        ball[k] = raw[ball_row, ball_columns[k]]
    return True


@njit(cache=True)
def _prepare_velocities(commands, drive, robots, raw, layout, rolling, out):
    """The velocity records written before a step: every body keeps its velocity, the
    control bodies take their robot's drive target in the world frame, and the ball
    rolls (exponential decay, rest threshold, speed cap).

    ``layout``: the read records' velocity columns (vx, vy, omega), the write records'
    order of those three, the ball's row, then each robot's control body row.
    """
    velocity_columns, write_order, ball_row, control_rows = layout[0:3], layout[3:6], layout[6], layout[7:]
    decay, rest_speed, ball_max_speed = rolling[0], rolling[1], rolling[2]
    for b in range(out.shape[0]):
        for j in range(3):
            out[b, j] = raw[b, velocity_columns[write_order[j]]]
    v = np.empty(3)
    for i in range(len(control_rows)):
        pws, max_speed, track, max_turn = drive[i, 0] > 0.5, drive[i, 1], drive[i, 2], drive[i, 3]
        forward, left, turn = target_velocity(commands[i], pws, max_speed, track, max_turn)
        heading = robots[i, 2]
        c, s = math.cos(heading), math.sin(heading)
        v[0], v[1], v[2] = c * forward - s * left, s * forward + c * left, turn
        for j in range(3):
            out[control_rows[i], j] = v[write_order[j]]
    vx, vy = raw[ball_row, velocity_columns[0]], raw[ball_row, velocity_columns[1]]
    speed = math.hypot(vx, vy) * decay
    scale = 0.0 if speed < rest_speed else decay * min(1.0, ball_max_speed / speed)
    v[0], v[1], v[2] = vx * scale, vy * scale, raw[ball_row, velocity_columns[2]]
    for j in range(3):
        out[ball_row, j] = v[write_order[j]]
