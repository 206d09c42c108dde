"""The striker: a PWS forward that pushes the ball at the goal and never at its own."""

from __future__ import annotations

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.kit.actions import PRIMITIVE_IDS, pws_primitive
from robocup97.kit.brains import Brain
from robocup97.kit.geometry import bearing, distance, wrap
from robocup97.kit.sightings import BALL_X, OWN, TARGET, Record, seen
from robocup97.kit.skills import attack_point, own_goal_beyond, round_the_ball, same_view, stalled, steer_pws

# Its kernels inline the kit's other kernels and freeze field constants.
jitcache.guard(__file__)

#: :attr:`Brain.kind` of the striker (each team numbers its own brains after the kit's).
STRIKER = 1


class Striker(Brain):
    """A PWS forward: drive behind the ball and push it at the goal when the goal is in
    view, else straight at the ball; with no ball in view, spin the way it was lost
    (the paper's ball-lost-into-left/right states do the same for the learned attackers).

    What keeps it out of trouble (ours, L; the least a robot that pushes balls needs):

    * it never drives at a ball with its own goal in view beyond it: it goes round the
      ball (:func:`round_the_ball`) to the point ``offset`` m on the own-goal side of it,
      passing ``wide`` m to the side, and keeps turning that way for up to
      ``detour_frames`` frames after its own goal has left the view;
    * within ``close`` m of the ball it pushes whenever the goal lies within
      ``push_cone`` of the ball's direction (turning away to get behind a ball that close
      loses the goal from view, and the robot dithers), and backs off otherwise;
    * a ball that vanishes under the lens while close and nearly straight ahead is still
      there: it drives on for up to ``blind_frames`` frames;
    * when its view has not changed for ``stall_frames`` frames while it drives (jammed
      against a robot or a wall, or pinning the ball), it backs off for ``backoff_frames``,
      swinging its nose away from the ball so that it comes back at another angle.
    """

    kind = STRIKER
    goals = (TARGET, OWN)
    fields = (
        ("aim_cone", np.float64),
        ("offset", np.float64),
        ("line_up", np.float64),
        ("wide", np.float64),
        ("detour_frames", np.int64),
        ("close", np.float64),
        ("push_cone", np.float64),
        ("blind_frames", np.int64),
        ("stall_frames", np.int64),
        ("backoff_frames", np.int64),
        ("side", np.float64),
        ("detour", np.int64),
        ("detour_action", np.int64),
        ("blind", np.int64),
        ("still", np.int64),
        ("backing", np.int64),
        ("last_view", np.float64, (4,)),
    )

    def __init__(
        self,
        aim_cone: float = 0.35,
        offset: float = 0.35,
        line_up: float = 0.35,
        wide: float = 0.45,
        detour_frames: int = 20,
        close: float = 0.6,
        push_cone: float = 0.8,
        blind_frames: int = 10,
        stall_frames: int = 45,
        backoff_frames: int = 15,
    ) -> None:
        self.settings = {
            "aim_cone": aim_cone, "offset": offset, "line_up": line_up, "wide": wide,
            "detour_frames": detour_frames, "close": close, "push_cone": push_cone,
            "blind_frames": blind_frames, "stall_frames": stall_frames, "backoff_frames": backoff_frames,
        }  # fmt: skip

    def reset(self, row: np.void, rng: np.random.Generator) -> None:
        super().reset(row, rng)
        for name, value in self.settings.items():
            row[name] = value
        row["side"] = 1.0  # which way the ball went out of view: search left first
        row["last_view"] = np.nan


@njit(cache=True)
def striker(r: Record, p: np.ndarray) -> int:
    """:class:`Striker` ``r``'s primitive for points row ``p``."""
    if r.backing > 0:
        r.backing -= 1
        same_view(r, p)
        # Back off swinging its nose away from where it last saw the ball, so that the next
        # approach comes from another angle (a ball pinned in a corner stays pinned if
        # pushed the same way again).
        return pws_primitive(-1.0, -0.5 * r.side)
    action = _striker_action(r, p)
    if stalled(r, p, action != PRIMITIVE_IDS[1, 1]):
        r.backing = r.backoff_frames
    return action


@njit(cache=True)
def _striker_action(r, p):
    if seen(p, BALL_X):
        ball = (p[BALL_X], p[BALL_X + 1])
        r.side = 1.0 if ball[1] >= 0 else -1.0
        near = distance(ball) < r.close
        r.blind = r.blind_frames if near and abs(bearing(ball)) < r.aim_cone else 0
    elif r.blind > 0:
        r.blind -= 1  # under the lens, right in front: still there
        return pws_primitive(1.0, 0.0)
    if own_goal_beyond(p) and not seen(p, TARGET):
        target, _ = round_the_ball((p[BALL_X], p[BALL_X + 1]), (p[OWN], p[OWN + 1]), r.offset, r.wide)
        forward, turn = steer_pws(target, r.aim_cone)
        r.detour, r.detour_action = r.detour_frames, pws_primitive(forward, turn)
        return r.detour_action
    if r.detour > 0 and not seen(p, TARGET):
        # Going round the ball; its own goal just left the view: carry on turning away.
        r.detour -= 1
        return r.detour_action
    r.detour = 0
    if not seen(p, BALL_X):
        return pws_primitive(0.0, r.side)
    ball = (p[BALL_X], p[BALL_X + 1])
    if seen(p, TARGET) and distance(ball) < r.close:
        goal = (p[TARGET], p[TARGET + 1])
        if abs(wrap(bearing((goal[0] - ball[0], goal[1] - ball[1])) - bearing(ball))) < r.push_cone:
            forward, turn = steer_pws(ball, r.aim_cone)
            return pws_primitive(forward, turn)
        r.backing = r.backoff_frames  # too close to get behind it: make room first
        return pws_primitive(-1.0, 0.0)
    forward, turn = steer_pws(attack_point(p, r.offset, r.line_up), r.aim_cone)
    return pws_primitive(forward, turn)
