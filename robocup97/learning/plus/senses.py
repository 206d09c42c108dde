"""What a ``trackies_plus`` attacker sees: the paper's substates, plus ball motion and memory.

One function, :func:`plus_state`, makes the state from the colour tracker's blobs of one
frame (pixel units, the slots of :mod:`robocup97.vision.geometry`) and the robot's own
memory. The training world calls it on the geometric blobs of its robot
(:func:`world_blobs`, the same kernels and camera as the env's geometric vision path);
the team calls it on the ``blobs`` observation of each attacker
(:func:`pixel_blobs` undoes the observation's normalisation). Nothing else decides what
the learner's states mean.

The state (``PLUS_STATES`` = 36 ball situations x 30 goal substates):

* the goal: the paper's goal substate (0..29, :mod:`robocup97.vision.states`);
* a seen ball: the paper's ball substate (0..8) and whether it is **receding** (its
  apparent size shrank by :data:`RECEDING_PX` pixels or more over the last
  :data:`MOTION_FRAMES` frames: a ball rolling off the plate, which the paper's "large"
  cannot tell from a ball on it);
* an unseen ball: the paper's unseen / lost-into-left / lost-into-right, times **how long
  ago** it was seen (:data:`SINCE_BINS`) and whether it was **large** then (last seen at
  the plate: probably still under the camera, versus lost somewhere on the field).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.vision import geometry as g
from robocup97.vision.camera import ATTACKER_CAMERA
from robocup97.vision.states import (
    ATTACKER_CAMERA_HEIGHT,
    ATTACKER_LENGTH,
    ATTACKER_WIDTH,
    BALL_UNSEEN,
    FRESH_MEMORY,
    GOAL_STATES,
    LARGE,
    substates,
)

# The state kernel inlines the vision's kernels.
jitcache.guard(__file__)

#: Seen ball substates of the paper (position x size).
BALL_SEEN_STATES: int = 9
#: Frames over which the ball's apparent size is compared, and the shrink (pixels of span)
#: that makes it receding (L: a ball rolling off the plate at 0.2 m/s shrinks by ~3 px in
#: 3 frames; one pixel of quantisation does not trigger it).
MOTION_FRAMES: int = 3
RECEDING_PX: float = 2.0
#: Upper ends (frames, exclusive) of the "seen how long ago" classes of an unseen ball:
#: under 0.5 s, under 2 s, longer.
SINCE_BINS: tuple[int, int] = (15, 60)
#: Ball situations: 9 seen x {steady, receding} + 3 unseen kinds x 3 ages x {was large, not}.
BALL_PLUS: int = BALL_SEEN_STATES * 2 + 3 * 3 * 2
PLUS_STATES: int = BALL_PLUS * GOAL_STATES
#: Name of the state numbering (the model's rows).
PLUS_SPACE: str = "plus"

#: Memory slots (int64): the paper's substate memory (ball, goal, opponent, occluded),
#: frames since the ball was seen, the last seen ball substate (-1 never), then the
#: ball's span (pixels x 16, rounded) in the last MOTION_FRAMES frames (-1: not seen).
M_SINCE, M_LAST_BALL, M_SPANS = 4, 5, 6
MEMORY_SIZE: int = M_SPANS + MOTION_FRAMES
#: Largest "frames since seen" kept (beyond the last bin it makes no difference).
SINCE_CAP: int = 10_000
_SPAN_SCALE = 16.0
_SINCE0, _SINCE1 = SINCE_BINS


def fresh_memory() -> np.ndarray:
    """The memory of a robot that has seen nothing yet (call at every kick-off / episode start)."""
    memory = np.full(MEMORY_SIZE, -1, dtype=np.int64)
    memory[:4] = FRESH_MEMORY
    memory[M_SINCE] = SINCE_CAP
    return memory


@njit(cache=True)
def reset_memory(memory: np.ndarray) -> None:
    """:func:`fresh_memory` in place (for the numba loops)."""
    memory[:] = -1
    memory[0], memory[1], memory[2], memory[3] = BALL_UNSEEN, 27, 9, 0
    memory[M_SINCE] = SINCE_CAP


@njit(cache=True)
def plus_state(blobs: np.ndarray, memory: np.ndarray, out: np.ndarray) -> int:
    """The plus state id of one frame: ``blobs`` (6, 13) in pixels; ``memory`` (see
    :func:`fresh_memory`) is read and updated; ``out`` (int64[5]) receives the paper's
    state row (shooting id, ball, goal, opponent substates, occluded) as a by-product."""
    substates(blobs, False, g.PF, memory[:4], out)
    ball, goal = out[1], out[2]
    seen = blobs[g.SLOT_BALL, g.SEEN] > 0
    oldest = memory[M_SPANS + MOTION_FRAMES - 1]
    for k in range(MOTION_FRAMES - 1, 0, -1):
        memory[M_SPANS + k] = memory[M_SPANS + k - 1]
    if seen and ball < BALL_SEEN_STATES:
        span = int(blobs[g.SLOT_BALL, g.SPAN] * _SPAN_SCALE + 0.5)  # spans are >= 0
        memory[M_SPANS] = span
        receding = oldest >= 0 and span <= oldest - RECEDING_PX * _SPAN_SCALE
        memory[M_SINCE] = 0
        memory[M_LAST_BALL] = ball
        situation = ball * 2 + (1 if receding else 0)
    else:
        memory[M_SPANS] = -1
        since = min(memory[M_SINCE] + 1, SINCE_CAP)
        memory[M_SINCE] = since
        age = 0 if since < _SINCE0 else (1 if since < _SINCE1 else 2)
        last = memory[M_LAST_BALL]
        was_large = 1 if last >= 0 and last % 3 == LARGE else 0
        kind = min(max(ball - BALL_UNSEEN, 0), 2)
        situation = BALL_SEEN_STATES * 2 + (kind * 3 + age) * 2 + was_large
    return situation * GOAL_STATES + goal


@njit(cache=True)
def world_blobs(robot: np.ndarray, ball: np.ndarray, goal_sign: float, blobs: np.ndarray) -> None:
    """The default attacker's geometric blobs (pixels) for the training world's robot and ball,
    shooting at ``goal_sign``: the camera, kernels and field of the env's geometric path
    (clean link, no other robot)."""
    rx, ry, rh = robot[0], robot[1], robot[2]
    cams = np.empty((1, 6))
    cams[0, 0], cams[0, 1] = g.camera_pose(rx, ry, rh, g.P_OFFSET)
    cams[0, 2], cams[0, 3], cams[0, 4], cams[0, 5] = (
        ATTACKER_CAMERA_HEIGHT,
        0.0,
        0.0,
        goal_sign * g.HALF_LENGTH,
    )
    robots = np.empty((1, 6))
    robots[0, 0], robots[0, 1], robots[0, 2] = rx, ry, rh
    robots[0, 3], robots[0, 4], robots[0, 5] = ATTACKER_LENGTH, ATTACKER_WIDTH, ATTACKER_CAMERA_HEIGHT
    g.all_blobs(
        cams, robots, ball[0], ball[1], g.BALL_R, g.GOAL_HALF_W, g.GOAL_H, g.HALF_LENGTH,
        (g.PF, g.PU0, g.PVH, g.PW, g.PH), (g.OR_, g.OEMIN, g.OEMAX), g.OMNI_RAYS, (0.0, 0.0, 0.0, 0.0),
        blobs,
    )  # fmt: skip


def _blob_divisors() -> np.ndarray:
    """Per-field divisors of an attacker's ``blobs`` observation (robocup97.vision.observe)."""
    w, h = float(ATTACKER_CAMERA.width), float(ATTACKER_CAMERA.height)
    div = np.ones(g.BLOB_SIZE)
    div[[g.CX, g.X0, g.X1]] = w
    div[[g.CY, g.Y0, g.Y1, g.LEFT_H, g.RIGHT_H]] = h
    div[g.AREA] = w * h
    div[g.SPAN] = max(w, h)
    return div


_DIVISORS = _blob_divisors()


def pixel_blobs(observation: np.ndarray) -> np.ndarray:
    """An attacker's ``blobs`` observation (78 float32) back in pixels, shaped (6, 13)."""
    values = np.asarray(observation, dtype=np.float64)
    if values.shape != (g.N_SLOTS * g.BLOB_SIZE,):
        raise ValueError(
            f"a blobs observation has {g.N_SLOTS * g.BLOB_SIZE} values, got shape {values.shape}"
        )
    return values.reshape(g.N_SLOTS, g.BLOB_SIZE) * _DIVISORS
