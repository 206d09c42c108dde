"""The fidelity report: targets, the clean-link ratio, the league checks, styles, figures, the doc block."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from robocup97 import fidelity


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
    res = SimpleNamespace(root_seed=1, matches=m, standings=lambda: pd.DataFrame())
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
    names = [c.name for c in report.checks["Table 1 (section 3 targets)"]]
    assert len(names) == 5 * 3 + 3 and any("P(1997 score)" in n for n in names)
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


def test_the_score_grid_sums_to_one_and_caps_big_scores():
    m = pd.DataFrame({"fixture": [0, 0, 0, 1], "home_goals": [0, 7, 1, 0], "away_goals": [0, 1, 1, 0]})
    grid = fidelity.score_grid(m, 0)
    assert grid.sum() == pytest.approx(1.0) and grid[fidelity.MAX_GOALS, 1] == pytest.approx(1 / 3)


def test_checks_made_of_numpy_values_write_as_json():
    import json

    check = fidelity.Check(
        "ratio", np.float64(1.17), ">= 1.5", np.bool_(False), np.float64(0.8), np.float64(1.7)
    )
    assert json.loads(json.dumps(check.as_dict())) == {
        "name": "ratio", "value": 1.17, "target": ">= 1.5", "passed": False, "low": 0.8, "high": 1.7,
    }  # fmt: skip
