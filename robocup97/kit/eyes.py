"""Eyes: a team's five observations -> one points row a robot (:mod:`robocup97.kit.sightings`).

:class:`BlobEyes` reads the ``blobs`` mode as a 1997 team would (camera optics and a hand
calibration, :mod:`robocup97.kit.blobs`), in one compiled call for the team;
:class:`TruthEyes` masks the privileged ``truth`` mode to what each camera could see, for
developing a team before it meets the noisy blobs. :func:`eyes_for` picks one.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from robocup97.field import RobotSpec, Role
from robocup97.kit.blobs import camera_rows, observed_points, observed_points5
from robocup97.kit.geometry import HALF_GOAL, HALF_LENGTH, TAU, Point, bearing, distance, to_robot
from robocup97.kit.mirror import MIRROR_U, MIRROR_Y, calibrated_mirror
from robocup97.kit.sightings import OWN, POINTS, TARGET, GoalSighting, View, points_of, view_of
from robocup97.vision.camera import ATTACKER_CAMERA, GOALIE_CAMERA, OmniCamera, PerspectiveCamera
from robocup97.vision.geometry import BLOB_SIZE, N_SLOTS


class Eyes:
    """Turns a team's five observations into points rows (:meth:`points`) or views."""

    def points(self, observations: Sequence[Any]) -> np.ndarray:
        """One points row per robot; the array is the eyes' own, rewritten by the next call."""
        raise NotImplementedError

    def see_all(self, observations: Sequence[Any]) -> list[View]:
        return [view_of(row) for row in self.points(observations).tolist()]


@dataclass(frozen=True)
class CameraModel:
    """What a camera can see, for eyes that build a view from privileged ``truth``:
    a field of view (rad) around the heading and a range (m). Used only while a team
    is developed on ``truth``; shipped scripted teams see through ``blobs``."""

    field_of_view: float = math.radians(100.0)
    max_range: float = 6.0


#: The wide-lens forward camera (L: FACTS.md says about 90-120 degrees).
WIDE_LENS = CameraModel()


#: The omnidirectional mirror camera of the Trackies goalie.
OMNIDIRECTIONAL = CameraModel(field_of_view=TAU, max_range=5.0)


class TruthEyes(Eyes):
    """Views from the ``truth`` observation (see :data:`robocup97.observations.TRUTH_LAYOUT`),
    masked to what each robot's ``camera`` could see. For development and tests only."""

    def __init__(self, cameras: Sequence[CameraModel]) -> None:
        self.cameras = tuple(cameras)
        self._out = np.zeros((len(self.cameras), POINTS))

    def points(self, observations: Sequence[Any]) -> np.ndarray:
        return points_of(self.see_all(observations), self._out)

    def see_all(self, observations: Sequence[Any]) -> list[View]:
        out = []
        for camera, observation in zip(self.cameras, observations, strict=True):
            self.half_fov, self.max_range = camera.field_of_view / 2.0, camera.max_range
            out.append(self.see(observation))
        return out

    def _visible(self, p: Point) -> bool:
        return distance(p) <= self.max_range and abs(bearing(p)) <= self.half_fov

    def _goal(self, pose: tuple[float, float, float], gx: float, north_y: float) -> GoalSighting | None:
        centre = to_robot(pose, (gx, 0.0))
        if not self._visible(centre):
            return None
        return GoalSighting(centre, to_robot(pose, (gx, north_y)), to_robot(pose, (gx, -north_y)))

    def see(self, observation: object) -> View:
        o = observation.tolist()  # type: ignore[attr-defined]
        pose = (o[0], o[1], math.atan2(o[3], o[2]))
        ball = to_robot(pose, (o[7], o[8]))
        return View(
            ball if self._visible(ball) else None,
            self._goal(pose, HALF_LENGTH, HALF_GOAL),
            self._goal(pose, -HALF_LENGTH, HALF_GOAL),
            self._nearest(pose, o, 11, 9),
        )

    def _nearest(self, pose: tuple[float, float, float], o: list[float], start: int, n: int) -> Point | None:
        best, best_d = None, math.inf
        for k in range(n):
            p = to_robot(pose, (o[start + 4 * k], o[start + 4 * k + 1]))
            d = distance(p)
            if d < best_d and self._visible(p):
                best, best_d = p, d
        return best


class BlobEyes(Eyes):
    """Points (and views) of a whole team from its robots' ``blobs`` observations, in one compiled call.

    ``omni[k]`` / ``camera_height[k]`` describe robot k's camera. The cameras are the
    vision room's defaults (:data:`robocup97.vision.camera.ATTACKER_CAMERA`,
    :data:`~robocup97.vision.camera.GOALIE_CAMERA`). ``goals[k]``: the goals robot k's
    brain reads (columns ``TARGET``/``OWN`` of its points row; default both), the others
    are reported unseen.
    """

    def __init__(
        self,
        omni: Sequence[bool],
        camera_height: Sequence[float],
        perspective: PerspectiveCamera = ATTACKER_CAMERA,
        mirror: OmniCamera = GOALIE_CAMERA,
        goals: Sequence[Collection[int]] | None = None,
    ) -> None:
        self.omni = np.array(omni, dtype=np.bool_)
        self.cam_z = np.array(camera_height, dtype=np.float64)
        goals = [(TARGET, OWN)] * len(self.omni) if goals is None else goals
        self._cameras = camera_rows(self.omni, self.cam_z, perspective, mirror, goals)
        blank_table = np.full((len(MIRROR_U), len(MIRROR_Y)), np.nan)
        self._mirrors = np.stack(
            [
                calibrated_mirror(mirror, float(z)) if o and len(g) else blank_table
                for o, z, g in zip(self.omni, self.cam_z, goals)
            ]
            or [blank_table]
        )
        self._blobs = np.zeros((len(self.omni), N_SLOTS, BLOB_SIZE))
        self._out = np.zeros((len(self.omni), POINTS))
        self._five = len(self.omni) == 5
        # Compile (or load from numba's cache) now, not inside the first timed act().
        blank = np.zeros(N_SLOTS * BLOB_SIZE, dtype=np.float32)
        self.points([np.zeros(len(self.omni) * N_SLOTS * BLOB_SIZE, dtype=np.float32)])
        if len(self.omni) == 5:
            self.points([blank] * 5)

    def points(self, observations: Sequence[np.ndarray]) -> np.ndarray:
        """The robots' points rows (see :data:`robocup97.kit.sightings.BALL_X`), in one
        compiled call; the array is the eyes' own, rewritten by the next call."""
        if self._five and len(observations) == 5:
            ok = observed_points5(*observations, self._cameras, self._mirrors, self._blobs, self._out)
        else:
            flat = observations[0] if len(observations) == 1 else np.concatenate(observations)
            ok = observed_points(flat, self._cameras, self._mirrors, self._blobs, self._out)
        if not ok:
            raise ValueError(
                f"BlobEyes: expected {len(self.omni)} blobs observations of {N_SLOTS * BLOB_SIZE} floats"
            )
        return self._out


def has_mirror(spec: RobotSpec) -> bool:
    """True for a robot that looks through the omnidirectional mirror: every goalie does,
    attackers carry the wide lens (the rule of :class:`robocup97.vision.sight.Sight`)."""
    return spec.role is Role.GOALIE


def eyes_for(mode: str, robots: Sequence[RobotSpec], goals: Sequence[Collection[int]] | None = None) -> Eyes:
    """The eyes that read observation mode ``mode`` for a team of these robots; ``goals[k]``
    (``blobs`` only): the goal columns robot k's brain reads (default both)."""
    if mode == "truth":
        return TruthEyes([OMNIDIRECTIONAL if has_mirror(s) else WIDE_LENS for s in robots])
    if mode == "blobs":
        return BlobEyes([has_mirror(s) for s in robots], [s.camera_height for s in robots], goals=goals)
    raise ValueError(f"scripted teams read the 'truth' or 'blobs' modes, not {mode!r}")
