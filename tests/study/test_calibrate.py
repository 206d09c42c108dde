"""The calibration command: Table 1's distinct fixtures, the loss, settings in play, the search."""

from __future__ import annotations

import json
import math
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from robocup97 import calibration
from robocup97.field import STEP_SECONDS
from robocup97.referee import Event
from robocup97.study import calibrate
from robocup97.tournament.schedule import load


def test_table1_has_four_distinct_fixtures_and_usc_stands_twice():
    schedule, stands_for = calibrate.distinct(load("robocup97"))
    assert [f.away for f in schedule.fixtures] == [
        "rmit_raiders",
        "usc_dreamteam",
        "uttori_united",
        "spirit_of_bolivia",
    ]
    assert stands_for == (0, 1, 2, 1, 3)


def test_a_score_probability_is_its_share_smoothed_towards_a_poisson_fit():
    scores = np.array([[1, 0]] * 30 + [[0, 0]] * 70)
    assert calibrate.score_probability(1, 0, scores) == pytest.approx(0.3, abs=0.01)
    unseen = calibrate.score_probability(2, 2, scores)
    assert 0 < unseen < 1e-3
    # With no replays at all the Poisson prior (rates 1/2) alone decides.
    assert calibrate.score_probability(0, 0, np.zeros((0, 2), int)) == pytest.approx(math.exp(-1.0))


def _matches(rows):
    return pd.DataFrame(rows, columns=["fixture", "replay", "home_goals", "away_goals", "home_own_goals",
                                       "away_own_goals"])  # fmt: skip


def test_the_loss_is_the_nll_of_the_1997_scores_plus_the_aggregate_penalties():
    schedule = load("robocup97")
    _, stands_for = calibrate.distinct(schedule)
    # Every replay repeats 1997: 1-0, 2-2 (both USC own goals), 1-0, 0-1; the final 0-0 cannot also happen.
    rows = []
    for r in range(50):
        rows += [(0, r, 1, 0, 0, 0), (1, r, 2, 2, 2, 0), (2, r, 1, 0, 0, 0), (3, r, 0, 1, 0, 0)]
    result = calibrate.loss(_matches(rows), schedule, stands_for)
    p = [calibrate.score_probability(*s, np.array(x)) for s, x in [
        ((1, 0), [[1, 0]] * 50), ((2, 2), [[2, 2]] * 50), ((1, 0), [[1, 0]] * 50), ((0, 0), [[2, 2]] * 50),
        ((0, 1), [[0, 1]] * 50)]]  # fmt: skip
    assert result.p_scores == pytest.approx(tuple(p))
    assert result.nll == pytest.approx(-sum(math.log(v) for v in p))
    # A Table 1 of these: 1 + 4 + 1 + 4 + 1 = 11 goals, 4 of them own goals, all Trackies' own goals for.
    assert result.aggregates == pytest.approx(
        {"own goal share": 4 / 11, "Trackies own goals for": 4.0, "goals": 11.0}
    )
    # Bands: goals 5.5-8.5 (11 is 2.5 over, in band widths 2.5 / 3), the Trackies' own goals
    # for 1.5-3 (4 is 1 over, 1 / 1.5), the share 20-38 % (36 %: inside, no penalty).
    assert result.penalties == pytest.approx(
        {"own goal share": 0.0, "Trackies own goals for": 5.0 * (1 / 1.5) ** 2, "goals": 5.0 * (2.5 / 3) ** 2}
    )
    assert result.total == pytest.approx(result.nll + result.penalty)
    quiet = calibrate.loss(_matches([(f, r, 0, 0, 0, 0) for r in range(50) for f in range(4)]), schedule,
                           stands_for)  # fmt: skip
    assert quiet.penalties["goals"] == pytest.approx(calibrate.PENALTY * (5.5 / 3) ** 2)


def test_settings_play_plays_the_link_it_is_given_and_keeps_clean_clean():
    from robocup97.tournament import MatchTask, match_seed
    from robocup97.tournament.schedule import MatchSettings
    from robocup97.vision import noise

    noisy = calibrate.SettingsPlay.of({"robocup97.bad_frames": 0.3, "robocup97.burst_seconds": 0.2})
    name = noisy.noise("robocup97")
    assert name.startswith(calibrate.PROFILE_PREFIX)
    assert noise.PROFILES[name].link.bad_fraction == pytest.approx(0.3)
    assert noisy.noise("clean") == "clean"
    task = MatchTask(0, 0, match_seed(1, 0, 0), "trackies", "rmit_raiders", MatchSettings(match_seconds=20.0))
    shares = [
        calibrate.SettingsPlay.of({"robocup97.bad_frames": b})(task).robots[1]["dropout"] for b in (0.02, 0.3)
    ]
    assert shares[0] < 0.1 < shares[1]
    with pytest.raises(ValueError, match=r"rmit_raiders\.speed"):
        calibrate.SettingsPlay.of({"rmit_raiders.speed": 3.0})


class FakePlay:
    """A stand-in match player whose goal rates follow two knobs (milliseconds a match)."""

    def __init__(self, settings):
        self.rates = (settings["rmit_raiders.speed"], 4 * settings["robocup97.bad_frames"])

    def __call__(self, task):
        rng = np.random.default_rng(task.seed)
        goals = rng.poisson(self.rates)
        own = int(rng.random() < 0.4) * int(goals[0] > 0)
        steps = task.settings.match_steps
        events = [Event(1 + k, STEP_SECONDS, "goal", side, f"{side}_1", o, f"{side}_1", o)
                  for side, n in (("home", goals[0]), ("away", goals[1])) for k in range(n)
                  for o in [k < own and side == "home"]]  # fmt: skip
        robots = [{"agent": f"{s}_{k}", "role": "attacker", "distance": 0.0, "touches": 0, "shots": 0}
                  for s in ("home", "away") for k in range(5)]  # fmt: skip
        return SimpleNamespace(home="T", away="O", home_goals=int(goals[0]), away_goals=int(goals[1]),
                               home_status="OK", away_status="OK", forfeit=None, error=None, events=events,
                               robots=robots, steps=steps, wall_time=0.0, log=None)  # fmt: skip


def _search(tmp_path, name):
    evaluate = calibrate.Evaluator(tmp_path / name, seed=3, match_seconds=10.0, play=FakePlay)
    return calibrate.search(evaluate, trials=12, replays=2, rungs=3, finalists=2, final_replays=8, seed=5)


def test_the_search_stays_in_range_prunes_and_repeats_itself(tmp_path):
    first, again = _search(tmp_path, "a"), _search(tmp_path, "b")
    assert first.settings == again.settings
    pd.testing.assert_frame_equal(first.history, again.history)
    assert (first.history["state"] == "pruned").any() and (first.history["state"] == "complete").any()
    assert first.history["trial"].tolist() == list(range(12))
    speed = calibration.knob_by_name()["rmit_raiders.speed"]
    assert first.history.loc[0, "rmit_raiders.speed"] == speed.prior
    for knob in calibration.knobs():
        assert knob.low <= first.settings[knob.name] <= knob.high
    assert first.loss.total <= first.prior_loss.total and first.loss.replays == 8
    assert list(first.finalists["trial"])[-1] == "priors"


def test_the_command_writes_the_same_file_twice(tmp_path):
    args = ["--trials", "2", "--replays", "1", "--rungs", "1", "--finalists", "1", "--final-replays", "1",
            "--match-seconds", "2", "--workers", "1"]  # fmt: skip
    for run in ("one", "two"):
        assert (
            calibrate.main([*args, "--out", str(tmp_path / run), "--data", str(tmp_path / f"{run}.json")])
            == 0
        )
    one, two = (tmp_path / "one.json").read_text(), (tmp_path / "two.json").read_text()
    assert one == two
    data = calibration.read(tmp_path / "one.json")
    assert (
        data["settings"].keys() == calibration.knob_by_name().keys()
        and data["fit"]["seed"] == calibrate.FIT_SEED
    )
    assert (tmp_path / "one" / "history.csv").read_text() == (tmp_path / "two" / "history.csv").read_text()
    assert json.loads((tmp_path / "one" / "timing.json").read_text())["matches_played"] > 0
    assert calibrate.main(["--trials", "0"]) == 2


def test_the_module_command_plays_its_trials_on_worker_processes(tmp_path):
    # Run as ``python -m``, the module is ``__main__``: a SettingsPlay defined there cannot be
    # unpickled by the workers (this failed every match of the fit once the module moved).
    import subprocess
    import sys

    args = ["--trials", "1", "--replays", "1", "--rungs", "1", "--finalists", "1", "--final-replays", "1",
            "--match-seconds", "1", "--workers", "2", "--out", str(tmp_path / "o"),
            "--data", str(tmp_path / "c.json")]  # fmt: skip
    done = subprocess.run(
        [sys.executable, "-m", "robocup97.study.calibrate", *args],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert calibration.read(tmp_path / "c.json")["fit"]["trials"] == 1


def test_the_command_run_again_into_its_folder_resumes_and_writes_the_same_file(tmp_path):
    # With two rungs a trial's folder ends with 2 replays; the rerun asks again for its first
    # rung (1 replay). It must reuse the saved matches, score the same first replays and play
    # nothing new (it once failed at trial 0: "holds 2 replays' matches ... asks for 1").
    args = ["--trials", "2", "--replays", "1", "--rungs", "2", "--finalists", "1", "--final-replays", "2",
            "--match-seconds", "2", "--workers", "1", "--out", str(tmp_path / "o")]  # fmt: skip
    assert calibrate.main([*args, "--data", str(tmp_path / "one.json")]) == 0
    first = json.loads((tmp_path / "o" / "timing.json").read_text())["matches_played"]
    assert calibrate.main([*args, "--data", str(tmp_path / "two.json")]) == 0
    assert (tmp_path / "one.json").read_text() == (tmp_path / "two.json").read_text()
    assert first > 0 and json.loads((tmp_path / "o" / "timing.json").read_text())["matches_played"] == 0
