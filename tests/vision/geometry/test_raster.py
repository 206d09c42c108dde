"""The mirror's pixel counts (omni_raster) and their helpers."""

from __future__ import annotations

import numpy as np

from robocup97.field import WORLD
from robocup97.vision import geometry as g
from robocup97.vision.agreement import LINEUP, random_snapshot
from robocup97.vision.camera import GOALIE_CAMERA
from robocup97.vision.geometry.common import _ray_box_2d
from robocup97.vision.geometry.raster import _slope_run, _slope_window
from robocup97.vision.sight import Sight

GOALIES = [0, 5]
FIELDS = [g.SEEN, g.CX, g.CY, g.X0, g.X1, g.Y0, g.Y1, g.AREA, g.SPAN, g.LEFT_H, g.RIGHT_H]


def _small(blob) -> bool:
    return blob[g.SEEN] > 0 and (blob[g.X1] - blob[g.X0] + 2) * (blob[g.Y1] - blob[g.Y0] + 2) <= g.OMNI_RASTER


def test_mirror_counts_a_small_ball_exactly_as_the_tracker_and_most_small_goals():
    rng = np.random.default_rng(7)
    paths = {p: Sight(LINEUP, GOALIES, WORLD, "clean", p) for p in ("geometric", "pixels")}
    for sight in paths.values():
        sight.reset(np.random.default_rng(0))
    counted = {g.SLOT_BALL: [0, 0], g.SLOT_TARGET: [0, 0], g.SLOT_OWN: [0, 0]}  # [small, identical]
    for _ in range(150):
        snap = random_snapshot(rng)
        for sight in paths.values():
            sight.step(snap)
        fast, pixels = paths["geometric"].blobs, paths["pixels"].blobs
        for k in range(len(GOALIES)):
            for slot, tally in counted.items():
                if _small(pixels[k, slot]):
                    tally[0] += 1
                    tally[1] += int(np.allclose(fast[k, slot, FIELDS], pixels[k, slot, FIELDS], atol=1e-9))
    small_balls, same_balls = counted[g.SLOT_BALL]
    assert small_balls > 100 and same_balls == small_balls  # the same rays, the same pixels
    for slot in (g.SLOT_TARGET, g.SLOT_OWN):
        small, same = counted[slot]
        # A goal split in two by a robot is one region for the count, the larger half for
        # the tracker; a goal first worked out analytically may miss a pixel.
        assert small > 100 and same >= 0.85 * small, (slot, small, same)


def test_slope_run_finds_the_run_of_a_falling_plane_within_a_window():
    rng = np.random.default_rng(3)
    for _ in range(200):
        slopes = np.sort(rng.normal(size=int(rng.integers(0, 30))))[::-1].copy()
        lo, hi = np.sort(rng.normal(size=2))
        a = int(rng.integers(0, len(slopes) + 1))
        b = int(rng.integers(a, len(slopes) + 1))
        i0, i1 = _slope_run(slopes, a, b, lo, hi)
        inside = [i for i in range(a, b) if lo <= slopes[i] <= hi]
        assert list(range(i0, i1)) == inside


def _robot_pixels_brute_force(cam, heading, body, self_index, box):
    """Every pixel of ``box`` (with the raster's border) whose ray meets a robot, one by one."""
    rays, size = GOALIE_CAMERA.rays, GOALIE_CAMERA.size
    x0, x1 = max(int(box[0]) - 1, 0), min(int(box[1]) + 2, size)
    y0, y1 = max(int(box[2]) - 1, 0), min(int(box[3]) + 2, size)
    count = 0
    for y in range(y0, y1):
        for x in range(x0, x1):
            k = rays.column[y * size + x]
            if k < 0:
                continue
            cb, sb, c, sn = np.cos(rays.bearing[k]), np.sin(rays.bearing[k]), np.cos(heading), np.sin(heading)
            dx, dy = c * cb - sn * sb, sn * cb + c * sb  # as the raster turns a plane
            s = rays.slope[y * size + x]
            for j in range(len(body)):
                if j == self_index:
                    continue
                t0, t1 = _ray_box_2d(cam[0], cam[1], dx, dy, body, j)
                lo, hi = _slope_window(t0, t1, cam[2], body[j, 5])
                if lo <= s <= hi:
                    count += 1
                    break
    return count


def test_mirror_robot_count_takes_every_robot_pixel_of_its_box():
    rng = np.random.default_rng(11)
    sight = Sight(LINEUP, GOALIES, WORLD, "clean", "geometric")
    sight.reset(np.random.default_rng(0))
    radius, emin, emax = GOALIE_CAMERA.radius, GOALIE_CAMERA.elevation_min, GOALIE_CAMERA.elevation_max
    work, iwork = np.empty((g.SCRATCH_ROWS, 256)), np.empty((3, len(g.OMNI_RAYS[7])), np.int64)
    checked = 0
    while checked < 40:
        snap = random_snapshot(rng)
        sight.step(snap)
        body = g.body_table(sight._table)
        for k, robot in enumerate(GOALIES):
            cam, heading = sight._cams[k], snap.robots[robot, 2]
            blob = sight.blobs[k, g.SLOT_ROBOTS]
            if not _small(blob):
                continue
            sil = np.zeros((len(LINEUP), g.SIL_SIZE))
            g.omni_silhouettes(cam[0], cam[1], cam[2], heading, body, robot, radius, emin, emax, sil, work)
            # The blob's own box, and a small one inside it that cuts through the robot
            # (its edge pixels' planes lie partly outside the box's bearings).
            cx, cy = int(blob[g.CX]), int(blob[g.CY])
            inner = np.array([cx - 1.0, cx + 1.0, cy - 1.0, cy + 1.0])
            for box in (blob[[g.X0, g.X1, g.Y0, g.Y1]].copy(), inner):
                out = np.zeros(g.BLOB_SIZE)
                g.omni_raster(
                    2, cam[0], cam[1], cam[2], heading, body, robot, sil, 0.0, 0.0, WORLD.ball.radius,
                    WORLD.field.half_length, cam[5], WORLD.field.goal_width / 2, WORLD.field.goal_height,
                    g.OMNI_RAYS, box, radius, emin, emax, out, work, iwork,
                )  # fmt: skip
                expected = _robot_pixels_brute_force(cam, heading, body, robot, box)
                assert out[g.AREA] == (expected if expected >= g.MIN_AREA else 0)
            checked += 1
