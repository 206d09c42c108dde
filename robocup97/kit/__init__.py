"""The team kit: the building blocks the shipped teams are made of, public for any team.

A robot of a kit team works in three stages a frame, each a room here:

* **see**: :mod:`~robocup97.kit.eyes` turn the team's five observations (``blobs``, or
  ``truth`` while developing) into *sightings* (:mod:`~robocup97.kit.sightings`): one
  points row a robot, ball, both goals and the nearest robot in metres in its own frame;
  :mod:`~robocup97.kit.blobs` holds the camera optics, :mod:`~robocup97.kit.mirror` the
  mirror's hand calibration and how near its goal it still ranges it;
* **localise and remember**: a pose from a goal's posts and odometry blended with those
  fixes (:mod:`~robocup97.kit.localise`), and where and when the ball and the goals were
  last seen (:mod:`~robocup97.kit.memory`);
* **act**: skills (:mod:`~robocup97.kit.skills`: steer to a point, get behind the ball,
  push it at the goal, clear it) turned into PWS primitives or holonomic commands
  (:mod:`~robocup97.kit.actions`).

:mod:`~robocup97.kit.brains` runs five robots' decisions in one numba-compiled call a
step (:class:`~robocup97.kit.brains.BrainTeam`), which is what makes a scripted team
cost a few microseconds a step; :mod:`~robocup97.kit.striker` and
:mod:`~robocup97.kit.keeper` are two ready players built on it. Frames: the robot frame
is ``x`` forward, ``y`` to the left; the *attacking frame* has the goal the team attacks
at ``x = +4.11`` m and its own at ``-4.11`` m (:mod:`~robocup97.kit.geometry`). A module
whose cached kernels call the kit's should call ``robocup97.jitcache.guard(__file__)``
at import (numba does not notice when an inlined kernel of another file changes).
docs/teams.md, "The team kit", walks through a team written on it.
"""

from __future__ import annotations

from robocup97.kit.actions import holonomic, holonomic_actions, pws_actions, pws_primitive
from robocup97.kit.brains import (
    BRAIN_FIELDS,
    Brain,
    BrainTeam,
    brain_dtype,
    check_setting,
    holonomic_turn_begins,
    holonomic_turn_ends,
    kickoff_in,
)
from robocup97.kit.eyes import BlobEyes, CameraModel, Eyes, TruthEyes, eyes_for, has_mirror
from robocup97.kit.geometry import (
    HALF_GOAL,
    HALF_LENGTH,
    HALF_WIDTH,
    bearing,
    clip,
    distance,
    hypot,
    to_robot,
    to_world,
    wrap,
)
from robocup97.kit.keeper import HolonomicKeeper, KeeperSettings, holonomic_keeper
from robocup97.kit.localise import advance_holonomic, advance_pws, fix_pose, pose_from_goal, pose_from_posts
from robocup97.kit.memory import MEMORY_FIELDS, ball_seconds_ago, forget, recalled_ball, remember
from robocup97.kit.mirror import mirror_table, ranged_from
from robocup97.kit.sightings import BALL_X, OWN, POINTS, ROBOT_X, TARGET, GoalSighting, View, complete, seen
from robocup97.kit.skills import (
    attack_point,
    behind_ball,
    clearing_point,
    lined_up,
    own_goal_beyond,
    round_the_ball,
    same_view,
    stalled,
    steer_pws,
    toward,
)
from robocup97.kit.striker import Striker, striker

__all__ = [
    "BALL_X", "BRAIN_FIELDS", "HALF_GOAL", "HALF_LENGTH", "HALF_WIDTH", "MEMORY_FIELDS", "OWN", "POINTS",
    "ROBOT_X", "TARGET", "BlobEyes", "Brain", "BrainTeam", "CameraModel", "Eyes", "GoalSighting",
    "HolonomicKeeper", "KeeperSettings", "Striker", "TruthEyes", "View", "advance_holonomic", "advance_pws",
    "attack_point", "ball_seconds_ago", "bearing", "behind_ball", "brain_dtype", "check_setting",
    "clearing_point", "clip", "complete", "distance", "eyes_for", "fix_pose", "forget", "has_mirror",
    "holonomic", "holonomic_actions", "holonomic_keeper", "holonomic_turn_begins", "holonomic_turn_ends",
    "hypot", "kickoff_in", "lined_up", "mirror_table", "own_goal_beyond", "pose_from_goal",
    "pose_from_posts", "pws_actions", "pws_primitive", "ranged_from", "recalled_ball", "remember",
    "round_the_ball", "same_view", "seen", "stalled", "steer_pws", "striker", "to_robot", "to_world",
    "toward", "wrap",
]  # fmt: skip
