"""What the geometric kernels exchange: the blob vector, the tracker's slots, the robots'
silhouette rows, the shared scratch, and the default camera and field numbers.

Blob vector (``float64[13]``, fields :data:`BLOB_FIELDS`, pixel units):
``seen`` (0/1), ``cx, cy`` (the blob's centre: bounding-box centre for the perspective
camera, centroid for the mirror), ``x0, y0, x1, y1`` (bounding box, ``x1``/``y1``
exclusive), ``area`` (pixels), ``left_h, right_h`` (extent of the blob at its leftmost
and rightmost columns: the goal's apparent post heights; for the mirror, the radial
extent at the two bearing ends, left = counter-clockwise), ``bearing`` (radians, CCW
from the heading, of the blob centre), ``elevation`` (radians above the horizon, of the
blob centre), ``span`` (pixels: the blob's apparent height, i.e. bounding-box height,
for the ball the larger of width and height; for the mirror the largest radial extent).
"""

from __future__ import annotations

import math

from robocup97.field import WORLD
from robocup97.vision.camera import ATTACKER_CAMERA, GOALIE_CAMERA

BLOB_FIELDS: tuple[str, ...] = (
    "seen", "cx", "cy", "x0", "y0", "x1", "y1", "area", "left_h", "right_h", "bearing", "elevation", "span",
)  # fmt: skip
SEEN, CX, CY, X0, Y0, X1, Y1, AREA, LEFT_H, RIGHT_H, BEARING, ELEVATION, SPAN = range(13)
BLOB_SIZE = len(BLOB_FIELDS)

#: Smallest blob, in pixels, that the tracker reports (L: below it a region is noise).
MIN_AREA: float = 2.0
#: Rows of the float scratch the kernels share (made by :func:`all_blobs`, used one
#: kernel at a time): rows 0-5 for a kernel's own arrays (the raster's only 0-4, since it
#: hands rows 5-6 on to :func:`omni_pixel_features`), row 7 for all_blobs' region box.
SCRATCH_ROWS: int = 8
#: Strips across a goal mouth when integrating its mirror image.
OMNI_GOAL_STRIPS: int = 16
TWO_PI: float = 2.0 * math.pi
#: Lens near plane (m): geometry closer than this in front of the lens is clipped.
NEAR: float = 0.02

# Module constants for the default cameras and field, read by the scalar kernels.
PF: float = ATTACKER_CAMERA.focal
PU0: float = ATTACKER_CAMERA.centre_u
PVH: float = ATTACKER_CAMERA.horizon_v
PW: float = float(ATTACKER_CAMERA.width)
PH: float = float(ATTACKER_CAMERA.height)
P_OFFSET: float = ATTACKER_CAMERA.forward_offset
OR_: float = GOALIE_CAMERA.radius
OEMIN: float = GOALIE_CAMERA.elevation_min
OEMAX: float = GOALIE_CAMERA.elevation_max
BALL_R: float = WORLD.ball.radius
HALF_LENGTH: float = WORLD.field.half_length
GOAL_HALF_W: float = WORLD.field.goal_width / 2.0
GOAL_H: float = WORLD.field.goal_height

#: What a robot's tracker reports each frame: one blob per slot (see :func:`all_blobs`).
SLOTS: tuple[str, ...] = ("ball", "target goal", "own goal", "robot 1", "robot 2", "robot 3")
SLOT_BALL, SLOT_TARGET, SLOT_OWN, SLOT_ROBOTS = 0, 1, 2, 3
N_SLOTS = len(SLOTS)
N_ROBOT_SLOTS = N_SLOTS - SLOT_ROBOTS

#: Columns of a silhouette row (see :func:`persp_silhouettes`).
S_VIS, S_U0, S_U1, S_VT, S_VB, S_DIST, S_BLO, S_BHI, S_ELO, S_EHI, S_AREA = range(11)
SIL_SIZE = 11
#: Image columns cast across a robot to find its silhouette's vertical extent.
SIL_COLUMNS = 8
