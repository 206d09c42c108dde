"""The mirror's image geometry and ray tables."""

from __future__ import annotations

import numpy as np

from robocup97.vision import geometry as g
from robocup97.vision.camera import GOALIE_CAMERA


def test_the_mirror_planes_hold_every_pixel_inside_the_mirror_once_by_falling_slope():
    start, slope, pixel = g.OMNI_RAYS[5:8]
    xs = np.arange(GOALIE_CAMERA.size) + 0.5 - GOALIE_CAMERA.radius
    inside = np.flatnonzero(np.hypot(*np.meshgrid(xs, xs)).ravel() < GOALIE_CAMERA.radius)
    assert start[-1] == len(pixel) == len(inside)
    assert sorted(pixel.tolist()) == inside.tolist()
    for k in range(len(start) - 1):
        assert np.all(np.diff(slope[start[k] : start[k + 1]]) <= 0.0)
