"""The fidelity report: targets, the clean-link ratio, the league checks, styles, figures, the doc block."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from robocup97.study import fidelity


def _runs(home_goals):
    return SimpleNamespace(
        root_seed=3, matches=pd.DataFrame({"replay": np.arange(len(home_goals)), "home_goals": home_goals})
    )


def test_the_clean_link_ratio_and_its_paired_interval():
    noisy = _runs([0, 1, 0, 1] * 25)
    clean = _runs([1, 2, 1, 1] * 25)
    check = fidelity.clean_check(noisy, clean)
    assert check.value == pytest.approx(2.5) and check.passed and 1.0 < check.low < 2.5 < check.high
    assert not fidelity.clean_check(noisy, noisy).passed


def test_league_shares_count_a_team_home_and_away():
    m = pd.DataFrame(
        {
            "replay": [0, 0, 1, 1],
            "home_name": ["RMIT Raiders", "USC Dreamteam", "RMIT Raiders", "Trackies"],
            "away_name": ["Trackies", "RMIT Raiders", "USC Dreamteam", "USC Dreamteam"],
            "result": ["W", "L", "L", "W"],
        }
    )
    res = SimpleNamespace(root_seed=1, matches=m, standings=lambda: pd.DataFrame({"team": [], "points": []}))
    checks, _ = fidelity.league_checks(res)
    by_name = {c.name.split(":")[0]: c for c in checks}
    assert by_name["RMIT Raiders"].value == pytest.approx(100 * 2 / 3)  # won at home, won away, lost at home
    assert by_name["USC Dreamteam"].value == pytest.approx(
        100 * 2 / 3
    )  # lost at home twice of three... see rows
    assert not by_name["RMIT Raiders"].passed


def test_a_short_report_end_to_end(tmp_path):
    doc = tmp_path / "fidelity.md"
    doc.write_text(f"# Fidelity\n\nprose\n\n{fidelity.BEGIN}\nold\n{fidelity.END}\n\nmore prose\n")
    report = fidelity.measure(
        replays=2,
        seed=11,
        round_robin_replays=1,
        style_replays=1,
        match_seconds=3.0,
        before_replays=1,
        docs=tmp_path,
    )
    assert "'before': every knob at its prior (replays of Table 1: 1)" in report.notes
    checks = report.checks["Table 1 (section 3 targets)"]
    assert len(checks) == 5 * 3 + 6  # three a fixture; goals, two shares, own goals for, the goalie twice
    # Two replays a fixture: each probability is 0, 50 or 100 %, and passes at its threshold;
    # the goal-difference checks carry the 1997 differences (1-0, 2-2, 1-0, 0-0, 0-1).
    for c in checks:
        if "P(1997 result)" in c.name or "P(1997 score)" in c.name:
            assert c.value in (0.0, 50.0, 100.0), c
            assert c.passed == (c.value >= (25 if "result" in c.name else 8)), c
    assert [c.value for c in checks if "goal difference" in c.name] == [1, 0, 1, 0, -1]
    never = [c.name for c in report.checks["Checks the calibration never saw"]]
    assert never[0].startswith("the paper's cause") and any("RMIT" in n for n in never)
    assert report.checks["Styles"] and len(report.figures) == 5 and all(p.is_file() for p in report.figures)
    fidelity.update_doc(doc, report)
    text = doc.read_text()
    assert text.startswith("# Fidelity\n\nprose") and text.endswith("more prose\n") and "old" not in text
    assert "fidelity/fixture-0.png" in text and "| check |" in text


@pytest.mark.parametrize("bad", [0, -3, 2.5, True])
def test_the_report_refuses_a_bad_before_replays(bad):
    with pytest.raises(ValueError, match="before_replays must be an int >= 1"):
        fidelity.measure(replays=1, before_replays=bad, round_robin_replays=0, style_replays=0)


def test_the_report_refuses_the_calibrations_own_seed(tmp_path, monkeypatch):
    data = tmp_path / "calibration.json"
    data.write_text('{"format": 1, "fit": {"seed": 11}, "settings": {}}')
    monkeypatch.setattr(fidelity.calibration, "data_path", lambda: data)
    with pytest.raises(ValueError, match="seed 11 is the calibration's own root seed"):
        fidelity.measure(replays=1, seed=11, round_robin_replays=0, style_replays=0, match_seconds=1.0)


def test_checks_made_of_numpy_values_write_as_json():
    import json

    check = fidelity.Check(
        "ratio", np.float64(1.17), ">= 1.5", np.bool_(False), np.float64(0.8), np.float64(1.7)
    )
    assert json.loads(json.dumps(check.as_dict())) == {
        "name": "ratio", "value": 1.17, "target": ">= 1.5", "passed": False, "low": 0.8, "high": 1.7,
    }  # fmt: skip


#: Ten replays of Table 1, made by hand (home, away) per fixture; 1997: 1-0, 2-2, 1-0, 0-0, 0-1.
_SCORES = {
    0: [(1, 0)] * 4 + [(0, 0)] * 3 + [(0, 2)] * 3,  # W 40 %, the 1-0 40 %; GD -2,-2,-2,0,0,0,1,1,1,1
    1: [(2, 2)] * 2 + [(1, 1)] * 3 + [(3, 0)] * 5,  # D 50 %, the 2-2 20 %; GD 0 x 5, 3 x 5
    2: [(2, 1)] * 10,  # W 100 %, the 1-0 never; GD 1
    3: [(0, 0)] * 9 + [(0, 3)],  # D 90 %, the 0-0 90 %; GD's 5 % quantile -3 + 0.45 * 3 = -1.65
    4: [(0, 1)] * 10,  # L 100 %, the 0-1 100 %
}


def _table1_run():
    from robocup97.tournament import schedule

    sched = schedule.load("robocup97")
    rows = []
    for f, scores in _SCORES.items():
        for replay, (gf, ga) in enumerate(scores):
            rows.append(
                {
                    "fixture": f,
                    "replay": replay,
                    "away_name": sched.fixtures[f].away,
                    "home_goals": gf,
                    "away_goals": ga,
                    # own goals: one for the Trackies in every 2-1, one for USC in the two 2-2s
                    "home_own_goals": int(f == 2),
                    "away_own_goals": int(f == 1 and replay < 2),
                    # by the last touch, also both 0-2s of replays 7 and 8 against RMIT
                    "home_own_goals_last_touch": int(f == 2),
                    "away_own_goals_last_touch": int(f == 1 and replay < 2)
                    + 2 * int(f == 0 and replay in (7, 8)),
                }
            )
    # The Trackies' (home) own goals: the two in the 2-2s are their goalie's (home_0) in
    # replay 0, an attacker's in replay 1; the four last-touch ones against RMIT the goalie's,
    # but shots it deflected (credited to RMIT).
    goal = {"kind": "goal", "own_goal": True, "last_touch_own_goal": True}
    deflected = goal | {"own_goal": False, "robot": "away_1", "last_touch": "home_0"}
    events = pd.DataFrame(
        [goal | {"fixture": 1, "replay": 0, "robot": "home_0", "last_touch": "home_0"},
         goal | {"fixture": 1, "replay": 1, "robot": "home_2", "last_touch": "home_2"},
         *(deflected | {"fixture": 0, "replay": r} for r in (7, 7, 8, 8)),
         {"kind": "kickoff", "fixture": 0, "replay": 0, "own_goal": False, "last_touch_own_goal": False,
          "robot": None, "last_touch": None}]
    )  # fmt: skip
    robots = pd.DataFrame(
        [{"fixture": f, "replay": r, "robot": f"{side}_{k}", "side": side,
          "role": "goalie" if k == 0 else "attacker"}
         for f in range(5) for r in range(10) for side in ("home", "away") for k in range(5)]
    )  # fmt: skip
    return SimpleNamespace(
        root_seed=5, schedule=sched, matches=pd.DataFrame(rows), events=events, robots=robots
    )


def test_the_per_fixture_checks_of_a_hand_made_table1():
    # Every value worked out by hand from _SCORES. Catches a draw counted as a win (fixture
    # 1's P(result) 0 % or fixture 0's 70 %), the goal columns swapped (fixture 0: P(W) 30 %,
    # P(1-0) 0 %), the goal difference's sign or quantiles, and a wrong aggregate.
    checks, table = fidelity.fixture_checks(_table1_run())
    got = {c.name: (c.value, c.passed) for c in checks}
    rmit, usc, uttori, usc2, bolivia = (
        "rmit_raiders (1-0)",
        "usc_dreamteam (2-2)",
        "uttori_united (1-0)",
        "usc_dreamteam (0-0)",
        "spirit_of_bolivia (0-1)",
    )
    expected = {
        f"{rmit}: P(1997 result)": (40.0, True),
        f"{rmit}: 1997 goal difference +1 in the central 80 %": (1, True),  # [-2, +1]
        f"{rmit}: P(1997 score)": (40.0, True),
        f"{usc}: P(1997 result)": (50.0, True),
        f"{usc}: 1997 goal difference +0 in the central 80 %": (0, True),  # [0, +3]
        f"{usc}: P(1997 score)": (20.0, True),
        f"{uttori}: P(1997 result)": (100.0, True),
        f"{uttori}: 1997 goal difference +1 in the central 80 %": (1, True),
        f"{uttori}: P(1997 score)": (0.0, False),
        f"{usc2}: P(1997 result)": (90.0, True),
        f"{usc2}: 1997 goal difference +0 in the central 80 %": (0, True),  # [-0.3, 0]: the 10 % quantile
        f"{usc2}: P(1997 score)": (90.0, True),
        f"{bolivia}: P(1997 result)": (100.0, True),
        f"{bolivia}: P(1997 score)": (100.0, True),
        # goals: 10 + 29 + 30 + 3 + 10 = 82 in ten replays (8.2: inside 5.5-8.5); own goals
        # as credited 10 + 2 = 12 (14.6 %: below 20-38 %), by the last touch 12 + 4 = 16
        "all goals, per five matches": (8.2, True),
        "own goals, share of all goals (as credited)": (100 * 12 / 82, False),
        "own goal share by the last touch (not judged)": (100 * 16 / 82, True),
        "the Trackies' own goals for, per five matches": (1.0, False),  # below 1.5-3
        # the goalie: one credited own goal in ten replays, five by the last touch
        "the Trackies goalie's own goals, per five matches": (0.1, True),
        "the Trackies goalie's own goals by the last touch (not judged)": (0.5, True),
    }
    for name, (value, passed) in expected.items():
        assert got[name][0] == pytest.approx(value) and got[name][1] == passed, name
    assert table["W/D/L %"].tolist() == ["40/30/30", "50/50/0", "100/0/0", "0/90/10", "0/0/100"]
    assert table["GD central 80 %"].tolist() == ["[-2, +1]", "[+0, +3]", "[+1, +1]", "[-0, +0]", "[-1, -1]"]
    assert table["goals for"].tolist() == ["0.40", "2.20", "2.00", "0.00", "0.00"]


@pytest.mark.parametrize(
    ("order", "met"),
    [
        (["USC Dreamteam", "Trackies", "RMIT Raiders"], True),
        (["Trackies", "RMIT Raiders", "USC Dreamteam"], False),
    ],
)
def test_the_top_two_on_points_are_read_off_the_standings(order, met):
    # standings() is sorted best first, with the team's name in its "team" column and a plain
    # row index (robocup97.tournament.views.standings): the check passes when its first two
    # rows are the Trackies and USC in either order. Catches a third row counted, or the row
    # index read instead of the names (which failed the 2026 record with "0 of 2").
    m = pd.DataFrame(
        {"replay": [0], "home_name": ["Trackies"], "away_name": ["USC Dreamteam"], "result": ["D"]}
    )
    table = pd.DataFrame({"team": order, "points": [9, 6, 3]})
    res = SimpleNamespace(root_seed=1, matches=m, standings=lambda: table)
    checks, _ = fidelity.league_checks(res)
    top = next(c for c in checks if "top two" in c.name)
    assert top.passed == met and top.value == (2 if met else 1)
