"""The paper's discrete states (section 4.1 and 5.1), made from tracker blobs.

Numbering (stable; :func:`describe_state` names any id in words):

* **ball substate** ``0..11``: ``position * 3 + size`` for a seen ball, position
  0 left / 1 centre / 2 right, size 0 small (far) / 1 medium / 2 large (near); then
  ``9`` unseen, ``10`` lost-into-left, ``11`` lost-into-right.
* **goal substate** ``0..29``: ``position * 9 + size * 3 + orientation`` for a seen goal,
  orientation 0 seen-from-left (its left post looks taller), 1 frontal, 2 seen-from-right;
  then ``27`` unseen, ``28`` lost-into-left, ``29`` lost-into-right.
* **shooting state** ``0..359`` = ``ball_sub * 30 + goal_sub``.
* **opponent substate** ``0..11``: like the ball's (section 5.1: "in the same manner to the
  substate of the ball"): ``position * 3 + size``, ``9`` unseen, ``10`` lost-into-left,
  ``11`` lost-into-right. The opponent is the largest black region (all robots are black;
  the paper ignored several robots in view, and so do the states).
* **occluded** (section 5.1): the ball is not seen now, was seen last frame (or was
  already occluded), and a robot now stands where the ball was (same position class).

"Lost into left/right" is memory: a seen ball (goal, robot) that disappears while in the
left (right) third becomes lost-into-left (right) and stays so until seen again; one that
vanishes from the centre (behind a robot, or a black-and-white frame) becomes unseen.

Classification uses angles, so it does not depend on the image resolution: the
*position* is the bearing of the blob centre (the middle third of the perspective image,
``|bearing| <= atan(width / 6 / f)``; within +-30 degrees for the mirror), the *size* the
blob's angular height in radians (bounding-box height over focal length, or the mirror's
elevation span; for the ball the larger of width and height, so a ball cut by the image
edge or a robot keeps its size), the *orientation* the log ratio of the post heights.
The thresholds are the fields of :class:`StateThresholds` (L: chosen so that "large"
means about within reach, "small" across the half).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.field import ATTACKER
from robocup97.vision import geometry as g
from robocup97.vision.camera import ATTACKER_CAMERA

# The attacker views inline the geometry kernels.
jitcache.guard(__file__)

BALL_STATES = 12
GOAL_STATES = 30
OPPONENT_STATES = 12
SHOOTING_STATES = BALL_STATES * GOAL_STATES

BALL_UNSEEN, BALL_LOST_LEFT, BALL_LOST_RIGHT = 9, 10, 11
GOAL_UNSEEN, GOAL_LOST_LEFT, GOAL_LOST_RIGHT = 27, 28, 29
OPP_UNSEEN, OPP_LOST_LEFT, OPP_LOST_RIGHT = 9, 10, 11
LEFT, CENTRE, RIGHT = 0, 1, 2
SMALL, MEDIUM, LARGE = 0, 1, 2
FROM_LEFT, FRONTAL, FROM_RIGHT = 0, 1, 2


@dataclass(frozen=True)
class StateThresholds:
    """Where one class ends and the next begins (all L, see the module docstring).

    Sizes are angular heights in radians (about object size / distance). For the
    default wide lens the ball (0.21 m) is *large* when it lies within about 0.5 m of
    the robot's centre, i.e. at the plate or within 15 cm of it (1.0 rad touching it,
    0.62 at 0.5 m: "large" is "mine to push or turn with", which the shooting policy
    needs to know), and *medium* within about 1.2 m; the goal (0.5 m high) within
    1.4 m / 3.6 m, a robot (0.3 m) within 1 m / 2.5 m.
    """

    ball_medium: float = 0.20
    ball_large: float = 0.60
    goal_medium: float = 0.14
    goal_large: float = 0.35
    robot_medium: float = 0.12
    robot_large: float = 0.30
    #: |log(left half's mean height / right half's)| above which the goal is seen at an angle.
    orientation_log_ratio: float = 0.1
    #: Smallest angular height (radians) of a goal whose orientation can be judged;
    #: a smaller goal (a few pixels) counts as frontal.
    orientation_min_size: float = 0.15
    #: Half-width of the centre sector of the mirror camera (radians).
    omni_centre_half_angle: float = math.radians(30.0)
    #: Hysteresis: a seen object keeps last frame's class until it is this far past the
    #: boundary (size: a fraction of the boundary; bearing: radians; orientation: log
    #: ratio). Pixel quantisation and the robot's own small motions otherwise flip a
    #: blob on a boundary back and forth, and each flip is a state change that ends an
    #: action (held primitives) and costs a discount step (docs/learning.md, the states).
    size_hysteresis: float = 0.3
    bearing_hysteresis: float = 0.1
    orientation_hysteresis: float = 0.2


THRESHOLDS = StateThresholds()
#: Half-width of the centre third of the default perspective camera (radians).
PERSP_CENTRE_HALF_ANGLE: float = math.atan((ATTACKER_CAMERA.width / 6.0) / ATTACKER_CAMERA.focal)
OMNI_CENTRE_HALF_ANGLE: float = THRESHOLDS.omni_centre_half_angle

_BM, _BL = THRESHOLDS.ball_medium, THRESHOLDS.ball_large
_GM, _GL = THRESHOLDS.goal_medium, THRESHOLDS.goal_large
_RM, _RL = THRESHOLDS.robot_medium, THRESHOLDS.robot_large
_ORIENT = THRESHOLDS.orientation_log_ratio
_ORIENT_MIN = THRESHOLDS.orientation_min_size
_HS, _HB, _HO = THRESHOLDS.size_hysteresis, THRESHOLDS.bearing_hysteresis, THRESHOLDS.orientation_hysteresis
# Body numbers of the default attacker (from robocup97.field), as numba constants.
ATTACKER_CAMERA_HEIGHT: float = ATTACKER.camera_height
ATTACKER_LENGTH: float = ATTACKER.length
ATTACKER_WIDTH: float = ATTACKER.width


# --- classifiers --------------------------------------------------------------------------------


@njit(cache=True)
def position_class(bearing, centre_half_angle, held=-1, margin=0.0):
    """0 left, 1 centre, 2 right, from the bearing (CCW positive, so left is positive).

    ``held`` is the class of the previous frame (-1: none); its range is widened by
    ``margin`` radians, so a blob sitting on a boundary does not flip the state frame by frame.
    """
    c = centre_half_angle
    left_from = c - margin if held == LEFT else c + margin * (held == CENTRE)
    right_from = c - margin if held == RIGHT else c + margin * (held == CENTRE)
    if bearing > left_from:
        return LEFT
    if bearing < -right_from:
        return RIGHT
    return CENTRE


@njit(cache=True)
def size_class(size, medium_from, large_from, held=-1, margin=0.0):
    """0 small (far), 1 medium, 2 large (near), from an angular size in radians.

    ``held`` (the previous frame's class, -1: none) keeps its range widened by the
    relative ``margin`` (0.3: a boundary moves by 30 % of its size).
    """
    if held == SMALL:
        medium_from *= 1.0 + margin
    elif held == MEDIUM:
        medium_from *= 1.0 - margin
        large_from *= 1.0 + margin
    elif held == LARGE:
        large_from *= 1.0 - margin
    if size >= large_from:
        return LARGE
    if size >= medium_from:
        return MEDIUM
    return SMALL


@njit(cache=True)
def orientation_class(left_h, right_h, log_ratio, held=-1, margin=0.0):
    """0 seen-from-left (left post taller), 1 frontal, 2 seen-from-right (``held``, ``margin``: as
    :func:`position_class`, on the log ratio of the post heights)."""
    if left_h <= 0.0 or right_h <= 0.0:
        return FROM_LEFT if left_h > right_h else (FROM_RIGHT if right_h > left_h else FRONTAL)
    q = math.log(left_h / right_h)
    from_left = log_ratio - margin if held == FROM_LEFT else log_ratio + margin * (held == FRONTAL)
    from_right = log_ratio - margin if held == FROM_RIGHT else log_ratio + margin * (held == FRONTAL)
    if q > from_left:
        return FROM_LEFT
    if q < -from_right:
        return FROM_RIGHT
    return FRONTAL


@njit(cache=True)
def lost_substate(prev_sub, n_seen, unseen):
    """The substate of an object not seen now, given its previous substate.

    ``n_seen`` is the number of seen substates (9 or 27, laid out position-major);
    ``unseen`` the id of "unseen" (lost-left and lost-right follow it).
    """
    if 0 <= prev_sub < n_seen:
        pos = prev_sub // (n_seen // 3)
        if pos == LEFT:
            return unseen + 1
        if pos == RIGHT:
            return unseen + 2
        return unseen
    if prev_sub == unseen + 1 or prev_sub == unseen + 2:
        return prev_sub
    return unseen


@njit(cache=True)
def _held(prev_sub, n_seen, stride):
    """The class a seen substate held in the previous frame (``prev_sub // stride % 3``), or -1."""
    return (prev_sub // stride) % 3 if 0 <= prev_sub < n_seen else -1


@njit(cache=True)
def ball_substate(seen, bearing, size, prev_sub, centre_half_angle, medium_from, large_from):
    """Ball substate 0..11 from the ball blob's bearing and angular size (see module doc)."""
    if seen:
        return position_class(bearing, centre_half_angle, _held(prev_sub, 9, 3), _HB) * 3 + size_class(
            size, medium_from, large_from, _held(prev_sub, 9, 1), _HS
        )
    return lost_substate(prev_sub, 9, BALL_UNSEEN)


@njit(cache=True)
def goal_substate(
    seen, bearing, size, left_h, right_h, prev_sub, centre_half_angle, medium_from, large_from, log_ratio
):
    """Goal substate 0..29 from the goal blob (bearing, angular height, post heights)."""
    if seen:
        if size >= _ORIENT_MIN:
            orient = orientation_class(left_h, right_h, log_ratio, _held(prev_sub, 27, 1), _HO)
        else:
            orient = FRONTAL
        return (
            position_class(bearing, centre_half_angle, _held(prev_sub, 27, 9), _HB) * 9
            + size_class(size, medium_from, large_from, _held(prev_sub, 27, 3), _HS) * 3
            + orient
        )
    return lost_substate(prev_sub, 27, GOAL_UNSEEN)


@njit(cache=True)
def opponent_substate(seen, bearing, size, prev_sub, centre_half_angle, medium_from, large_from):
    """Opponent substate 0..11 (like the ball's) from the largest black blob."""
    return ball_substate(seen, bearing, size, prev_sub, centre_half_angle, medium_from, large_from)


@njit(cache=True)
def occluded_situation(ball_seen, prev_ball_sub, prev_occluded, opp_sub):
    """Section 5.1's "occluded": the ball vanished where an opponent now is (from the previous state)."""
    if ball_seen or opp_sub >= 9:
        return False
    opp_pos = opp_sub // 3
    if 0 <= prev_ball_sub < 9:
        return prev_ball_sub // 3 == opp_pos
    return prev_occluded


@njit(cache=True)
def blob_size(blob, scale):
    """Angular size (radians) of a blob: its span over the camera's pixels per radian.

    ``scale`` is the focal length for a perspective camera, the mirror's pixels per
    radian of elevation for the omnidirectional one.
    """
    return blob[g.SPAN] / scale


# --- from blobs to states ------------------------------------------------------------------------

#: Columns of a state row (the ``state`` observation): see :func:`substates`.
STATE_FIELDS: tuple[str, ...] = ("shooting_state", "ball", "goal", "opponent", "occluded")
#: Columns of a robot's tracker memory.
MEMORY_FIELDS: tuple[str, ...] = ("ball", "goal", "opponent", "occluded")
#: Memory of a robot that has seen nothing yet.
FRESH_MEMORY: tuple[int, int, int, int] = (BALL_UNSEEN, GOAL_UNSEEN, OPP_UNSEEN, 0)


@njit(cache=True)
def substates(blobs, omni, scale, memory, out):
    """States of one robot from its tracker blobs (``(6, 13)``, slots of ``geometry.SLOTS``).

    ``omni`` selects the mirror's centre sector, ``scale`` is the camera's pixels per
    radian (:func:`blob_size`); ``memory`` (int64[4]: previous ball, goal, opponent
    substates and occluded flag) is read and updated. ``out`` (int64[5]) receives
    shooting state id, ball, goal and opponent substates and the occluded flag.
    """
    centre = OMNI_CENTRE_HALF_ANGLE if omni else PERSP_CENTRE_HALF_ANGLE
    ball, goal, opp = blobs[g.SLOT_BALL], blobs[g.SLOT_TARGET], blobs[g.SLOT_ROBOTS]
    b = ball_substate(ball[g.SEEN] > 0, ball[g.BEARING], blob_size(ball, scale), memory[0], centre, _BM, _BL)
    q = goal_substate(
        goal[g.SEEN] > 0, goal[g.BEARING], blob_size(goal, scale), goal[g.LEFT_H], goal[g.RIGHT_H], memory[1],
        centre, _GM, _GL, _ORIENT,
    )  # fmt: skip
    o = opponent_substate(opp[g.SEEN] > 0, opp[g.BEARING], blob_size(opp, scale), memory[2], centre, _RM, _RL)
    occ = occluded_situation(ball[g.SEEN] > 0, memory[0], memory[3] > 0, o)
    memory[0], memory[1], memory[2], memory[3] = b, q, o, 1 if occ else 0
    out[0], out[1], out[2], out[3], out[4] = b * GOAL_STATES + q, b, q, o, 1 if occ else 0


@njit(cache=True)
def all_substates(blobs, omni, persp_scale, omni_scale, memory, out):
    """:func:`substates` for every robot of a step: blobs (n, 6, 13), memory (n, 4), out (n, 5)."""
    for k in range(blobs.shape[0]):
        substates(blobs[k], omni[k], omni_scale if omni[k] else persp_scale, memory[k], out[k])


# --- the shared kernels for the default attacker camera ------------------------------------------


#: ``refine`` for a view with no mirror camera (the argument is read for mirrors only).
_NO_REFINE = (0.0, 0.0, 0.0, 0.0)


def mirror_refine(pixels_per_radian: float, thresholds: StateThresholds = THRESHOLDS) -> tuple:
    """The ``refine`` argument of :func:`geometry.all_blobs` for a mirror camera."""
    return (
        thresholds.omni_centre_half_angle,
        thresholds.robot_medium * pixels_per_radian,
        thresholds.robot_large * pixels_per_radian,
        g.MIRROR_REFINE_MARGIN_PX,
    )


@njit(cache=True)
def _attacker_view(rx, ry, rh, bx, by, goal_sign, robots, memory):
    """Geometric blobs and states of a default attacker (robot 0 of ``robots``) shooting at goal_sign."""
    cams = np.empty((1, 6))
    cams[0, 0], cams[0, 1] = g.camera_pose(rx, ry, rh, g.P_OFFSET)
    cams[0, 2], cams[0, 3], cams[0, 4], cams[0, 5] = (
        ATTACKER_CAMERA_HEIGHT,
        0.0,
        0.0,
        goal_sign * g.HALF_LENGTH,
    )
    blobs = np.empty((1, g.N_SLOTS, g.BLOB_SIZE))
    g.all_blobs(
        cams, robots, bx, by, g.BALL_R, g.GOAL_HALF_W, g.GOAL_H, g.HALF_LENGTH,
        (g.PF, g.PU0, g.PVH, g.PW, g.PH), (g.OR_, g.OEMIN, g.OEMAX), g.OMNI_RAYS, _NO_REFINE, blobs,
    )  # fmt: skip
    out = np.empty(5, np.int64)
    substates(blobs[0], False, g.PF, memory, out)
    return out


@njit(cache=True)
def shooting_state(rx, ry, rh, bx, by, goal_sign, prev_ball_sub, prev_goal_sub):
    """The shooting state of a default attacker, from its pose and the ball, with no other robots.

    ``(rx, ry, rh)`` robot centre and heading (radians, CCW from +x); ``(bx, by)`` the
    ball; ``goal_sign`` -1 for the blue goal at -x or +1 for the yellow goal at +x (the
    goal it shoots at); ``prev_*_sub`` the previous substates (use 9 and 27 at the start).
    Returns ``(state_id, ball_sub, goal_sub)`` with ``state_id = ball_sub * 30 + goal_sub``.
    Same camera, field and thresholds as the env's geometric path with ``clean`` noise.
    """
    robots = np.empty((1, 6))
    robots[0, 0], robots[0, 1], robots[0, 2] = rx, ry, rh
    robots[0, 3], robots[0, 4], robots[0, 5] = ATTACKER_LENGTH, ATTACKER_WIDTH, ATTACKER_CAMERA_HEIGHT
    memory = np.array([prev_ball_sub, prev_goal_sub, OPP_UNSEEN, 0], np.int64)
    out = _attacker_view(rx, ry, rh, bx, by, goal_sign, robots, memory)
    return out[0], out[1], out[2]


@njit(cache=True)
def avoid_state(
    rx, ry, rh, bx, by, goal_sign, ox, oy, oh, prev_ball_sub, prev_goal_sub, prev_opp_sub, prev_occluded
):
    """Shooting state plus one opponent robot (a default attacker body at (ox, oy) heading oh).

    The opponent can hide the ball and the goal's posts. Returns
    ``(state_id, ball_sub, goal_sub, opp_sub, occluded)``; start with prev 9, 27, 9, False.
    """
    robots = np.empty((2, 6))
    robots[0, 0], robots[0, 1], robots[0, 2] = rx, ry, rh
    robots[1, 0], robots[1, 1], robots[1, 2] = ox, oy, oh
    for k in range(2):
        robots[k, 3], robots[k, 4], robots[k, 5] = ATTACKER_LENGTH, ATTACKER_WIDTH, ATTACKER_CAMERA_HEIGHT
    memory = np.array([prev_ball_sub, prev_goal_sub, prev_opp_sub, 1 if prev_occluded else 0], np.int64)
    out = _attacker_view(rx, ry, rh, bx, by, goal_sign, robots, memory)
    return out[0], out[1], out[2], out[3], out[4] > 0


# --- naming ---------------------------------------------------------------------------------------

_POS = ("left", "centre", "right")
_SIZE = ("small", "medium", "large")
_ORIENT_NAMES = ("seen from the left", "frontal", "seen from the right")


def _describe_position_size(noun: str, sub: int, count: int) -> str:
    """A ball-like substate (3 positions x 3 sizes, then unseen / lost left / lost right)."""
    _check(sub, count, f"{noun} substate")
    if sub < 9:
        return f"{noun} {_POS[sub // 3]} {_SIZE[sub % 3]}"
    return (f"{noun} unseen", f"{noun} lost into left", f"{noun} lost into right")[sub - 9]


def describe_ball(sub: int) -> str:
    """The ball substate in words, e.g. ``"ball centre large"``."""
    return _describe_position_size("ball", sub, BALL_STATES)


def describe_goal(sub: int) -> str:
    """The goal substate in words, e.g. ``"goal left medium frontal"``."""
    _check(sub, GOAL_STATES, "goal substate")
    if sub < 27:
        return f"goal {_POS[sub // 9]} {_SIZE[(sub // 3) % 3]} {_ORIENT_NAMES[sub % 3]}"
    return ("goal unseen", "goal lost into left", "goal lost into right")[sub - 27]


def describe_opponent(sub: int) -> str:
    """The opponent substate in words, e.g. ``"opponent left small"``."""
    return _describe_position_size("opponent", sub, OPPONENT_STATES)


def describe_state(state_id: int) -> str:
    """A shooting state id 0..359 in words: ``"ball centre large, goal centre small frontal"``."""
    _check(state_id, SHOOTING_STATES, "shooting state id")
    return f"{describe_ball(state_id // GOAL_STATES)}, {describe_goal(state_id % GOAL_STATES)}"


def split_state(state_id: int) -> tuple[int, int]:
    """``(ball_sub, goal_sub)`` of a shooting state id."""
    _check(state_id, SHOOTING_STATES, "shooting state id")
    return state_id // GOAL_STATES, state_id % GOAL_STATES


def _check(value: int, n: int, what: str) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 0 <= value < n:
        raise ValueError(f"{what} must be an int in [0, {n}), got {value!r}")
