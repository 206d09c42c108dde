import numpy as np
from gymnasium import spaces

from robocup97.field import ATTACKER, Drive, RobotSpec
from robocup97.world.drive import PWS_FORWARD, PWS_PRIMITIVES, PWS_STOP, DriveTable, action_space


def test_nine_primitives_cover_every_motor_pair():
    assert PWS_PRIMITIVES.shape == (9, 2)
    assert {tuple(p) for p in PWS_PRIMITIVES} == {(a, b) for a in (-1, 0, 1) for b in (-1, 0, 1)}
    assert tuple(PWS_PRIMITIVES[PWS_STOP]) == (0, 0)
    assert tuple(PWS_PRIMITIVES[PWS_FORWARD]) == (1, 1)


def test_action_spaces_by_drive():
    assert action_space(ATTACKER) == spaces.Discrete(9)
    holo = action_space(RobotSpec(drive=Drive.HOLONOMIC))
    assert isinstance(holo, spaces.Box) and holo.shape == (3,)


def test_tank_steering_kinematics():
    table = DriveTable((ATTACKER,) * 3)
    commands = np.zeros((3, 3))
    commands[0, :2] = (1, 1)  # straight
    commands[1, :2] = (-1, 1)  # spin left on the spot
    commands[2, :2] = (0, 1)  # arc left
    v = table.body_velocity(commands)
    assert v[0, 0] == ATTACKER.max_speed and v[0, 2] == 0
    assert v[1, 0] == 0 and v[1, 2] == 2 * ATTACKER.max_speed / ATTACKER.track
    assert 0 < v[2, 0] < ATTACKER.max_speed and v[2, 2] > 0
    assert (v[:, 1] == 0).all()  # a tank car never commands sideways motion


def test_holonomic_diagonal_is_not_faster():
    spec = RobotSpec(drive=Drive.HOLONOMIC)
    v = DriveTable((spec,)).body_velocity(np.array([[1.0, 1.0, 0.0]]))
    assert np.isclose(np.hypot(v[0, 0], v[0, 1]), spec.max_speed)
