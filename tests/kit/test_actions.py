"""Intents to actions: the primitive nearest a (forward, turn) intent, and the drives' top speeds.

The speeds are measured in the full physics and tabled in docs/teams.md ("Driving"):
from first principles a PWS robot runs at its ``max_speed`` with both tracks forward,
turns at (right - left) / track, and a holonomic one at ``max_speed`` in any direction
(a diagonal is not faster) and ``max_turn_rate``, positive counter-clockwise (to its left).
"""

from __future__ import annotations

import pytest

from robocup97.field import ATTACKER
from robocup97.kit.actions import holonomic, pws_primitive
from robocup97.world.drive import PWS_PRIMITIVES

from .speeds import steady

V, TRACK, TURN = ATTACKER.max_speed, ATTACKER.track, ATTACKER.max_turn_rate


@pytest.mark.parametrize(
    ("forward", "turn", "left", "right"),
    [
        (1, 0, 1, 1),
        (0, 1, -1, 1),
        (0, -1, 1, -1),
        (1, 0.5, 0, 1),
        (1, -0.5, 1, 0),
        (-1, 0, -1, -1),
        (0, 0, 0, 0),
    ],
)
def test_an_intent_becomes_the_primitive_of_its_rounded_track_speeds(forward, turn, left, right):
    assert PWS_PRIMITIVES[pws_primitive(forward, turn)].tolist() == [left, right]


def test_a_holonomic_command_is_clipped_to_the_unit_box():
    assert holonomic(2.0, -3.0, 0.5) == (1.0, -1.0, 0.5)


@pytest.mark.parametrize(
    ("primitive", "forward", "turn"),
    [
        (8, V, 0.0),  # both forward
        (0, -V, 0.0),  # both back
        (2, 0.0, 2 * V / TRACK),  # spin left: 6.92 rad/s
        (6, 0.0, -2 * V / TRACK),  # spin right
        (5, V / 2, V / TRACK),  # forward on the right track alone: arcs left
        (7, V / 2, -V / TRACK),
        (1, -V / 2, V / TRACK),  # back on the left track: the nose swings left
        (3, -V / 2, -V / TRACK),
    ],
)
def test_each_pws_primitive_reaches_its_track_speeds(primitive, forward, turn):
    f, _, w = steady(primitive)
    assert f == pytest.approx(forward, abs=0.02) and w == pytest.approx(turn, abs=0.05)


@pytest.mark.parametrize(
    ("command", "forward", "leftward", "turn"),
    [
        ((1, 0, 0), V, 0.0, 0.0),
        ((0, 1, 0), 0.0, V, 0.0),
        ((1, 1, 0), V / 2**0.5, V / 2**0.5, 0.0),  # a diagonal is not faster
        ((0, 0, 1), 0.0, 0.0, TURN),  # a positive turn is counter-clockwise: to the robot's left
        ((0, 0, -1), 0.0, 0.0, -TURN),
    ],
)
def test_a_holonomic_robot_moves_at_its_top_speed_in_any_direction(command, forward, leftward, turn):
    f, lat, w = steady(command, holonomic=True)
    assert (f, lat, w) == pytest.approx((forward, leftward, turn), abs=0.02)
