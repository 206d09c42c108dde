"""Soak: robots at full speed into walls and each other; no NaN, nothing leaves the field."""

import numpy as np

from robocup97.field import WORLD
from robocup97.world.drive import PWS_PRIMITIVES
from robocup97.world.physics import Physics, inside_field
from tests.world.test_physics import SPECS


def test_full_speed_melee_stays_inside_and_finite():
    rng = np.random.default_rng(11)
    p = Physics(SPECS)
    for i in range(10):
        p.place_robot(i, rng.uniform(-3, 3), rng.uniform(-1.5, 1.5), rng.uniform(-3, 3))
    p.place_ball(0.0, 0.0)
    commands = np.zeros((10, 3))
    margin = np.full(10, 0.05)
    for step in range(12_000):
        if step % 45 == 0:  # mostly flat out, forward or back, sometimes spinning
            commands[:, :2] = PWS_PRIMITIVES[rng.choice([0, 8, 8, 8, 2, 6], size=10)]
        p.step(commands)
        if step % 10 == 0:
            assert np.isfinite(p.robots).all() and np.isfinite(p.ball).all()
            assert inside_field(WORLD.field, p.robots[:, 0], p.robots[:, 1], margin).all(), step
            assert inside_field(WORLD.field, p.ball[:1], p.ball[1:2], np.zeros(1)).all(), step
