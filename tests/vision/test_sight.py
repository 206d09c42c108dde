"""One step of sight: the compiled frame's packed buffers hand every array to the kernels intact."""

from __future__ import annotations

import copy
import math
import pickle

import numpy as np

from robocup97.field import WORLD
from robocup97.vision import geometry as g
from robocup97.vision import states as st
from robocup97.vision.camera import ATTACKER_CAMERA, GOALIE_CAMERA
from robocup97.vision.renderer import robot_table
from robocup97.vision.sight import Sight, _pack
from tests.vision.test_camera import SPECS, snapshot


def test_pack_lays_the_parts_end_to_end_and_each_view_writes_into_the_buffer():
    buffer, (a, b, c) = _pack([[1, 2], [[3, 4], [5, 6]], 7], np.int64)
    assert buffer.tolist() == [1, 2, 3, 4, 5, 6, 7]
    assert a.shape == (2,) and b.shape == (2, 2) and c.shape == ()
    b[1, 0] = 50  # the fifth element of the buffer
    c[()] = 70
    assert buffer.tolist() == [1, 2, 3, 4, 50, 6, 70]


def test_the_packed_frame_sees_a_hand_placed_ball_where_it_is_and_as_the_kernels_do():
    # Goalie 0 (mirror) 1 m behind the ball, facing it; attacker 1 (wide lens) 2 m beyond
    # it, facing back at it; goalie 5 and the rest parked along the side wall.
    ball = (-2.0, 0.0)
    snap = snapshot({0: (-3.0, 0.0, 0.0), 1: (0.0, 0.0, math.pi)}, ball)
    observers = [0, 1, 5]
    sight = Sight(SPECS, observers, snap.world, "clean")
    sight.reset(np.random.default_rng(0))
    sight.step(snap)

    # Where the ball is, from the scene: straight ahead of both, the goalie's mirror sees
    # it at elevation atan2(r - cz, 1 m) (a pixel of the mirror is 1.5 degrees of elevation),
    # the attacker's lens in its image's middle column.
    r, cz = WORLD.ball.radius, SPECS[0].camera_height
    goalie_ball = sight.blobs[0, g.SLOT_BALL]
    assert goalie_ball[g.SEEN] == 1.0
    assert abs(goalie_ball[g.BEARING]) < math.radians(1.0)
    pixel = (GOALIE_CAMERA.elevation_max - GOALIE_CAMERA.elevation_min) / GOALIE_CAMERA.radius
    assert abs(goalie_ball[g.ELEVATION] - math.atan2(r - cz, 1.0)) < pixel
    attacker_ball = sight.blobs[1, g.SLOT_BALL]
    assert attacker_ball[g.SEEN] == 1.0
    assert abs(attacker_ball[g.CX] - ATTACKER_CAMERA.width / 2) < 1.0

    # The kernels called on arrays made here from the cameras and the scene, not from
    # the Sight's buffers: the same blobs and states, bit for bit (a part unpacked in
    # the wrong place, say the ray table's slopes for its pixels, fails this).
    cameras = [GOALIE_CAMERA if SPECS[i].role.name == "GOALIE" else ATTACKER_CAMERA for i in observers]
    cams = np.zeros((len(observers), 7))
    for k, (i, camera) in enumerate(zip(observers, cameras)):
        x, y, h = snap.robots[i, :3]
        cams[k] = (
            x + camera.forward_offset * math.cos(h),
            y + camera.forward_offset * math.sin(h),
            SPECS[i].camera_height,
            i,
            camera is GOALIE_CAMERA,
            snap.target_goal(i).sign * WORLD.field.half_length,
            1.0,
        )
    p, m, field = ATTACKER_CAMERA, GOALIE_CAMERA, WORLD.field
    persp = (p.focal, p.centre_u, p.horizon_v, float(p.width), float(p.height))
    omni, refine = (m.radius, m.elevation_min, m.elevation_max), st.mirror_refine(m.pixels_per_radian)
    blobs = np.zeros((len(observers), g.N_SLOTS, g.BLOB_SIZE))
    g.all_blobs(
        cams, robot_table(snap.robots, SPECS), *ball, r, field.goal_width / 2, field.goal_height,
        field.half_length, persp, omni, g.OMNI_RAYS, refine, blobs,
    )  # fmt: skip
    assert blobs.tobytes() == sight.blobs.tobytes()
    states = np.zeros((len(observers), len(st.STATE_FIELDS)), np.int64)
    memory = np.tile(np.array(st.FRESH_MEMORY, np.int64), (len(observers), 1))
    mirrors = np.array([c is GOALIE_CAMERA for c in cameras])
    st.all_substates(blobs, mirrors, p.focal, m.pixels_per_radian, memory, states)
    assert np.array_equal(states, sight.states) and np.array_equal(memory, sight.memory)
    assert sight.prev_blobs.tobytes() == blobs.tobytes()  # the next frame's repeat


def test_a_copy_of_a_sight_mid_match_sees_on_exactly_as_the_original():
    # Its arrays are views of the packed buffers: a deep copy or a pickle must give the copy
    # buffers of its own that its attributes still view (else the copy's kernel writes where
    # its blobs, states and link counts no longer look, or into the original's).
    rng = np.random.default_rng(3)
    snaps = [
        snapshot(
            {0: (-3.0, 0.0, 0.0), 1: (*rng.uniform(-2, 2, 2), rng.uniform(-3, 3))}, rng.uniform(-2, 2, 2)
        )
        for _ in range(80)
    ]
    sight = Sight(SPECS, range(10), snaps[0].world, "robocup97")
    sight.reset(np.random.default_rng(0))
    for snap in snaps[:40]:
        sight.step(snap)
    copies = [copy.deepcopy(sight), pickle.loads(pickle.dumps(sight))]
    for snap in snaps[40:]:
        for s in (sight, *copies):
            s.step(snap)
        for c in copies:
            assert c.blobs.tobytes() == sight.blobs.tobytes() and np.array_equal(c.states, sight.states)
            assert np.array_equal(c.kinds, sight.kinds) and np.array_equal(
                c.corrupted_frames, sight.corrupted_frames
            )
    assert sight.corrupted_frames.sum() > 0  # the link spoilt frames meanwhile: its state was copied too
