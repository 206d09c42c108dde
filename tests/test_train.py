"""The training CLI: the studies refuse bad options before they train, and write their CSVs."""

from __future__ import annotations

import pandas as pd
import pytest

from robocup97.train import main


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (["--gamma", "0.9"], "--gamma sets one discount"),
        (["--gammas", "0.5"], "at least two distinct gammas"),
        (["--gammas", "0.5", "1.2"], "every gamma must be in [0, 1)"),
        (["--episodes", "1"], "--episodes must be >= 2"),
        (["--runs", "0"], "--runs must be >= 1"),
        (["--out", "study.txt"], "--out must name a .csv file"),
        (["--figure", "figure6.jpg"], "--figure must name a .png file"),
        (["--figure", "no/such/folder/figure6.png"], "cannot be written"),
        (["--figure-start", "best"], "--figure-start must be one of median, largest"),
        (["--seed", "-3", "--steps", "1000"], "seed must be an int >= 0"),
    ],
)
def test_gamma_refuses_bad_options(options, message, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["gamma", "--quiet", "--out", str(tmp_path / "g.csv"), *options]) == 2
    err = capsys.readouterr().err
    assert message in err, err
    assert not (tmp_path / "g.csv").exists()  # refused before anything ran


def test_gamma_writes_its_table(tmp_path, capsys):
    out = tmp_path / "gamma.csv"
    code = main(["gamma", "--quiet", "--steps", "100000", "--episodes", "10", "--runs", "2",
                 "--gammas", "0.5", "0.9", "--out", str(out)])  # fmt: skip
    assert code == 0
    printed = capsys.readouterr().out
    assert "paired" in printed and "target" in printed and "seeds 1997, 1998" in printed
    frame = pd.read_csv(out)
    assert {"time_to_goal_common_s", "time_to_goal_common_diff_s", "first_shot_distance_median_m"} <= set(
        frame["quantity"]
    )


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (["--schedules", "lem", "easy"], "unknown schedule(s) ['easy']"),
        (["--runs", "1"], "--runs must be >= 2"),
        (["--episodes", "0"], "--episodes must be >= 1"),
        (["--csv", "no/such/folder/s.csv"], "cannot be written"),
    ],
)
def test_schedules_refuses_bad_options(options, message, capsys):
    assert main(["schedules", "--quiet", *options]) == 2
    assert message in capsys.readouterr().err


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (["--runs", "0"], "--runs must be >= 1"),
        (["--episodes", "0"], "--episodes must be >= 1"),
        (["--every", "30000"], "snapshot_every must be a multiple of 50000"),
        (["--csv", "no/such/folder/d.csv"], "cannot be written"),
        (["--figure", "drift.jpg"], "--figure must name a .png file"),
    ],
)
def test_drift_refuses_bad_options(options, message, capsys):
    assert main(["drift", "--quiet", "--steps", "50000", "--every", "50000", *options]) == 2
    assert message in capsys.readouterr().err


def test_drift_writes_its_table(tmp_path, capsys):
    out = tmp_path / "drift.csv"
    figure = tmp_path / "drift.png"
    code = main(["drift", "--quiet", "--start", "zeros", "--runs", "1", "--steps", "50000", "--every",
                 "50000", "--episodes", "5", "--csv", str(out), "--figure", str(figure)])  # fmt: skip
    printed = capsys.readouterr().out
    assert code == 0 and "from zeros (seeds 1-1)" in printed and "the hand-written rules:" in printed
    assert "from zeros: mean success" in printed and figure.exists()
    frame = pd.read_csv(out)
    assert list(frame["step"].unique()) == [0, 50000] and set(frame["start_from"]) == {"zeros"}
