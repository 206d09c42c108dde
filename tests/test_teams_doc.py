"""docs/teams.md's reference tables say what the code does (a team author reads only them)."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

import robocup97
from robocup97 import Lineup
from robocup97.field import ATTACKER, GOALIE, WORLD, Side
from robocup97.referee import StandardKickoff
from robocup97.teams import Team
from robocup97.vision import geometry as g
from robocup97.vision import states as st
from robocup97.vision.camera import ATTACKER_CAMERA, GOALIE_CAMERA
from robocup97.vision.sight import Sight
from robocup97.world.drive import PWS_PRIMITIVES, target_velocity
from robocup97.world.snapshot import Snapshot

DOC = (Path(__file__).resolve().parents[1] / "docs" / "teams.md").read_text(encoding="utf-8")
LINEUP = (GOALIE,) + (ATTACKER,) * 4


def table(title: str, nth: int = 0) -> list[list[str]]:
    """The rows (cells stripped of backticks) of the ``nth`` table after the bold ``title``."""
    lines = DOC[DOC.index(f"**{title}") :].splitlines()
    tables, current = [], []
    for line in lines[1:]:
        if line.startswith("|"):
            current.append([c.strip().replace("`", "") for c in line.strip().strip("|").split("|")])
        elif current:
            tables.append(current)
            current = []
            if len(tables) > nth:
                break
    rows = tables[nth]
    return [r for r in rows[1:] if not set("".join(r)) <= set("-: ")]  # no header, no rule


def _env(mode: str, noise: str = "robocup97") -> robocup97.RoboCup97Env:
    home = Lineup("doc", LINEUP, (mode,) * 5)
    return robocup97.parallel_env(
        home=home, noise=noise, max_cycles=50, info_mode="rich"
    )  # what a match gives


def test_the_team_class_table():
    rows = {r[0]: r for r in table("The `Team` class")}
    required = {name.split("(")[0] for name, r in rows.items() if r[1] == "yes"}
    assert required == {"name", "lineup", "act"}
    assert Team.__abstractmethods__ == {"lineup", "act"}
    assert "name" in Team.__annotations__ and not hasattr(Team, "name")  # no default: required
    for name in rows:
        assert name == "name" or hasattr(Team, name.split("(")[0]), name
    assert Team.colours == ((255, 255, 255), (0, 0, 0)) and "default white and black" in rows["colours"][3]


@pytest.mark.parametrize("mode", ["state", "blobs", "pixels", "truth"])
def test_what_act_receives(mode):
    rows = {r[0]: r for r in table("What `act` receives")}
    dtype, *shapes = rows[mode][2].split(", ", 1)
    observations, _ = _env(mode).reset(seed=0)
    goalie, attacker = observations["home_0"], observations["home_1"]
    kind, name = dtype.split()
    assert kind == "numpy.ndarray" and goalie.dtype == attacker.dtype == np.dtype(name)
    expected = re.findall(r"\(([\d, ]+)\)", shapes[0])
    if mode == "pixels":  # wide lens first, then the mirror
        assert [attacker.shape, goalie.shape] == [tuple(map(int, e.split(","))) for e in expected]
    else:
        assert goalie.shape == attacker.shape == tuple(int(x) for x in expected[0].split(",") if x.strip())


def test_what_act_receives_in_infos():
    rows = table("What `act` receives", nth=1)
    vision_only = {r[0] for r in rows if r[2].startswith("vision modes only")}
    for mode in ("state", "truth"):
        env = _env(mode)
        env.reset(seed=0)
        *_, infos = env.step(dict.fromkeys(env.possible_agents, 4))
        info = infos["home_1"]
        documented = {r[0] for r in rows} - (set() if mode == "state" else vision_only)
        assert set(info) == documented
        for key, type_name, _ in rows:
            if key in info:
                assert type(info[key]).__name__ == type_name, key
        assert set(info["score"]) == {"home", "away"} and info["half"] == 0 and info["step"] == 1


def test_the_primitives_table():
    motor = {"back": -1.0, "stop": 0.0, "forward": 1.0}
    rows = table("The nine PWS primitives")
    assert [int(r[0]) for r in rows] == list(range(9))
    for number, left, right, motion in rows:
        k = int(number)
        assert tuple(PWS_PRIMITIVES[k]) == (motor[left], motor[right])
        assert k == 3 * (motor[left] + 1) + (motor[right] + 1)
        forward, _, turn = target_velocity(PWS_PRIMITIVES[k], True, 1.0, 0.3, 10.0)
        way = "left" if turn > 0 else "right"
        if forward == 0 and turn == 0:
            expected = "stops"
        elif forward == 0:
            expected = f"spins {way} on the spot"
        elif turn == 0:
            expected = "drives straight forward" if forward > 0 else "backs straight"
        else:
            expected = f"{'drives forward' if forward > 0 else 'backs'}, turning {way}"
        assert motion == expected, number


def test_the_state_vector_table():
    rows = table("The state vector")
    assert [int(r[0]) for r in rows] == list(range(len(st.STATE_FIELDS)))
    for (_, name, _), field in zip(rows, st.STATE_FIELDS):
        assert name.replace(" substate", "").replace(" state", "_state").startswith(field.split("_")[0])
    ball, goal, opponent = rows[1][2], rows[2][2], rows[3][2]
    assert f"{st.BALL_UNSEEN} unseen, {st.BALL_LOST_LEFT} lost into left, {st.BALL_LOST_RIGHT}" in ball
    assert f"{st.GOAL_UNSEEN} unseen, {st.GOAL_LOST_LEFT} lost into left, {st.GOAL_LOST_RIGHT}" in goal
    assert f"{st.OPP_UNSEEN} unseen" in opponent and st.SHOOTING_STATES == 360
    assert (
        st.describe_state(1 * 30 + 4) == "ball left medium, goal left medium frontal"
    )  # position x 3 + size


def test_the_state_classes_table():
    rows = {r[0].split(" ")[0]: r for r in table("The state vector", nth=1)}
    degrees = f"{math.degrees(st.PERSP_CENTRE_HALF_ANGLE):.1f} deg"
    assert f"bearing > {degrees}" in rows["position"][1] and f"bearing < -{degrees}" in rows["position"][3]
    mirror = f"{math.degrees(st.THRESHOLDS.omni_centre_half_angle):.0f} deg"
    assert f"mirror: > {mirror}" in rows["position"][1]
    t = st.THRESHOLDS
    small = f"ball < {t.ball_medium:.2f}, goal < {t.goal_medium:.2f}, robot < {t.robot_medium:.2f}"
    large = f"ball >= {t.ball_large:.2f}, goal >= {t.goal_large:.2f}, robot >= {t.robot_large:.2f}"
    assert small in rows["size"][1] and large in rows["size"][3]
    assert (st.LEFT, st.CENTRE, st.RIGHT, st.SMALL, st.LARGE, st.FROM_LEFT, st.FROM_RIGHT) == (
        0,
        1,
        2,
        0,
        2,
        0,
        2,
    )


def test_the_blob_tables_match_the_layout_and_the_normalisation():
    slots = table("The blobs vector")
    names = [
        "0 (SLOT_BALL)",
        "1 (SLOT_TARGET)",
        "2 (SLOT_OWN)",
        "3, 4, 5 (SLOT_ROBOTS = 3, the first of them)",
    ]
    assert [r[0] for r in slots] == names
    assert (g.SLOT_BALL, g.SLOT_TARGET, g.SLOT_OWN, g.SLOT_ROBOTS) == (0, 1, 2, 3)
    assert g.SLOTS[:3] == ("ball", "target goal", "own goal") and g.N_SLOTS == 6
    fields = table("The blobs vector", nth=1)
    names = [n for r in fields for n in r[1].split(", ")]
    assert tuple(names) == g.BLOB_FIELDS
    assert [int(i) for r in fields for i in r[0].split(", ")] == list(range(g.BLOB_SIZE))
    # The documented units, applied to the raw blobs, give the observation.
    env = _env("blobs", noise="clean")
    observations, _ = env.reset(seed=0)
    for _ in range(30):  # until the goalie and an attacker see something
        observations, *_ = env.step(dict.fromkeys(env.possible_agents, 2))
    raw = env.modes[0].sight.blobs
    for k, (w, h) in ((0, (96, 96)), (1, (96, 72))):
        divisors = {}
        for row in fields:
            units = row[2].split(", ") if ", / " in row[2] else [row[2]] * len(row[1].split(", "))
            for name, unit in zip(row[1].split(", "), units):
                if "width x height" in unit:
                    divisors[name] = w * h
                elif "width" in unit:
                    divisors[name] = w
                elif "height" in unit:
                    divisors[name] = h
                elif unit.startswith("/ 96"):
                    divisors[name] = 96
                else:
                    divisors[name] = 1
        div = np.array([divisors[f] for f in g.BLOB_FIELDS] * g.N_SLOTS, dtype=np.float64)
        assert raw[k].any()
        assert np.allclose(observations[f"home_{k}"], (raw[k].ravel() / div).astype(np.float32))


def _snap(poses, ball, attacks=(Side.YELLOW, Side.BLUE)):
    robots = np.zeros((10, 6))
    robots[:, 0], robots[:, 1], robots[:, 2] = np.linspace(-3.5, 3.5, 10), -2.0, -math.pi / 2
    for i, pose in poses.items():
        robots[i, :3] = pose
    specs = LINEUP * 2
    return Snapshot(0, 0.0, np.array([*ball, 0.0, 0.0]), robots, np.repeat([0, 1], 5), specs, attacks)


def test_the_target_goal_slot_follows_the_side_a_robot_attacks():
    sight = Sight(LINEUP * 2, [1], WORLD)
    sight.reset(np.random.default_rng(0))
    facing_yellow = {1: (2.0, 0.0, 0.0)}
    sight.step(_snap(facing_yellow, (-3.0, 1.5)))  # home attacks yellow: the first half
    first = sight.blobs[0].copy()
    sight.step(_snap(facing_yellow, (-3.0, 1.5), attacks=(Side.BLUE, Side.YELLOW)))  # after half-time
    second = sight.blobs[0]
    assert first[g.SLOT_TARGET, g.SEEN] == 1 and first[g.SLOT_OWN, g.SEEN] == 0
    assert second[g.SLOT_TARGET, g.SEEN] == 0 and np.array_equal(second[g.SLOT_OWN], first[g.SLOT_TARGET])


def test_bearing_is_positive_to_the_left():
    sight = Sight(LINEUP * 2, [0, 1], WORLD)
    sight.reset(np.random.default_rng(0))
    sight.step(_snap({0: (-2.0, 0.0, 0.0), 1: (0.0, 0.0, 0.0)}, (1.0, 0.4)))  # ahead, to the left of both
    assert sight.blobs[0, g.SLOT_BALL, g.BEARING] > 0.1 and sight.blobs[1, g.SLOT_BALL, g.BEARING] > 0.1


def test_the_camera_table():
    row = {r[0]: r for r in table("The cameras")}
    p, o = ATTACKER_CAMERA, GOALIE_CAMERA
    assert f"{p.width} x {p.height} pixels, {p.hfov_deg:.0f} deg across" == row["image"][1]
    assert f"{o.size} x {o.size}, a disc of radius {o.radius:.0f}" == row["image"][2]
    assert (
        f"lens {p.forward_offset:.2f} m ahead of the robot's centre, {ATTACKER.camera_height:.2f} m high"
        in (row["mounted"][1])
    )
    assert o.forward_offset == 0.0 and f"{GOALIE.camera_height:.2f} m high" in row["mounted"][2]
    assert f"f = {p.focal:.2f} px; horizon at row {p.horizon_v:.1f}" in row["geometry"][1]
    assert f"{p.pitch_deg:.0f} deg down" in row["geometry"][1]
    assert f"{o.pixels_per_radian:.1f} px a radian" in row["geometry"][2]
    assert (
        f"from {o.elevation_min_deg:.0f} deg at the centre to +{o.elevation_max_deg:.0f} deg"
        in row["geometry"][2]
    )


def _ball_blob(robot: int, distance: float, path: str = "geometric"):
    lens = ATTACKER_CAMERA.forward_offset if robot else 0.0
    sight = Sight(LINEUP * 2, [robot], WORLD, "clean", path)
    sight.reset(np.random.default_rng(0))
    sight.step(_snap({robot: (0.0, 0.5, 0.0)}, (lens + distance, 0.5)))
    return sight.blobs[0, g.SLOT_BALL]


@pytest.mark.parametrize("path", ["geometric", "pixels"])
def test_the_distance_table_formulas(path):
    rows = table("Distance from a blob")
    assert rows[0][3] == "d = (h - 0.105) / tan(-elevation), h = 0.30 wide lens, 0.45 mirror"
    assert WORLD.ball.radius == 0.105 and (ATTACKER.camera_height, GOALIE.camera_height) == (0.30, 0.45)
    for robot, h in ((1, 0.30), (0, 0.45)):
        for d in (0.4, 0.7, 1.0, 1.5, 2.0, 3.0, 3.5):
            blob = _ball_blob(robot, d, path)
            assert abs((h - 0.105) / math.tan(-blob[g.ELEVATION]) - d) <= 0.08 * d, (robot, d)
    for robot, lens in ((1, ATTACKER_CAMERA.forward_offset), (0, 0.0)):
        sight = Sight(LINEUP * 2, [robot], WORLD, "clean", path)
        sight.reset(np.random.default_rng(0))
        for d in (0.8, 1.5, 2.5, 3.5, 5.0, 7.0 if robot == 0 else 5.0):
            sight.step(_snap({robot: (WORLD.field.half_length - lens - d, 0.0, 0.0)}, (-3.0, 1.5)))
            span = sight.blobs[0, g.SLOT_TARGET, g.SPAN]
            if robot:
                assert abs(ATTACKER_CAMERA.focal * 0.5 / span - d) <= 0.05 * d, d
            else:
                lo, hi = 0.05, 50.0  # atan(0.05 / d) + atan(0.45 / d) falls with d
                for _ in range(60):
                    mid = 0.5 * (lo + hi)
                    gap = (
                        math.atan(0.05 / mid) + math.atan(0.45 / mid) - span / GOALIE_CAMERA.pixels_per_radian
                    )
                    lo, hi = (mid, hi) if gap > 0 else (lo, mid)
                assert abs(lo - d) <= 0.10 * d, d


def test_the_kickoff_table():
    rows = table("Kick-off poses")
    home = StandardKickoff(jitter=0.0)(
        0, (Side.YELLOW, Side.BLUE), LINEUP * 2, np.repeat([0, 1], 5), WORLD, np.random.default_rng(0)
    )
    # Home attacks yellow (+x): its attacking frame is the world's; away's is turned by pi.
    away = home[5:] * np.array([-1.0, -1.0, 1.0]) + np.array([0.0, 0.0, math.pi])
    for k, (_, kicking, other) in enumerate(rows):
        for text, pose in ((kicking, home[k]), (other, away[k])):
            text = kicking if text == "the same" else text
            x, y = map(float, re.match(r"\((-?[\d.]+), (-?[\d.]+)\)", text).groups())
            assert abs(pose[0] - x) < 0.006 and abs(pose[1] - y) < 0.006, (k, text)
            heading = math.remainder(pose[2], 2 * math.pi)
            assert math.isclose(heading, -math.pi / 2 if k == 0 else 0.0, abs_tol=1e-9)
    assert "heading -90 deg" in rows[0][1]
    assert f"{StandardKickoff().jitter:.2f} m and {2 * StandardKickoff().jitter:.1f} rad" in DOC
