"""Magpies: a team written on the team kit (robocup97.kit) as a user would, outside the package.

Five PWS robots that localise, remember and act, all five decided in one compiled call a
step (docs/teams.md, "The team kit"). Robot 0 keeps goal: it keeps a pose by odometry with
goal fixes and holds a point on its goal line level with the ball. Robots 1-4 chase: they
push the ball at the goal from behind it, never at their own goal, and drive back to where
they last saw a ball they have lost.

    python -m robocup97.match examples/kit_team.py:Magpies spirit_of_bolivia --seconds 60
"""

from __future__ import annotations

from numba import njit

from robocup97 import jitcache
from robocup97.field import ATTACKER, GOALIE
from robocup97.kit.actions import pws_actions, pws_primitive
from robocup97.kit.brains import Brain, BrainTeam
from robocup97.kit.geometry import HALF_GOAL, HALF_LENGTH, clip, distance, to_robot, wrap
from robocup97.kit.localise import advance_pws, fix_pose
from robocup97.kit.memory import MEMORY_FIELDS, ball_seconds_ago, forget, recalled_ball, remember
from robocup97.kit.sightings import BALL_X, seen
from robocup97.kit.skills import attack_point, own_goal_beyond, steer_pws
from robocup97.lineup import Lineup
from robocup97.world.drive import PWS_STOP

# The kernels below inline the kit's: drop their numba cache whenever the kit changes.
jitcache.guard(__file__)

KEEPER, CHASER = 10, 11
#: A chaser drives back to a lost ball seen within this many seconds, then searches.
RECALL_SECONDS = 1.5
#: The keeper's line (m in front of its goal line) and the ball distance it rushes within.
LINE, RUSH = 0.3, 0.7


class Keeper(Brain):
    kind = KEEPER
    fields = MEMORY_FIELDS
    body = GOALIE  # a brain with a body keeps a pose by odometry (BrainTeam fills in its numbers)


class Chaser(Brain):
    kind = CHASER
    fields = MEMORY_FIELDS
    body = ATTACKER


@njit(cache=True)
def keeper(r, p):
    """Hold the point of the line level with the ball (where the pose says it is); rush a
    near ball that has no own goal beyond it; without a pose, turn to find the goals."""
    if not r.has_pose:
        return pws_primitive(0.0, 1.0)
    pose = (r.x, r.y, r.heading)
    if seen(p, BALL_X) and distance((p[BALL_X], p[BALL_X + 1])) < RUSH and not own_goal_beyond(p):
        forward, turn = steer_pws((p[BALL_X], p[BALL_X + 1]), 0.4)
        return pws_primitive(forward, turn)
    y = 0.0
    if r.ball_fixed:
        y = clip(r.ball_wy, -HALF_GOAL, HALF_GOAL)
    spot = to_robot(pose, (-HALF_LENGTH + LINE, y))
    if distance(spot) < 0.1:  # there: face the field (heading 0 in the attacking frame)
        return PWS_STOP if abs(wrap(r.heading)) < 0.3 else pws_primitive(0.0, -1.0 if r.heading > 0 else 1.0)
    forward, turn = steer_pws(spot, 0.5)
    return pws_primitive(forward, turn)


@njit(cache=True)
def chaser(r, p):
    """Push a seen ball at the goal (never towards its own); else back to where it was."""
    if seen(p, BALL_X):
        ball = (p[BALL_X], p[BALL_X + 1])
        if own_goal_beyond(p):  # go round it: drive at a point beside the ball instead
            side = 1.0 if ball[1] < 0 else -1.0
            forward, turn = steer_pws((ball[0], ball[1] + side * 0.5), 0.4)
        else:
            forward, turn = steer_pws(attack_point(p, 0.35, 0.35), 0.35)
        return pws_primitive(forward, turn)
    if ball_seconds_ago(r) < RECALL_SECONDS:
        forward, turn = steer_pws(recalled_ball(r), 0.35)
        return pws_primitive(forward, turn)
    return pws_primitive(0.0, 1.0 if r.ball_ry >= 0 else -1.0)  # search the way it went


@njit(cache=True)
def think(points, rows, think, actions):
    """The team's step: see BrainTeam (kick-off, decide on thinking frames, dead-reckon)."""
    for k in range(rows.shape[0]):
        r, p = rows[k], points[k]
        if r.kickoff:  # the referee re-placed everybody: pose and memories are void
            r.kickoff, r.has_pose = False, False
            forget(r)
        if think or not r.has_last:
            fix_pose(r, p)  # localise: a goal's posts in view give a fix, blended in
            remember(r, p)  # remember: where and when the ball and the goals were seen
            actions[k] = keeper(r, p) if r.kind == KEEPER else chaser(r, p)  # act
            r.has_last = True
        advance_pws(r, actions[k])  # dead-reckon the primitive sent
    return False, pws_actions(actions)


class Magpies(BrainTeam):
    name = "Magpies"
    positions = ("keeper", "chaser", "chaser", "chaser", "chaser")
    kernel = staticmethod(think)

    def lineup(self) -> Lineup:
        return Lineup(self.name, (GOALIE,) + (ATTACKER,) * 4, (self.observation,) * 5)

    def make_brains(self) -> list[Brain]:
        return [Keeper()] + [Chaser() for _ in range(4)]
