"""One logged match re-simulated and read: every touch, goal, stuck-ball restart and robot's whereabouts.

The tables and their columns are described in :mod:`robocup97.study.forensics`, which gathers
them over many matches.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import pandas as pd

from robocup97.field import STEP_SECONDS, WORLD
from robocup97.match import MatchLog
from robocup97.referee import MatchRules, heads_into

_FIELD = WORLD.field
HALF_LENGTH, HALF_WIDTH, HALF_GOAL = _FIELD.half_length, _FIELD.half_width, _FIELD.goal_width / 2.0

#: The causes of a goal, in the order they are tried.
CAUSES = ("deflection", "goal line", "scramble", "open")
#: Robots (centres) nearer the ball than this (m) are in the crowd round it.
CROWD_RADIUS = 0.6
#: A goal from a touch with at least this many other robots in the crowd, ...
SCRAMBLE_CROWD = 2
#: ... with the ball at most this far (m) from the goal's centre, came from a scramble.
SCRAMBLE_DISTANCE = 1.5
#: Touches by one robot at most this many steps apart (1 s), with nobody else's between, are
#: one possession (:func:`possession`).
POSSESSION_GAP = 30
#: A ball this near the goal line (m, centre to line) in front of the mouth is on the goal line.
GOAL_LINE_DEPTH = 0.25
#: A ball faster than this (m/s) that rolls far enough to cross a goal line inside the mouth
#: heads into that goal: the referee's rule (:func:`robocup97.referee.heads_into`).
HEADING_SPEED = MatchRules.heading_speed
#: Where the ball went after a touch: its velocity this many steps after the touch began
#: (0.17 s: long enough for the push to show, short enough that little else happened).
AFTER_STEPS = 5
#: Zones of the field by distance from the team's own goal line (m): the toucher's point of view.
ZONES = ("own goal area", "own half", "opponents' half", "opponents' goal area")
#: Depth (m) of a goal area for :data:`ZONES` (the 1997 penalty area is 0.675 m deep; 1 m
#: takes in the robots that stand on its edge).
GOAL_AREA = 1.0
#: A stuck ball within this distance (m) of two walls is in a corner, of one wall at a wall.
WALL_MARGIN = 0.4

TOUCH_COLUMNS = {
    "step": "control step at which the contact began",
    "robot": "agent name of the toucher (home_0 .. away_4)",
    "side": "home / away",
    "team": "the toucher's team name",
    "number": "robot number in its line-up (0-4)",
    "position": "the team's name for the robot's position (Team.positions) or its role",
    "ball_x": "ball x at the touch in the toucher's attacking frame (m; its own goal at -4.11)",
    "ball_y": "ball y at the touch, attacking frame (m)",
    "zone": "field zone of the ball from the toucher's point of view (ZONES)",
    "own_goal_distance": "distance from the ball to the centre of the toucher's own goal (m)",
    "approach": "angle (deg) between the robot-to-ball direction and the ball-to-own-goal "
    "direction: 0 = pushing straight at its own goal, 180 = straight away from it",
    "crowd": "other robots (either team) within CROWD_RADIUS of the ball",
    "previous": "agent name of the robot whose touch came before this one (empty if none)",
    "before_own": "the ball was heading into the toucher's own goal just before the touch",
    "after_own": "AFTER_STEPS later the ball was heading into the toucher's own goal",
    "after_target": "AFTER_STEPS later the ball was heading into the goal the toucher attacks",
    "after_vx": "ball velocity x, attacking frame, AFTER_STEPS later (m/s; < 0 towards its own goal)",
}
GOAL_COLUMNS = {
    "step": "control step of the goal",
    "minute": "match minute (1 for the first 60 s)",
    "credited": "home / away: the side credited",
    "own_goal": "an own goal as the referee credits it (football: the scorer defends the goal)",
    "last_touch_own_goal": "the last toucher put the ball into its own goal",
    "scorer": "agent name of the scorer the referee credits (empty if nobody touched the ball)",
    "robot": "agent name of the last toucher (empty if nobody touched the ball)",
    "team": "the last toucher's team name",
    "position": "the last toucher's position",
    "scorer_team": "the scorer's team name",
    "scorer_position": "the scorer's position",
    "touch_step": "step at which the last toucher's last possession began (:func:`possession`)",
    "seconds": "seconds from the start of that possession to the goal",
    "cause": "deflection / goal line / scramble / open (module docstring)",
    "zone": "zone where that possession began, toucher's point of view",
    "approach": "as in the touch table",
    "crowd": "as in the touch table",
}
RESTART_COLUMNS = {
    "step": "control step of the stuck-ball restart",
    "ball_x": "where the ball was stuck (world frame, m)",
    "ball_y": "",
    "place": "corner / wall / goal mouth / open",
    "home_near": "home robots within CROWD_RADIUS of the stuck ball",
    "away_near": "away robots within CROWD_RADIUS of the stuck ball",
}


@dataclass
class Trace:
    """One re-simulated match: the world after the reset (row 0) and after every step."""

    log: MatchLog
    #: (steps + 1, 4): ball x, y, vx, vy (world frame).
    ball: np.ndarray
    #: (steps + 1, N, 6): robots x, y, heading, vx, vy, omega.
    robots: np.ndarray
    #: (steps + 1, N): contacts with the ball that began in that step, as the env counts
    #: them (one per robot whose pieces were all clear of the ball before).
    touches: np.ndarray
    #: (steps + 1, 2): the sign of the goal each team attacks (+1 yellow at +x, -1 blue).
    attack_sign: np.ndarray
    events: list[Any]
    agents: tuple[str, ...]
    teams: tuple[str, str]
    roles: tuple[str, ...]


def _truth(lineup: Any) -> Any:
    return replace(lineup, observations=("truth",) * len(lineup.observations))


def trace(log: MatchLog) -> Trace:
    """Re-simulate ``log`` (observations as ``truth``: nothing physical changes) and record it.

    Raises ValueError naming the step if a state hash differs from the log's.
    """
    kwargs = log.env_kwargs()
    env = log.make_env(home=_truth(kwargs["home"]), away=_truth(kwargs["away"]))
    try:
        env.reset(seed=log.seed)
        n = log.steps
        specs = env.specs
        ball = np.empty((n + 1, 4))
        robots = np.empty((n + 1, len(specs), 6))
        touches = np.zeros((n + 1, len(specs)), dtype=np.int16)
        attack_sign = np.empty((n + 1, 2), dtype=np.int8)

        def keep(k: int) -> None:
            snap = env.snapshot()
            ball[k], robots[k] = snap.ball, snap.robots
            attack_sign[k] = [side.sign for side in snap.attacks]

        keep(0)
        if env.state_hash() != log.hashes[0]:
            raise ValueError(f"{log.config.get('home_team')} v {log.config.get('away_team')}: "
                             "the re-simulated reset differs from the log")  # fmt: skip
        previous = env.robot_stats()["touches"]
        for k in range(n):
            env.step(log.actions(k))
            keep(k + 1)
            now = env.robot_stats()["touches"]
            touches[k + 1] = now - previous
            previous = now
            if env.state_hash() != log.hashes[k + 1]:
                raise ValueError(f"the re-simulated match differs from its log after step {k}")
        events = env.events
        agents = tuple(env.possible_agents)
    finally:
        env.close()
    return Trace(
        log, ball, robots, touches, attack_sign, events, agents,
        (log.config["home_team"], log.config["away_team"]), tuple(s.role.value for s in specs),
    )  # fmt: skip


def _zone(own_line_distance: float) -> str:
    if own_line_distance < GOAL_AREA:
        return ZONES[0]
    if own_line_distance < HALF_LENGTH:
        return ZONES[1]
    return ZONES[2] if own_line_distance < 2 * HALF_LENGTH - GOAL_AREA else ZONES[3]


def _angle(ax: float, ay: float, bx: float, by: float) -> float:
    """Angle (deg) between vectors a and b (NaN if either is zero)."""
    na, nb = math.hypot(ax, ay), math.hypot(bx, by)
    if na == 0 or nb == 0:
        return math.nan
    c = max(-1.0, min(1.0, (ax * bx + ay * by) / (na * nb)))
    return math.degrees(math.acos(c))


def touches_of(t: Trace, positions: dict[str, Sequence[str]] | None = None) -> pd.DataFrame:
    """The touch table of a trace (:data:`TOUCH_COLUMNS`); ``positions[team name]`` names
    each robot's position (default: its role).

    One row per robot and step in which a contact began (:attr:`Trace.touches`; a ball
    that meets a second piece of a robot it already touches is no new touch)."""
    rows = []
    n_steps = t.ball.shape[0] - 1
    team_size = len(t.agents) // 2
    previous = ""
    for k, i in zip(*np.nonzero(t.touches), strict=True):  # in step order
        side = int(i) // team_size
        number = int(i) % team_size
        s = int(t.attack_sign[k, side])
        bx, by = s * t.ball[k, 0], s * t.ball[k, 1]
        rx, ry = s * t.robots[k, i, 0], s * t.robots[k, i, 1]
        before = t.ball[max(k - 1, 0)]
        after = t.ball[min(k + AFTER_STEPS, n_steps)]
        pb = (s * before[0], s * before[1], s * before[2], s * before[3])
        pa = (s * after[0], s * after[1], s * after[2], s * after[3])
        near = np.hypot(t.robots[k, :, 0] - t.ball[k, 0], t.robots[k, :, 1] - t.ball[k, 1]) < CROWD_RADIUS
        team = t.teams[side]
        names = (positions or {}).get(team)
        rows.append(
            {
                "step": int(k),
                "robot": t.agents[i],
                "side": ("home", "away")[side],
                "team": team,
                "number": number,
                "position": names[number] if names else t.roles[i],
                "ball_x": bx,
                "ball_y": by,
                "zone": _zone(bx + HALF_LENGTH),
                "own_goal_distance": math.hypot(bx + HALF_LENGTH, by),
                "approach": _angle(bx - rx, by - ry, -HALF_LENGTH - bx, -by),
                "crowd": int(near.sum() - near[i]),
                "previous": previous,
                "before_own": heads_into(*pb, -HALF_LENGTH, HEADING_SPEED),
                "after_own": heads_into(*pa, -HALF_LENGTH, HEADING_SPEED),
                "after_target": heads_into(*pa, HALF_LENGTH, HEADING_SPEED),
                "after_vx": pa[2],
            }
        )
        previous = t.agents[i]
    return pd.DataFrame(rows, columns=list(TOUCH_COLUMNS))


def goals_of(t: Trace, touches: pd.DataFrame) -> pd.DataFrame:
    """The goal table of a trace (:data:`GOAL_COLUMNS`) from its touch table."""
    return goal_table(t.events, touches)


def possession(mine: pd.DataFrame) -> pd.Series:
    """The first touch of a robot's last possession, from its touches (in step order): its
    last touch and those before it, each within :data:`POSSESSION_GAP` steps of the next
    with nobody else touching the ball in between. A robot that dribbles the ball into a
    goal started the goal where it took the ball, not where its last contact began."""
    k = len(mine) - 1
    steps, previous, robot = mine["step"].to_numpy(), mine["previous"].to_numpy(), mine["robot"].iloc[-1]
    while k > 0 and previous[k] == robot and steps[k] - steps[k - 1] <= POSSESSION_GAP:
        k -= 1
    return mine.iloc[k]


def goal_table(events: Iterable[Any], touches: pd.DataFrame) -> pd.DataFrame:
    """:data:`GOAL_COLUMNS` for the goal events among ``events`` (kind, step, time, team,
    robot, own_goal, last_touch, last_touch_own_goal) from the match's touch table. The
    cause is the last toucher's: what physically put the ball in."""
    rows = []
    for e in events:
        if str(getattr(e.kind, "value", e.kind)) != "goal":
            continue
        row: dict[str, Any] = {
            "step": int(e.step),
            "minute": int(e.time // 60) + 1,
            "credited": str(e.team),
            "own_goal": bool(e.own_goal),
            "last_touch_own_goal": bool(e.last_touch_own_goal),
            "scorer": e.robot or "",
            "robot": e.last_touch or "",
        }
        scored = touches[touches["robot"] == e.robot] if e.robot else touches[:0]
        if len(scored):
            row |= {"scorer_team": scored["team"].iloc[0], "scorer_position": scored["position"].iloc[0]}
        toucher = e.last_touch
        mine = touches[(touches["robot"] == toucher) & (touches["step"] < e.step)] if toucher else touches[:0]
        if len(mine):
            first = possession(mine)
            goal_is_own = bool(e.last_touch_own_goal)
            # The goal the ball went into, from the toucher's point of view.
            if goal_is_own:
                deflected = bool(first["before_own"]) and first["previous"] != toucher
                line = first["ball_x"] + HALF_LENGTH
            else:
                deflected = False  # a deflection into the opponents' goal is still a goal for
                line = HALF_LENGTH - first["ball_x"]
            distance = math.hypot(line, first["ball_y"])
            if deflected:
                cause = "deflection"
            elif line < GOAL_LINE_DEPTH and abs(first["ball_y"]) < HALF_GOAL + WORLD.ball.radius:
                cause = "goal line"
            elif first["crowd"] >= SCRAMBLE_CROWD and distance <= SCRAMBLE_DISTANCE:
                cause = "scramble"
            else:
                cause = "open"
            row |= {
                "team": first["team"],
                "position": first["position"],
                "touch_step": int(first["step"]),
                "seconds": (e.step - int(first["step"])) * STEP_SECONDS,
                "cause": cause,
                "zone": first["zone"],
                "approach": float(first["approach"]),
                "crowd": int(first["crowd"]),
            }
        rows.append(row)
    return pd.DataFrame(rows, columns=list(GOAL_COLUMNS))


def _place(x: float, y: float) -> str:
    near_end = HALF_LENGTH - abs(x) < WALL_MARGIN
    near_side = HALF_WIDTH - abs(y) < WALL_MARGIN
    if abs(x) > HALF_LENGTH - GOAL_AREA / 2 and abs(y) < HALF_GOAL + 0.2:
        return "goal mouth"
    if near_end and near_side:
        return "corner"
    if near_end or near_side:
        return "wall"
    return "open"


def restarts_of(t: Trace) -> pd.DataFrame:
    """The restart table of a trace (:data:`RESTART_COLUMNS`): the ball the step before each restart."""
    rows = []
    team_size = len(t.agents) // 2
    for e in t.events:
        if str(getattr(e.kind, "value", e.kind)) != "stuck_restart":
            continue
        k = max(int(e.step) - 1, 0)
        bx, by = t.ball[k, 0], t.ball[k, 1]
        near = np.hypot(t.robots[k, :, 0] - bx, t.robots[k, :, 1] - by) < CROWD_RADIUS
        rows.append(
            {
                "step": int(e.step),
                "ball_x": bx,
                "ball_y": by,
                "place": _place(bx, by),
                "home_near": int(near[:team_size].sum()),
                "away_near": int(near[team_size:].sum()),
            }
        )
    return pd.DataFrame(rows, columns=list(RESTART_COLUMNS))


#: Displacements longer than this in one step (m) are the referee re-placing a robot, not driving.
_TELEPORT = 0.2


def presence_of(t: Trace, positions: dict[str, Sequence[str]] | None = None) -> pd.DataFrame:
    """Where each robot spent the match (:data:`PRESENCE_COLUMNS`): the share of steps in each
    zone of :data:`ZONES` (by its own distance from its own goal line), its mean distance
    from that line and the metres it drove."""
    rows = []
    team_size = len(t.agents) // 2
    for i, agent in enumerate(t.agents):
        side = i // team_size
        s = t.attack_sign[:, side].astype(float)
        line = s * t.robots[:, i, 0] + HALF_LENGTH  # distance from its own goal line
        cuts = np.array([GOAL_AREA, HALF_LENGTH, 2 * HALF_LENGTH - GOAL_AREA])
        zone = np.searchsorted(cuts, line, side="right")
        steps = np.hypot(np.diff(t.robots[:, i, 0]), np.diff(t.robots[:, i, 1]))
        names = (positions or {}).get(t.teams[side])
        rows.append(
            {
                "robot": agent,
                "side": ("home", "away")[side],
                "team": t.teams[side],
                "number": i % team_size,
                "position": names[i % team_size] if names else t.roles[i],
                **{f"{z} %": 100.0 * float((zone == k).mean()) for k, z in enumerate(ZONES)},
                "line distance": float(line.mean()),
                "distance": float(steps[steps < _TELEPORT].sum()),
            }
        )
    return pd.DataFrame(rows, columns=list(PRESENCE_COLUMNS))


PRESENCE_COLUMNS = {
    "robot": "agent name",
    "side": "home / away",
    "team": "team name",
    "number": "robot number in its line-up",
    "position": "the team's name for the robot's position",
    **{f"{z} %": f"share of the match's steps the robot spent in the {z} (ZONES)" for z in ZONES},
    "line distance": "mean distance of the robot from its own goal line (m)",
    "distance": "metres driven (re-placements by the referee left out)",
}
