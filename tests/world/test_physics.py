"""The pymunk world: tank-steered cars, holonomic robots, walls that hold, determinism."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from robocup97.field import ATTACKER, CAR, GOALIE, WORLD, Drive, RobotSpec
from robocup97.world.drive import PWS_PRIMITIVES
from robocup97.world.physics import Physics, inside_field, wall_segments

SPECS = (GOALIE,) + (ATTACKER,) * 4 + (GOALIE,) + (ATTACKER,) * 4
FAR = [(-3.5 + 0.7 * k, 2.0) for k in range(10)]


def lone_robot(spec=ATTACKER, heading=0.0):
    """Robot 0 at the centre; the others parked along a touch line."""
    physics = Physics((spec,) + (ATTACKER,) * 9)
    for i, (x, y) in enumerate(FAR):
        physics.place_robot(i, x, y, 0.0)
    physics.place_robot(0, 0.0, -0.5, heading)
    physics.place_ball(3.0, -1.5)
    return physics


def drive(physics, primitive, steps):
    commands = np.zeros((10, 3))
    commands[0, :2] = PWS_PRIMITIVES[primitive]
    for _ in range(steps):
        physics.step(commands)


def run_up(seconds: float, speed: float = ATTACKER.max_speed) -> float:
    """Distance (m) from rest in ``seconds`` at the grip's acceleration up to ``speed``."""
    return speed * seconds - speed**2 / (2.0 * ATTACKER.grip)


def test_forward_drives_along_heading_at_top_speed():
    p = lone_robot(heading=math.pi / 2)
    drive(p, 8, 60)  # two seconds
    x, y, _h, vx, vy, _ = p.robots[0]
    assert abs(x) < 1e-9 and math.isclose(y, -0.5 + run_up(2.0), abs_tol=0.01)  # 1.73 m
    assert math.isclose(math.hypot(vx, vy), ATTACKER.max_speed, rel_tol=1e-9)


def test_spin_turns_on_the_spot():
    p = lone_robot()
    drive(p, 2, 15)  # left back, right forward: spin left
    x, y, h, *_, omega = p.robots[0]
    assert math.hypot(x, y + 0.5) < 1e-9
    # The tracks at +-0.9 m/s, 0.26 m apart: 6.92 rad/s, reached in about 0.1 s.
    assert math.isclose(omega, 2 * ATTACKER.max_speed / ATTACKER.track, rel_tol=1e-9)
    assert 0.5 * omega - 0.45 < h < 0.5 * omega  # half a second, less the run-up


def test_reverse_backs_up():
    p = lone_robot()
    drive(p, 0, 30)
    assert math.isclose(p.robots[0, 0], -run_up(1.0), abs_tol=0.01) and p.robots[0, 1] == -0.5


def test_arc_does_not_slide_sideways():
    p = lone_robot()
    commands = np.zeros((10, 3))
    commands[0, :2] = (0, 1)
    lateral = []
    for _ in range(90):
        p.step(commands)
        _x, _y, h, vx, vy, _ = p.robots[0]
        lateral.append(-math.sin(h) * vx + math.cos(h) * vy)
    assert max(abs(v) for v in lateral[10:]) < 0.1 * ATTACKER.max_speed


def test_holonomic_robot_strafes():
    p = lone_robot(spec=RobotSpec(drive=Drive.HOLONOMIC))
    commands = np.zeros((10, 3))
    commands[0] = (0.0, 1.0, 0.0)  # leftward
    for _ in range(30):
        p.step(commands)
    x, y, h = p.robots[0, :3]
    assert math.isclose(y, -0.5 + run_up(1.0), abs_tol=0.01) and abs(x) < 1e-9 and abs(h) < 1e-9


def test_pushing_plate_moves_the_ball():
    p = lone_robot()
    p.place_ball(0.4, -0.5)  # 0.05 m ahead of the plate
    commands = np.zeros((10, 3))
    commands[0, :2] = PWS_PRIMITIVES[8]
    starts, first = np.zeros(10, dtype=np.int64), None
    for step in range(1, 46):
        p.step(commands)
        starts += p.touches
        first = first or (step if p.touches.any() else None)
    # From rest at 6 m/s^2 of grip the gap closes in about 0.13 s, in the fifth step; the
    # plate then keeps the ball: one contact, and the ball rolls on at the robot's speed.
    assert first == 5 and starts.tolist() == [1] + [0] * 9 and p.last_touch == 0
    assert p.ball[0] > 1.0 and abs(p.ball[1] + 0.5) < 1e-9
    assert math.isclose(p.ball[2], ATTACKER.max_speed, rel_tol=0.01)


def frames_dribbled(spec, primitive, offset, frames=90):
    """Frames a ball resting on ``spec``'s plate (``offset`` m off its axis) stays there while
    the robot drives ``primitive``: within 0.12 m ahead of the plate and 0.25 m of its axis."""
    p = lone_robot(spec)
    front = spec.length / 2 + spec.plate_thickness + WORLD.ball.radius
    p.place_ball(front, -0.5 + offset)
    for kept in range(frames):
        drive(p, primitive, 1)
        x, y, h = p.robots[0][:3]
        dx, dy = p.ball[0] - x, p.ball[1] - y
        ahead, left = dx * math.cos(h) + dy * math.sin(h), -dx * math.sin(h) + dy * math.cos(h)
        if ahead > front + 0.12 or abs(left) > 0.25:
            return kept
    return frames


def test_a_straight_drive_dribbles_the_ball_and_the_wings_hold_it_longer_in_a_turn():
    offsets = (0.0, 0.03, 0.06)
    for spec in (CAR, ATTACKER):
        assert [frames_dribbled(spec, 8, o) for o in offsets] == [90] * 3  # 3 s straight ahead
    # Arcing (left-fwd/right-stop) the ball rolls off a flat plate in about 6 frames; the
    # attacker's wings keep it about half as long again (docs/learning.md, "the body").
    flat, winged = ([frames_dribbled(spec, 7, o, 30) for o in offsets] for spec in (CAR, ATTACKER))
    assert sum(winged) >= sum(flat) + 6, (flat, winged)


def test_the_last_toucher_is_the_robot_whose_contact_began_last():
    p = lone_robot()
    p.place_ball(0.4, -0.5)
    p.place_robot(5, 1.2, -0.5, math.pi)  # robot 5 faces robot 0 across the ball, standing still
    commands = np.zeros((10, 3))
    starts = []

    def play(primitive, steps):
        commands[0, :2] = PWS_PRIMITIVES[primitive]
        for _ in range(steps):
            p.step(commands)
            starts.extend(int(i) for i in np.flatnonzero(p.touches))
        return p.last_touch

    assert play(8, 30) == 5 and starts == [0, 5]  # 0 pushes the ball into 5: 5 touched it last
    assert play(0, 30) == 5  # 0 backs away; the ball rests against 5
    assert play(8, 40) == 0 and starts[:3] == [0, 5, 0]  # 0 comes back and touches it again


def test_walls_are_closed_and_goal_boxes_open():
    faces = wall_segments(WORLD.field)
    assert len(faces) == 8 + 2 + 6  # 8 outline faces (end walls split in two) + 2 goal boxes
    f = WORLD.field
    inside = inside_field(
        f, np.array([0, f.half_length + 0.2, f.half_length + 0.2]), np.array([0, 0, 1.5]), np.zeros(3)
    )
    assert inside.tolist() == [True, True, False]


def test_same_commands_same_trajectory_bit_for_bit():
    rng = np.random.default_rng(5)
    plan = PWS_PRIMITIVES[rng.integers(0, 9, (600, 10))]
    runs = []
    for _ in range(2):
        p = Physics(SPECS)
        for i in range(10):
            p.place_robot(i, -3 + 0.6 * i, 0.3 * (i % 3), 0.4 * i)
        p.place_ball(0.1, 0.1)
        commands = np.zeros((10, 3))
        trace = []
        for row in plan:
            commands[:, :2] = row
            p.step(commands)
            trace.append(np.concatenate([p.ball, p.robots.ravel()]))
        runs.append(np.array(trace))
    assert np.array_equal(runs[0], runs[1])


@settings(max_examples=25, deadline=None)
@given(
    angle=st.floats(0, 2 * math.pi),
    x=st.floats(-3.9, 3.9),
    y=st.floats(-2.1, 2.1),
)
def test_ball_at_top_speed_never_leaves_the_field(angle, x, y):
    """The ball fired at its speed cap at walls, corners and goal frames stays inside."""
    p = Physics(SPECS)
    for i in range(10):
        p.place_robot(i, -3.5 + 0.75 * i, 2.1 if i % 2 else -2.1, 0.0)
    if not inside_field(WORLD.field, np.array([x]), np.array([y]), np.array([WORLD.ball.radius]))[0]:
        return
    p.place_ball(x, y, 20 * math.cos(angle), 20 * math.sin(angle))  # capped to max_speed
    commands = np.zeros((10, 3))
    for _ in range(150):
        p.step(commands)
        assert inside_field(WORLD.field, p.ball[:1], p.ball[1:2], np.array([0.5 * WORLD.ball.radius]))[0]


def test_a_ball_on_plate_and_wing_at_once_is_one_touch():
    # The ball dropped into the corner between the plate and the left wing meets both.
    p = lone_robot(ATTACKER)
    front = ATTACKER.length / 2 + ATTACKER.plate_thickness + WORLD.ball.radius
    p.place_ball(front, -0.5 + ATTACKER.plate_length / 2 + 0.02)
    starts = np.zeros(10, dtype=np.int64)
    for _ in range(30):
        drive(p, 8, 1)
        starts += p.touches
    assert starts[0] == 1 and p.last_touch == 0


def test_a_ball_that_glances_off_a_wing_and_comes_back_is_two_touches():
    # A ball rolled at the tip of the left wing (0.21 m left of the axis: clear of the
    # 0.22 m plate) meets the wing once and glances off, away from the robot; rolled in again
    # it is a new touch. Catches a contact that never ends when the ball leaves a wing (the
    # second touch lost) or a touch counted on every substep of one contact.
    p = lone_robot(ATTACKER)
    x0, y0 = p.robots[0][:2]
    assert ATTACKER.plate_length / 2 < 0.21 < ATTACKER.plate_length / 2 + ATTACKER.plate_wing_length
    commands = np.zeros((10, 3))
    counts = []
    for _ in range(2):
        p.place_ball(x0 + 0.9, y0 + 0.21, -1.5, 0.0)
        touches = 0
        for _ in range(40):
            p.step(commands)
            touches += int(p.touches[0])
        counts.append(touches)
        # it has left: half a metre from the robot's centre and moving away from it
        away = np.array(p.ball[:2]) - (x0, y0)
        assert np.hypot(*away) > 0.5 and np.dot(away, p.ball[2:4]) > 0
    assert counts == [1, 1] and p.last_touch == 0


def test_the_batched_read_holds_what_pymunk_holds_after_steps():
    physics = lone_robot()
    commands = np.zeros((10, 3))
    commands[0, :2] = PWS_PRIMITIVES[2]  # spin left: the heading winds past pi
    commands[3, :2] = PWS_PRIMITIVES[8]
    physics.place_ball(-0.3, -0.5, 1.5, 0.4)
    for _ in range(40):
        physics.step(commands)
    for i, body in enumerate(physics.bodies):
        wrapped = (body.angle + math.pi) % (2 * math.pi) - math.pi
        expected = [body.position.x, body.position.y, wrapped, body.velocity.x, body.velocity.y]
        assert physics.robots[i, :5].tolist() == expected
        assert physics.robots[i, 5] == body.angular_velocity
    ball = physics.ball_body
    assert physics.ball.tolist() == [ball.position.x, ball.position.y, ball.velocity.x, ball.velocity.y]


def test_a_body_order_pymunk_changed_is_refused_not_mixed_up():
    physics = lone_robot()
    ball, shapes = physics.ball_body, list(physics.ball_body.shapes)
    physics.space.remove(ball, *shapes)
    physics.space.add(ball, *shapes)  # the ball now comes last in pymunk's body order
    try:
        physics.read()
    except RuntimeError as exc:
        assert "body order" in str(exc)
    else:
        raise AssertionError("a reordered space was read")
