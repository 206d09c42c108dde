"""Forensics: re-simulated logs, touches, goals and their causes, restarts."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from robocup97.field import WORLD
from robocup97.match import play_match
from robocup97.referee import Event, EventKind, MatchRules
from robocup97.study import forensics as fx

HL = WORLD.field.half_length


@pytest.fixture(scope="module")
def logged(tmp_path_factory):
    """A short recorded match and its log file, named as the tournament names logs."""
    result = play_match("trackies", "rmit_raiders", seed=3, rules=MatchRules(match_seconds=40), record=True)
    path = tmp_path_factory.mktemp("logs") / "f0002-r00001.npz"
    result.log.save(path)
    return result, path


def test_a_trace_re_simulates_the_match_and_counts_its_touches(logged):
    result, path = logged
    from robocup97.match import MatchLog

    t = fx.trace(MatchLog.load(path))
    assert t.touches.shape == (result.steps + 1, 10)
    assert t.touches.sum(axis=0).tolist() == [r["touches"] for r in result.robots]
    touches = fx.touches_of(t, fx.shipped_positions())
    # One row per robot and step with a contact start, and a robot starts at most one a step.
    assert len(touches) == np.count_nonzero(t.touches) == t.touches.sum()
    assert set(touches["position"]) <= {"goalie", "attacker", "keeper", "swarmer"}
    assert touches["ball_x"].abs().max() <= HL + 0.5
    # The crowd at each touch: the other robots whose centres are within 0.6 m of the ball
    # at that step, counted here from the re-simulated positions (either team; not the toucher).
    for row in touches.itertuples():
        k, i = row.step, t.agents.index(row.robot)
        distance = np.hypot(*(t.robots[k, :, :2] - t.ball[k, :2]).T)
        assert row.crowd == np.count_nonzero(np.delete(distance, i) < 0.6), row
    assert touches["crowd"].max() >= 1  # the check above met a crowd at least once


def test_a_tampered_log_is_refused(logged):
    from dataclasses import replace

    from robocup97.match import MatchLog

    log = MatchLog.load(logged[1])
    actions = log.pws_actions.copy()
    actions[50:] = 0  # everybody reverses from step 50 on
    with pytest.raises(ValueError, match="differs from its log after step"):
        fx.trace(replace(log, pws_actions=actions))


def test_analyse_keys_rows_by_fixture_and_replay(logged):
    result, path = logged
    f = fx.analyse(path.parent)
    assert f.matches.to_dict("records") == [
        {"fixture": 2, "replay": 1, "home": "Trackies", "away": "RMIT Raiders"}
    ]
    assert len(f.goals) == result.home_goals + result.away_goals
    assert "own goals by the last touch, per match played" in f.report()
    assert "own goals as credited (football), per match played" in f.report()
    p = f.presence
    assert len(p) == 10 and np.allclose(p.filter(like=" %").sum(axis=1), 100.0)
    goalie = p[p["robot"] == "home_0"].iloc[0]
    assert (
        goalie["own goal area %"] > 80 and goalie["line distance"] < 1.0
    )  # the Trackies goalie keeps its goal
    assert (p["distance"] > 0).all() and (p["distance"] < 40 * 0.9 + 1).all()  # no faster than top speed
    with pytest.raises(ValueError, match="no match logs"):
        fx.analyse(path.parent.parent)


def _synthetic(ball_before, toucher_xy, others_xy, crowd_at_goal=False):
    """A 20-step trace: robot home_1 touches the ball at step 5 and it rolls into the home
    goal (at -x in the first half) at step 15; the home side attacks +x."""
    n = 20
    ball = np.zeros((n + 1, 4))
    ball[:6] = ball_before
    ball[6:] = (-3.6, 0.0, -2.0, 0.0)  # after the touch: rolling into the home goal
    robots = np.zeros((n + 1, 10, 6))
    robots[:, :, 0] = np.linspace(2.0, 3.0, 10)  # everybody far away ...
    robots[:, :, 1] = 1.5
    robots[:, 1, :2] = toucher_xy
    for j, xy in enumerate(others_xy):
        robots[:, 5 + j, :2] = xy
    touches = np.zeros((n + 1, 10), dtype=np.int16)
    touches[5, 1] = 1
    signs = np.tile(np.array([1, -1], dtype=np.int8), (n + 1, 1))
    goal = Event(
        15, 0.5, EventKind.GOAL, team="away", robot="home_1", own_goal=True, last_touch="home_1",
        last_touch_own_goal=True,
    )  # fmt: skip
    agents = tuple(f"{s}_{k}" for s in ("home", "away") for k in range(5))
    return fx.Trace(
        None, ball, robots, touches, signs, [goal], agents, ("Home", "Away"), ("goalie",) + ("attacker",) * 9
    )


@pytest.mark.parametrize(
    ("ball_before", "toucher", "others", "cause"),
    [
        # Standing upfield of a resting ball and driving at it: an open own goal.
        ((-2.5, 0.0, 0.0, 0.0), (-2.2, 0.0), [], "open"),
        # The ball already rolling into the goal when the robot got a touch to it.
        ((-2.5, 0.0, -1.5, 0.0), (-2.7, 0.3), [], "deflection"),
        # A ball on the goal line, touched by a robot beside it.
        ((-3.95, 0.3, 0.0, 0.0), (-3.9, 0.7), [], "goal line"),
        # Three robots round a ball in front of the goal.
        ((-3.4, 0.2, 0.0, 0.0), (-3.1, 0.2), [(-3.6, 0.5), (-3.5, -0.1)], "scramble"),
    ],
)
def test_goal_causes(ball_before, toucher, others, cause):
    t = _synthetic(ball_before, toucher, others)
    touches = fx.touches_of(t)
    goals = fx.goals_of(t, touches)
    assert goals["cause"].tolist() == [cause]
    assert goals["last_touch_own_goal"].tolist() == [True] and goals["position"].tolist() == ["attacker"]
    if cause == "open":
        assert touches["approach"].iloc[0] < 10  # pushing straight at its own goal


def test_compare_puts_two_versions_of_the_same_matches_side_by_side(logged):
    f = fx.analyse(logged[1].parent)
    table = fx.compare(f, f)
    assert (
        table.filter(like="before").fillna(-1).to_numpy() == table.filter(like="after").fillna(-1).to_numpy()
    ).all()
    totals = fx.totals(f)
    assert table.loc[("all matches", "restarts per match"), "own goals after"] == pytest.approx(
        totals["restarts/match"], abs=1e-3
    )
    assert totals["matches"] == 1 and totals["goals/match"] == len(f.goals)


def _touch(robot, step, ball_x, ball_y, crowd, previous="away_1", before_own=False):
    """One row of a touch table, in the toucher's attacking frame (its target goal at +HL)."""
    return {
        "step": step, "robot": robot, "side": robot.split("_")[0], "team": "T", "number": 2,
        "position": "attacker", "ball_x": ball_x, "ball_y": ball_y, "zone": "opponents' goal area",
        "own_goal_distance": 0.0, "approach": 0.0, "crowd": crowd, "previous": previous,
        "before_own": before_own, "after_own": False, "after_target": True, "after_vx": 1.0,
    }  # fmt: skip


@pytest.mark.parametrize(
    ("ball_x", "ball_y", "crowd", "cause"),
    [
        (HL - 1.0, 0.3, 2, "scramble"),  # two others within 0.6 m, 1.04 m from the goal
        (HL - 1.0, 0.3, 1, "open"),  # one other is no crowd
        (HL - 1.4, 0.5, 3, "scramble"),  # 1.49 m from the goal's centre: still a scramble
        (HL - 1.5, 0.3, 3, "open"),  # 1.53 m: too far for a scramble
        (HL - 0.2, 0.1, 0, "goal line"),  # 0.2 m in front of the mouth
    ],
)
def test_a_goals_cause_from_the_crowd_and_the_distance_at_its_touch(ball_x, ball_y, crowd, cause):
    # A goal by home_2 ten steps after its touch: its cause and crowd come from that touch,
    # scramble meaning >= 2 other robots in the crowd and the ball <= 1.5 m from the goal.
    # Catches > for >=, the distance measured from the wrong goal, the crowd of another touch.
    from types import SimpleNamespace

    import pandas as pd

    touches = pd.DataFrame(
        [_touch("away_3", 50, 0.0, 0.0, 5), _touch("home_2", 90, ball_x, ball_y, crowd)],
        columns=list(fx.TOUCH_COLUMNS),
    )
    goal = SimpleNamespace(
        kind="goal", step=100, time=50.0, team="home", robot="home_2", own_goal=False, last_touch="home_2",
        last_touch_own_goal=False,
    )  # fmt: skip
    table = fx.goal_table([goal], touches)
    assert table["cause"].tolist() == [cause] and table["crowd"].tolist() == [crowd]
    assert table["touch_step"].tolist() == [90] and table["seconds"].tolist() == pytest.approx([10 / 30])


@pytest.mark.parametrize(
    ("steps", "between", "start"),
    [
        ([10, 40, 70], None, 10),  # touches 30 steps (1 s) apart: one possession from step 10
        ([10, 41, 70], None, 41),  # 31 steps apart: a new possession at 41
        ([10, 40, 70], 55, 70),  # somebody else touched it at 55: the possession starts at 70
        ([70], None, 70),  # one touch
    ],
)
def test_a_goal_is_judged_where_the_scorers_possession_began(steps, between, start):
    # The scorer's last possession: its touches, each at most POSSESSION_GAP = 30 steps after
    # the one before, with nobody else's touch in between. Catches a gap of 31 counted as
    # one possession, another robot's touch ignored, the last or first touch of the match
    # taken instead.
    from types import SimpleNamespace

    import pandas as pd

    rows = [(s, "home_2") for s in steps] + ([(between, "away_3")] if between else [])
    rows.sort()
    previous = [""] + [robot for _, robot in rows[:-1]]
    touches = pd.DataFrame(
        [_touch(robot, s, HL - 2.0 + 0.01 * s, 0.0, 0, prev) for (s, robot), prev in zip(rows, previous)],
        columns=list(fx.TOUCH_COLUMNS),
    )
    goal = SimpleNamespace(
        kind="goal", step=80, time=40.0, team="home", robot="home_2", own_goal=False, last_touch="home_2",
        last_touch_own_goal=False,
    )  # fmt: skip
    table = fx.goal_table([goal], touches)
    assert table["touch_step"].tolist() == [start]
    assert table["seconds"].tolist() == pytest.approx([(80 - start) / 30])


def test_credited_own_goals_are_the_scorers_and_last_touch_ones_the_toucher():
    """home_1 (an attacker) sends the ball into its own goal; its goalie, home_0, touches it
    on its way in. By the last touch the own goal is the goalie's; as credited, the
    attacker's (a team-mate's touch of a ball already going in does not take it over)."""
    touches = pd.DataFrame(
        [
            _touch("home_1", 5, -HL + 1.0, 0.0, 0) | {"team": "Home"},
            _touch("home_0", 12, -HL + 0.3, 0.0, 0, "home_1", True) | {"team": "Home", "position": "goalie"},
        ]
    )
    goal = Event(
        15, 0.5, EventKind.GOAL, team="away", robot="home_1", own_goal=True, last_touch="home_0",
        last_touch_own_goal=True,
    )  # fmt: skip
    goals = fx.goal_table([goal], touches)
    assert goals[["scorer_team", "scorer_position", "team", "position"]].values.tolist() == [
        ["Home", "attacker", "Home", "goalie"]
    ]
    matches = pd.DataFrame([{"fixture": 0, "replay": 0, "home": "Home", "away": "Away"}])
    f = fx.Forensics(matches, touches, goals, pd.DataFrame(), pd.DataFrame())
    credited, last_touch = f.own_goals("own_goal"), f.own_goals()
    assert credited.index.tolist() == [("Home", "attacker")] and credited["all"].tolist() == [1.0]
    assert last_touch.index.tolist() == [("Home", "goalie")] and last_touch["all"].tolist() == [1.0]
