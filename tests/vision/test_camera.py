"""Cameras render the right things in the right places, with correct occlusion."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robocup97.field import ATTACKER, GOALIE, WORLD, Side
from robocup97.vision import geometry as g
from robocup97.vision import states as st
from robocup97.vision.camera import ATTACKER_CAMERA, GOALIE_CAMERA, OmniCamera, PerspectiveCamera
from robocup97.vision.sight import Sight
from robocup97.world.snapshot import Snapshot

SPECS = (GOALIE, ATTACKER, ATTACKER, ATTACKER, ATTACKER) * 2
RED = np.array([220, 30, 30])


def snapshot(robots, ball):
    """Ten robots parked along the side wall except those given as {index: (x, y, heading)}."""
    table = np.zeros((10, 6))
    table[:, 0] = np.linspace(-3.5, 3.5, 10)
    table[:, 1] = -2.0
    table[:, 2] = -math.pi / 2  # facing the wall, out of everyone's way
    for i, pose in robots.items():
        table[i, :3] = pose
    return Snapshot(
        0, 0.0, np.array([*ball, 0.0, 0.0]), table, np.repeat([0, 1], 5), SPECS, (Side.YELLOW, Side.BLUE)
    )


def images(snap, robots=(1,)):
    sight = Sight(SPECS, list(robots), snap.world)
    sight.reset(np.random.default_rng(0))
    sight.step(snap)
    return sight.images()


def is_ball(img):
    return np.all(img == RED, axis=-1)


def test_ball_ahead_is_red_in_the_middle_and_bigger_when_near():
    near = images(snapshot({1: (0.0, 0.0, 0.0)}, (0.6, 0.0)))[0]
    far = images(snapshot({1: (0.0, 0.0, 0.0)}, (2.0, 0.0)))[0]
    assert near.shape == (ATTACKER_CAMERA.height, ATTACKER_CAMERA.width, 3)
    xs = np.nonzero(is_ball(near))[1]
    assert abs(xs.mean() - ATTACKER_CAMERA.width / 2) < 2
    assert is_ball(near).sum() > 4 * is_ball(far).sum() > 0


def test_ball_to_the_left_appears_on_the_left():
    img = images(snapshot({1: (0.0, 0.0, 0.0)}, (1.0, 0.6)))[0]
    xs = np.nonzero(is_ball(img))[1]
    assert xs.size and xs.mean() < ATTACKER_CAMERA.width / 3


def test_a_robot_between_camera_and_ball_hides_it():
    seen = images(snapshot({1: (0.0, 0.0, 0.0), 2: (0.8, 1.5, 0.0)}, (1.6, 0.0)))[0]
    hidden = images(snapshot({1: (0.0, 0.0, 0.0), 2: (0.8, 0.0, math.pi / 2)}, (1.6, 0.0)))[0]
    assert is_ball(seen).sum() > 10
    assert is_ball(hidden).sum() == 0
    assert (hidden.max(axis=-1) < 40).sum() > 100  # the black body is there instead


def test_goal_has_its_extent_and_looks_trapezoidal_at_an_angle():
    yellow = np.array([230, 200, 20])
    front = images(snapshot({1: (2.6, 0.0, 0.0)}, (-3.0, 0.0)))[0]
    mask = np.all(np.abs(front.astype(int) - yellow) < 40, axis=-1)
    xs = np.nonzero(mask)[1]
    f = ATTACKER_CAMERA.focal
    # 1.5 m wide at 1.41 m from the lens: about 2 * atan(0.75 / 1.41) of the view.
    expected_w = 2 * f * 0.75 / 1.41
    assert abs((xs.max() - xs.min() + 1) - expected_w) < 3
    rx, ry = 2.6, 1.6
    side = images(snapshot({1: (rx, ry, math.atan2(-ry, 4.11 - rx))}, (-3.0, 0.0)))[0]
    m = np.all(np.abs(side.astype(int) - yellow) < 40, axis=-1)
    cols = np.nonzero(m.any(axis=0))[0]
    left_h, right_h = m[:, cols[0]].sum(), m[:, cols[-1]].sum()
    assert left_h > right_h  # the nearer (left) post looks taller


def test_mirror_sees_all_round():
    img = images(snapshot({0: (0.0, 0.0, 0.0)}, (-1.0, 0.0)), robots=(0,))[0]
    assert img.shape == (GOALIE_CAMERA.size, GOALIE_CAMERA.size, 3)
    ys, xs = np.nonzero(is_ball(img))
    assert xs.size > 0
    c = GOALIE_CAMERA.radius
    assert ys.mean() > c  # behind the robot is down in the mirror image
    ball_left = images(snapshot({0: (0.0, 0.0, 0.0)}, (0.0, 1.0)), robots=(0,))[0]
    assert np.nonzero(is_ball(ball_left))[1].mean() < c  # its left is the image's left


def test_camera_settings_are_validated():
    with pytest.raises(ValueError, match="hfov_deg"):
        PerspectiveCamera(hfov_deg=200.0)
    with pytest.raises(ValueError, match="size"):
        OmniCamera(size=4)


#: Where the wide lens sits (docs/teams.md, the camera's docstring): 0.10 m ahead of the
#: robot's centre, 0.30 m above the floor.
LENS_AHEAD, LENS_HEIGHT = 0.10, 0.30


def test_the_wide_lens_sits_ahead_of_the_centre_and_images_a_ball_where_a_pinhole_there_would():
    assert (ATTACKER_CAMERA.forward_offset, ATTACKER.camera_height) == (LENS_AHEAD, LENS_HEIGHT)
    # Robot 1 at (0, 0.5) heading +x; the ball 0.60 m ahead of its centre and 0.20 m to its left.
    ahead, left, r = 0.60, 0.20, WORLD.ball.radius
    snap = snapshot({1: (0.0, 0.5, 0.0)}, (ahead, 0.5 + left))
    f, u0, vh = ATTACKER_CAMERA.focal, ATTACKER_CAMERA.centre_u, ATTACKER_CAMERA.horizon_v
    forward = ahead - LENS_AHEAD  # from the lens
    bearing = math.atan2(left, forward)
    dh = math.hypot(forward, left)
    spread = math.asin(r / dh)  # the ball's half-angle, seen from above
    u_left, u_right = u0 - f * math.tan(bearing + spread), u0 - f * math.tan(bearing - spread)
    # Rows: v = vh - f * tan(elevation) / cos(bearing), at the elevations of the rays that
    # graze the ball's top and bottom.
    elevation, half = math.atan2(r - LENS_HEIGHT, dh), math.asin(r / math.hypot(dh, LENS_HEIGHT - r))
    v_top, v_bottom = (vh - f * math.tan(elevation + s * half) / math.cos(bearing) for s in (1, -1))
    for path in ("geometric", "pixels"):
        sight = Sight(SPECS, [1], snap.world, "clean", path)
        sight.reset(np.random.default_rng(0))
        sight.step(snap)
        ball = sight.blobs[0, g.SLOT_BALL]
        assert ball[g.SEEN] == 1.0, path
        assert abs(ball[g.X0] - u_left) <= 1.0 and abs(ball[g.X1] - u_right) <= 1.0, (path, ball)
        assert abs(ball[g.Y0] - v_top) <= 1.0 and abs(ball[g.Y1] - v_bottom) <= 1.0, (path, ball)
        assert abs(ball[g.BEARING] - bearing) <= 0.03, path
        # 22 degrees to the left, 0.54 m from the lens: "ball left medium" ("large" is a ball
        # at the plate, docs/teams.md).
        assert sight.states[0, 1] == st.LEFT * 3 + st.MEDIUM, path
    assert bearing > st.PERSP_CENTRE_HALF_ANGLE
    assert st.THRESHOLDS.ball_medium < 2 * spread < st.THRESHOLDS.ball_large
    # The training world's camera (the states' own kernel) sits in the same place.
    unseen = (st.BALL_UNSEEN, st.GOAL_UNSEEN)
    state, ball_sub, _ = st.shooting_state(0.0, 0.5, 0.0, ahead, 0.5 + left, 1, *unseen)
    assert ball_sub == st.LEFT * 3 + st.MEDIUM and state // st.GOAL_STATES == ball_sub
