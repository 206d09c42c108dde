"""The compile benchmark charges each kernel its own compile time, its callees' left out."""

from __future__ import annotations

import pytest
from numba import njit
from numba.core import event

from robocup97.bench.compile import breakdown, kernel_name


def test_a_callee_compiled_inside_its_caller_is_charged_to_itself_alone():
    # outer: 0 -> 10 s, of which inner 2 -> 5 and, twice, leaf 3 -> 4 inside inner and 6 -> 8.
    events = [
        (0.0, True, "m.outer"),
        (2.0, True, "m.inner"),
        (3.0, True, "n.leaf"),
        (4.0, False, "n.leaf"),
        (5.0, False, "m.inner"),
        (6.0, True, "n.leaf"),
        (8.0, False, "n.leaf"),
        (10.0, False, "m.outer"),
    ]
    b = breakdown(events)
    assert b.exclusive == {"m.outer": 5.0, "m.inner": 2.0, "n.leaf": 3.0}
    assert b.compiles == {"m.outer": 1, "m.inner": 1, "n.leaf": 2}
    assert b.per_room() == {"m": 7.0, "n": 3.0}


def test_areas_are_the_packages_rooms_and_other_packages():
    events = [
        (0.0, True, "robocup97.vision.geometry.mirror.omni_goal"),
        (1.0, False, "robocup97.vision.geometry.mirror.omni_goal"),
        (1.0, True, "robocup97.vision.sight._frame"),
        (3.0, False, "robocup97.vision.sight._frame"),
        (3.0, True, "robocup97.env._pws_commands"),
        (7.0, False, "robocup97.env._pws_commands"),
        (7.0, True, "robocup97_teams.trackies.rule_goalie"),
        (15.0, False, "robocup97_teams.trackies.rule_goalie"),
    ]
    expected = {"robocup97.vision": 3.0, "robocup97.env": 4.0, "robocup97_teams": 8.0}
    assert breakdown(events).per_area() == expected


@pytest.mark.parametrize(
    "events",
    [[(0.0, True, "a"), (1.0, True, "b"), (2.0, False, "a")], [(0.0, True, "a")], [(1.0, False, "a")]],
)
def test_events_out_of_order_or_incomplete_are_refused(events):
    with pytest.raises(ValueError, match="compile events"):
        breakdown(events)


def test_numbas_own_events_name_the_kernels_and_nest():
    @njit(cache=False)
    def _inner_probe(x):
        return x + 1.0

    @njit(cache=False)
    def _outer_probe(x):
        return _inner_probe(x) * 2.0

    with event.install_recorder("numba:compile") as recorder:
        assert _outer_probe(1.0) == 4.0
    events = [(t, e.is_start, kernel_name(e.data)) for t, e in recorder.buffer]
    b = breakdown(events)
    names = {name.rsplit(".", 1)[-1] for name in b.compiles}
    assert {"_inner_probe", "_outer_probe"} <= names
    assert all(seconds > 0.0 for seconds in b.exclusive.values())
