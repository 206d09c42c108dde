"""The robots' plates: pieces, centre lines and their checks (robocup97.field)."""

from __future__ import annotations

import dataclasses
import math

import pytest

from robocup97.field import ATTACKER, CAR, GOALIE, Plate, RobotSpec


def test_a_flat_plate_is_one_bar_across_the_front():
    (bar,) = CAR.plate_pieces()
    hl, t, half = CAR.length / 2, CAR.plate_thickness, CAR.plate_length / 2
    assert bar == [(hl, -half), (hl + t, -half), (hl + t, half), (hl, half)]
    assert CAR.plate_segments() == [pytest.approx((hl + t / 2, -half, hl + t / 2, half))]


def test_the_attackers_wings_flare_forward_and_out_from_the_plate_corners():
    _, right, left = ATTACKER.plate_pieces()
    hl, t = ATTACKER.length / 2, ATTACKER.plate_thickness
    a, w = math.radians(ATTACKER.plate_wing_angle), ATTACKER.plate_wing_length
    for side, wing in ((-1, right), (1, left)):
        assert wing[0] == pytest.approx((hl + t, side * ATTACKER.plate_length / 2))
        tip = wing[3]
        # The wing's inner edge: its length and its angle out from straight ahead.
        assert math.dist(wing[0], tip) == pytest.approx(w)
        assert math.atan2(side * (tip[1] - wing[0][1]), tip[0] - wing[0][0]) == pytest.approx(a)
    assert [pytest.approx((x, -y)) for x, y in left] == right  # mirror images
    # The centre lines lie inside the pieces, one per piece, each as long as its piece.
    segments = ATTACKER.plate_segments()
    assert len(segments) == 3
    assert math.dist(segments[1][:2], segments[1][2:]) == pytest.approx(w)


def test_the_goalies_plate_runs_along_its_left_flank():
    assert GOALIE.plate is Plate.SIDE
    (bar,) = GOALIE.plate_pieces()
    assert min(y for _, y in bar) == pytest.approx(GOALIE.width / 2)


def test_a_robot_without_a_plate_has_no_pieces():
    assert dataclasses.replace(CAR, plate=Plate.NONE).plate_pieces() == []


@pytest.mark.parametrize(
    ("field", "value"), [("plate_wing_length", -0.1), ("plate_wing_angle", 95.0), ("plate_wing_angle", -5.0)]
)
def test_bad_wings_are_refused_by_name(field, value):
    with pytest.raises(ValueError, match=field):
        RobotSpec(**{field: value})
