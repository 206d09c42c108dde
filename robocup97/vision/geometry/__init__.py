"""The geometric fast path: the colour tracker's blobs computed analytically from a world pose.

Instead of drawing an image and thresholding it, these numba kernels project the known
shapes (the ball's sphere, the goal mouth's 1.5 x 0.5 m rectangle, the robots' black
boxes) through the same camera models as :mod:`robocup97.vision.camera` and return the
blob the tracker would report, in the same layout (:data:`BLOB_FIELDS`, pixel units).

One room per concern; everything documented is importable from here:

* :mod:`~robocup97.vision.geometry.layout`: the blob vector, the slots, the silhouette
  rows, the shared scratch and the default camera and field numbers (no kernels);
* :mod:`~robocup97.vision.geometry.common`: small kernels both cameras use (pixel grid,
  column intervals, fast angles, the body table and footprints);
* :mod:`~robocup97.vision.geometry.perspective`: the attackers' wide-lens camera;
* :mod:`~robocup97.vision.geometry.mirror`: the goalies' mirror (analytic blobs, the
  features of an image region, the ray tables);
* :mod:`~robocup97.vision.geometry.raster`: small mirror regions counted on its pixel
  grid, and when that is worth it;
* :mod:`~robocup97.vision.geometry.frame`: :func:`all_blobs`, every observing robot in
  one step.

Every kernel is ``@njit(cache=True)`` with scalar and array arguments only, so other
numba code (the training world) calls the very same functions the env uses. Signatures
are documented in ``docs/vision-kernel-api.md``.
"""

from __future__ import annotations

from robocup97.vision.geometry.common import body_table, fast_atan2, fast_hypot, pixel_hi, pixel_lo
from robocup97.vision.geometry.frame import all_blobs
from robocup97.vision.geometry.layout import (
    AREA,
    BALL_R,
    BEARING,
    BLOB_FIELDS,
    BLOB_SIZE,
    CX,
    CY,
    ELEVATION,
    GOAL_H,
    GOAL_HALF_W,
    HALF_LENGTH,
    LEFT_H,
    MIN_AREA,
    N_ROBOT_SLOTS,
    N_SLOTS,
    NEAR,
    OEMAX,
    OEMIN,
    OMNI_GOAL_STRIPS,
    OR_,
    P_OFFSET,
    PF,
    PH,
    PU0,
    PVH,
    PW,
    RIGHT_H,
    S_AREA,
    S_BHI,
    S_BLO,
    S_DIST,
    S_EHI,
    S_ELO,
    S_U0,
    S_U1,
    S_VB,
    S_VIS,
    S_VT,
    SCRATCH_ROWS,
    SEEN,
    SIL_COLUMNS,
    SIL_SIZE,
    SLOT_BALL,
    SLOT_OWN,
    SLOT_ROBOTS,
    SLOT_TARGET,
    SLOTS,
    SPAN,
    TWO_PI,
    X0,
    X1,
    Y0,
    Y1,
)
from robocup97.vision.geometry.mirror import (
    OMNI_RAYS,
    mirror_polar,
    mirror_rays,
    omni_ball,
    omni_direction,
    omni_goal,
    omni_mask_features,
    omni_pixel_features,
    omni_point,
    omni_radius,
    omni_robot_blobs,
    omni_silhouettes,
)
from robocup97.vision.geometry.perspective import (
    SMALL_BLOB,
    camera_pose,
    persp_ball,
    persp_direction,
    persp_goal,
    persp_silhouettes,
    robot_blobs,
)
from robocup97.vision.geometry.raster import (
    MIRROR_REFINE_MARGIN_PX,
    OMNI_RASTER,
    OMNI_RASTER_ROBOTS,
    REFINE_FIELDS,
    omni_raster,
)

__all__ = [
    "AREA", "BALL_R", "BEARING", "BLOB_FIELDS", "BLOB_SIZE", "CX", "CY", "ELEVATION", "GOAL_H",
    "GOAL_HALF_W", "HALF_LENGTH", "LEFT_H", "MIN_AREA", "MIRROR_REFINE_MARGIN_PX", "NEAR", "N_ROBOT_SLOTS",
    "N_SLOTS", "OEMAX", "OEMIN", "OMNI_GOAL_STRIPS", "OMNI_RASTER", "OMNI_RASTER_ROBOTS", "OMNI_RAYS", "OR_",
    "PF", "PH", "PU0", "PVH", "PW", "P_OFFSET", "REFINE_FIELDS", "RIGHT_H", "SCRATCH_ROWS", "SEEN",
    "SIL_COLUMNS", "SIL_SIZE", "SLOTS", "SLOT_BALL", "SLOT_OWN", "SLOT_ROBOTS", "SLOT_TARGET", "SMALL_BLOB",
    "SPAN", "S_AREA", "S_BHI", "S_BLO", "S_DIST", "S_EHI", "S_ELO", "S_U0", "S_U1", "S_VB", "S_VIS", "S_VT",
    "TWO_PI", "X0", "X1", "Y0", "Y1", "all_blobs", "body_table", "camera_pose", "fast_atan2", "fast_hypot",
    "mirror_polar", "mirror_rays", "omni_ball", "omni_direction", "omni_goal", "omni_mask_features",
    "omni_pixel_features", "omni_point", "omni_radius", "omni_raster", "omni_robot_blobs",
    "omni_silhouettes", "persp_ball", "persp_direction", "persp_goal", "persp_silhouettes", "pixel_hi",
    "pixel_lo", "robot_blobs",
]  # fmt: skip
