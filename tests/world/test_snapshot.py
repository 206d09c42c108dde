"""The snapshot: the env's per-step constructor gives the dataclass's own object."""

import dataclasses

import numpy as np

from robocup97.field import ATTACKER, GOALIE, WORLD, Side
from robocup97.world.snapshot import Snapshot


def test_of_step_sets_every_field_as_the_constructor_does():
    values = dict(
        step=7, time=7 / 30, ball=np.arange(4.0), robots=np.ones((2, 6)), team=np.array([0, 1]),
        specs=(GOALIE, ATTACKER), attacks=(Side.YELLOW, Side.BLUE), half_fraction=0.25, world=WORLD,
    )  # fmt: skip
    fast = Snapshot.of_step(**values)
    slow = Snapshot(**values)
    assert type(fast) is Snapshot
    # Every dataclass field, so a field added later without of_step fails here.
    assert vars(fast).keys() == {f.name for f in dataclasses.fields(Snapshot)}
    for name, value in values.items():
        assert getattr(fast, name) is value is getattr(slow, name)
    assert fast.target_goal(1) is Side.BLUE and fast.own_goal(0) is Side.BLUE
    try:
        fast.step = 8
    except dataclasses.FrozenInstanceError:
        pass
    else:
        raise AssertionError("a snapshot made by of_step can be changed")
