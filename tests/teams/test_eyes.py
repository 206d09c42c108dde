"""Blob eyes: the tracker's blobs, as the env's ``blobs`` mode sends them, back to metres.

Robots are placed at known poses in a real env; what the eyes make of the observation
is compared with the truth the physics holds.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from robocup97 import parallel_env
from robocup97.field import ATTACKER, GOALIE, WORLD
from robocup97.kit.eyes import eyes_for
from robocup97.kit.geometry import to_robot, wrap
from robocup97.kit.localise import pose_from_goal
from robocup97.lineup import Lineup
from robocup97.referee import MatchRules

HALF_LENGTH = WORLD.field.half_length
ROBOTS = (GOALIE,) + (ATTACKER,) * 4


def _scenes(n: int, mirror: bool, seed: int = 0, vision_path: str = "geometric", beside_post: bool = False):
    """(true pose, true ball, view) of robot 0 (mirror) or 1 (wide lens), n random scenes;
    ``beside_post``: the goalie beyond a post of its goal (0.85-1.25 m from the middle)."""
    env = parallel_env(
        home=Lineup("eyes", ROBOTS, ("blobs",) * 5),
        away=Lineup("others", ROBOTS, ("truth",) * 5),
        rules=MatchRules(stuck_seconds=60),
        noise="clean",
        observation_options={"vision_path": vision_path},
    )
    eyes = eyes_for("blobs", ROBOTS)
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    me = 0 if mirror else 1
    for _ in range(n):
        physics = env.physics
        for i in range(10):  # everybody else parked along the far touch line
            if i != me:
                physics.place_robot(i, -3.0 + 0.7 * i, 2.0, 0.0)
        if mirror:
            along = rng.choice([-1, 1]) * rng.uniform(0.85, 1.25) if beside_post else rng.uniform(-0.6, 0.6)
            pose = (-HALF_LENGTH + rng.uniform(0.2, 0.5), along, -math.pi / 2 + rng.uniform(-0.4, 0.4))
            ball = (rng.uniform(-HALF_LENGTH + 0.4, -1.5), rng.uniform(-1.5, 1.5))
        else:
            pose = (rng.uniform(0.5, 2.8), rng.uniform(-1.5, 1.5), rng.uniform(-0.5, 0.5))
            ball = (pose[0] + rng.uniform(0.4, 2.5), pose[1] + rng.uniform(-1.0, 1.0))
        physics.place_robot(me, *pose)
        physics.place_ball(*ball)
        observations, *_ = env.step(dict.fromkeys(env.agents, 4))
        truth_pose = tuple(env.physics.robots[me, :3])
        truth_ball = tuple(env.physics.ball[:2])
        view = eyes.see_all([observations[f"home_{k}"] for k in range(5)])[me]
        yield truth_pose, truth_ball, view


@pytest.mark.parametrize("vision_path", ["geometric", "pixels"])
@pytest.mark.parametrize("mirror", [False, True], ids=["wide lens", "mirror"])
def test_the_ball_is_placed_within_a_few_percent(mirror, vision_path):
    errors = []
    for pose, ball, view in _scenes(60, mirror, vision_path=vision_path):
        true = to_robot(pose, ball)
        if view.ball is not None:
            errors.append(math.hypot(view.ball[0] - true[0], view.ball[1] - true[1]) / math.hypot(*true))
    assert len(errors) >= 40
    assert np.median(errors) < 0.08 and np.quantile(errors, 0.9) < 0.25


@pytest.mark.parametrize("mirror", [False, True], ids=["wide lens", "mirror"])
def test_a_goal_gives_a_rough_pose(mirror):
    errors = []
    for pose, _, view in _scenes(150, mirror, seed=1):
        goal = view.own_goal if mirror else view.goal
        if goal is None or not goal.complete:
            continue
        x, y, h = pose_from_goal(goal, target=not mirror)
        errors.append((abs(x - pose[0]), abs(y - pose[1]), abs(wrap(h - pose[2]))))
    errors = np.array(errors)
    assert len(errors) >= 25
    dx, dy, dh = np.median(errors, axis=0)
    # Pixel-quantised blobs make a fix rough; odometry blends many of them. The mirror's
    # position along the goal line is read off its hand calibration (the own goal's blob
    # centre leans towards the nearer post; read as the centre it was 0.23 m off in median):
    # measured median 0.007 m.
    assert dx < 0.3 and dy < (0.1 if mirror else 0.35) and dh < 0.2, (dx, dy, dh)


def test_a_goalie_beside_a_post_knows_how_far_out_it_stands():
    # Beyond a post (|y| > 0.75 m, half the 1.5 m mouth) the nearest strip of the mouth is the
    # post, sqrt(u**2 + (|y| - 0.75)**2) away, not the goal line u away: read as u, a goalie
    # 0.3 m out at y = 1.2 m would think itself 0.54 m out. Catches the correction dropped,
    # or applied from the middle of the goal (|y|) or inside the posts too.
    errors = []
    for pose, _, view in _scenes(80, True, seed=2, beside_post=True):
        goal = view.own_goal
        if goal is None or not goal.complete:
            continue
        x, y, _ = pose_from_goal(goal, target=False)
        errors.append((abs(x - pose[0]), abs(y - pose[1])))
    errors = np.array(errors)
    assert len(errors) >= 30
    dx, dy = np.median(errors, axis=0)
    # measured: median 0.011 m out from the line, 0.023 m along it; without the correction
    # the distance out is 0.051 m off in median
    assert dx < 0.03 and dy < 0.06, (dx, dy)
