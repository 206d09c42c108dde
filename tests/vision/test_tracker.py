"""The colour tracker finds the ball, goals and robots, and nothing in a black-and-white frame."""

from __future__ import annotations

import math

import numpy as np

from robocup97.field import Colour
from robocup97.vision import geometry as g
from robocup97.vision.tracker import (
    BALL_CLASS,
    BLACK_CLASS,
    BLUE_CLASS,
    NONE_CLASS,
    YELLOW_CLASS,
    ColourTracker,
)
from tests.vision.test_camera import images, snapshot

TRACKER = ColourTracker()


def test_palette_colours_get_their_classes_and_dim_ball_fails():
    assert TRACKER.classify_rgb(Colour.BALL.value) == BALL_CLASS
    assert TRACKER.classify_rgb(Colour.BLUE_GOAL.value) == BLUE_CLASS
    assert TRACKER.classify_rgb(Colour.YELLOW_GOAL.value) == YELLOW_CLASS
    assert TRACKER.classify_rgb(Colour.ROBOT.value) == BLACK_CLASS
    for free in (Colour.CARPET, Colour.WALL, Colour.LINE):
        assert TRACKER.classify_rgb(free.value) == NONE_CLASS
    # Uneven lighting: a ball in deep shadow no longer passes the value threshold.
    assert TRACKER.classify_rgb(np.array(Colour.BALL.value) * 0.4) == NONE_CLASS


def test_tracker_reports_ball_goal_and_robot_blobs():
    img = images(snapshot({1: (2.0, 0.0, 0.0), 2: (3.0, 0.8, 0.0)}, (2.6, -0.2)))[0]
    blobs = TRACKER.track(img, omni=False, target_cls=YELLOW_CLASS, own_cls=BLUE_CLASS)
    ball, goal, own, robot = blobs[g.SLOT_BALL], blobs[g.SLOT_TARGET], blobs[g.SLOT_OWN], blobs[g.SLOT_ROBOTS]
    assert ball[g.SEEN] and goal[g.SEEN] and robot[g.SEEN] and not own[g.SEEN]
    assert ball[g.BEARING] < 0 < robot[g.BEARING]  # ball to the right, robot to the left
    assert ball[g.AREA] == np.all(img == np.array(Colour.BALL.value), axis=-1).sum()
    assert goal[g.X0] < goal[g.X1] and goal[g.LEFT_H] > 0


def test_black_and_white_frame_has_no_colour_blobs():
    img = images(snapshot({1: (2.0, 0.0, 0.0)}, (2.6, -0.2)))[0]
    grey = (img @ np.array([0.299, 0.587, 0.114])).round().astype(np.uint8)
    bw = np.repeat(grey[:, :, None], 3, axis=2)
    blobs = TRACKER.track(bw, omni=False, target_cls=YELLOW_CLASS, own_cls=BLUE_CLASS)
    assert not blobs[: g.SLOT_ROBOTS, g.SEEN].any()


def test_regions_split_by_colour_are_separate_blobs():
    # Two robots either side of the goal, touching it in the image: still two black blobs.
    img = np.full((20, 30, 3), Colour.CARPET.value, np.uint8)
    img[5:10, 2:10] = Colour.ROBOT.value
    img[5:10, 10:20] = Colour.YELLOW_GOAL.value
    img[5:10, 20:28] = Colour.ROBOT.value
    blobs = TRACKER.track(img, omni=False, target_cls=YELLOW_CLASS, own_cls=BLUE_CLASS)
    assert blobs[g.SLOT_ROBOTS, g.AREA] == blobs[g.SLOT_ROBOTS + 1, g.AREA] == 40
    assert blobs[g.SLOT_TARGET, g.AREA] == 50


def test_black_regions_touching_the_separator_stay_in_their_bands():
    # Two stacked bands, each with a robot flush against the separator row between them
    # (a black separator once joined them into one region spanning both robots).
    h, w = 10, 12
    stack = np.zeros((2 * (h + 1), w, 3), np.uint8)
    stack[:h] = stack[h + 1 : 2 * h + 1] = Colour.CARPET.value
    stack[6:h, 2:6] = Colour.ROBOT.value  # band 0, touching its bottom edge
    stack[h + 1 : h + 4, 7:11] = Colour.ROBOT.value  # band 1, touching its top edge
    row0, rows, cols = np.array([0, h + 1]), np.array([h, h]), np.array([w, w])
    blobs = TRACKER.track_stack(
        stack, row0, rows, cols, np.zeros(2, np.bool_), np.full(2, YELLOW_CLASS), np.full(2, BLUE_CLASS)
    )
    for band, area in ((0, 16), (1, 12)):
        robot = blobs[band, g.SLOT_ROBOTS]
        assert robot[g.SEEN] and robot[g.AREA] == area
        assert not blobs[band, g.SLOT_ROBOTS + 1, g.SEEN]


def test_mirror_blob_bearing_points_at_the_ball():
    img = images(snapshot({0: (0.0, 0.0, 0.0)}, (0.7, 0.7)), robots=(0,))[0]
    ball = TRACKER.track(img, omni=True, target_cls=YELLOW_CLASS, own_cls=BLUE_CLASS)[g.SLOT_BALL]
    assert ball[g.SEEN] and abs(ball[g.BEARING] - math.pi / 4) < 0.1


def test_tracking_only_frames_give_the_same_blobs():
    # The state/blobs modes draw carpet and walls unlit (never a tracked colour); the
    # tracker must report exactly what it reports on fully lit frames.
    from robocup97.field import WORLD
    from robocup97.vision.agreement import LINEUP, random_snapshot
    from robocup97.vision.sight import Sight

    rng = np.random.default_rng(8)
    full = Sight(LINEUP, range(10), WORLD, "robocup97", "pixels")
    lean = Sight(LINEUP, range(10), WORLD, "robocup97", "pixels", tracking_only=True)
    full.reset(np.random.default_rng(1))
    lean.reset(np.random.default_rng(1))
    for _ in range(80):
        snap = random_snapshot(rng)
        full.step(snap)
        lean.step(snap)
        assert np.array_equal(full.blobs, lean.blobs) and np.array_equal(full.states, lean.states)
