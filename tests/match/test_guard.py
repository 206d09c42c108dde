"""The guard: a team that raises, returns bad actions, is slow or hangs gets its status."""

from __future__ import annotations

import time

import pytest

from robocup97.field import GOALIE
from robocup97.match import Status, play_match

from .players import HOLO, SHORT, Faulty, Pusher


def test_act_raising_is_an_error_and_a_forfeit_not_a_crash():
    result = play_match(Pusher(), Faulty("raise", at=10), seed=1, rules=SHORT, noise="clean")
    assert result.away_status is Status.ERROR and result.home_status is Status.OK
    assert result.forfeit == "away" and result.winner == "home"
    assert "ZeroDivisionError" in result.error and "divided by zero" in result.error
    assert "Traceback" in result.error and "players.py" in result.error
    assert result.steps == 9  # steps 1-9 were played; the tenth call raised


def test_reset_raising_is_an_error_before_kickoff():
    result = play_match(Faulty("reset"), Pusher(), seed=1, rules=SHORT, noise="clean")
    assert result.home_status is Status.ERROR and result.forfeit == "home" and result.steps == 0
    assert "batteries" in result.error


@pytest.mark.parametrize(
    ("how", "robot", "value"),
    [
        ("out of space", "home_2", "9"),
        ("negative", "home_3", "-1"),
        ("float", "home_1", "3.5"),
        ("none", "home_4", "None"),
        ("string", "home_0", "'fast'"),
        ("missing list", "home_4", "missing"),
        ("missing key", "home_3", "missing"),
        ("unknown key", None, "7"),
        ("not a container", None, "None"),
    ],
)
def test_invalid_pws_actions_name_the_robot_and_value(how, robot, value):
    result = play_match(Faulty(how, at=5), Pusher(), seed=2, rules=SHORT, noise="clean")
    assert result.home_status is Status.INVALID, result.error
    assert result.away_status is Status.OK and result.forfeit == "home" and result.winner == "away"
    assert result.steps == 4
    if robot:
        assert repr(robot) in result.error
    assert value in result.error


@pytest.mark.parametrize("how", ["six", "six in an array"])
def test_more_than_five_actions_is_invalid_not_an_error(how):
    # Six actions for five robots is a bad answer (INVALID, the count named), not a crash of
    # the match (ERROR) nor a sixth action silently dropped (OK).
    result = play_match(Faulty(how, at=5), Pusher(), seed=2, rules=SHORT, noise="clean")
    assert result.home_status is Status.INVALID, (result.home_status, result.error)
    assert result.forfeit == "home" and result.steps == 4
    assert "returned 6 actions; expected 5" in result.error


@pytest.mark.parametrize("how", ["nan", "too big", "string", "booleans"])
def test_invalid_holonomic_actions(how):
    robots = (GOALIE,) + (HOLO,) * 4
    result = play_match(Pusher(), Faulty(how, at=3, robots=robots), seed=2, rules=SHORT, noise="clean")
    assert result.away_status is Status.INVALID and result.forfeit == "away"
    assert "away_" in result.error


def test_a_slow_team_times_out_when_its_overage_bank_is_spent():
    # A budget wide enough that a loaded machine's ordinary steps stay inside it.
    result = play_match(
        Pusher(),
        Faulty("sleep", at=5, sleep_s=0.15),
        seed=5,
        rules=SHORT,
        noise="clean",
        step_budget_s=0.05,
        overage_s=0.25,
    )
    assert result.away_status is Status.TIMEOUT and result.forfeit == "away"
    # Spent by slow steps, or interrupted with the rest of it: the message says the bank is spent.
    assert "the overage bank is spent" in result.error and "0.25 s overage bank" in result.error
    # 100 ms over budget per slow step, a 250 ms bank: the third slow step spends it.
    assert 5 + 1 <= result.steps <= 5 + 3


def test_a_hanging_team_is_interrupted():
    start = time.perf_counter()
    result = play_match(
        Faulty("hang", at=3), Pusher(), seed=5, rules=SHORT, noise="clean", step_budget_s=0.01, overage_s=0.2
    )
    assert result.home_status is Status.TIMEOUT and "interrupted" in result.error
    assert time.perf_counter() - start < 5.0


def test_in_a_worker_thread_a_slow_team_still_times_out():
    import threading

    results = []
    worker = threading.Thread(
        target=lambda: results.append(
            play_match(
                Pusher(),
                Faulty("sleep", at=5),
                seed=5,
                rules=SHORT,
                noise="clean",
                step_budget_s=0.01,
                overage_s=0.05,
            )
        )
    )
    worker.start()
    worker.join(timeout=60)
    assert results and results[0].away_status is Status.TIMEOUT


def test_a_good_team_is_not_slowed_or_timed_out_by_the_budget():
    result = play_match(
        Pusher(), Pusher(), seed=6, rules=SHORT, noise="clean", step_budget_s=0.005, overage_s=0.5
    )
    assert result.home_status is Status.OK and result.away_status is Status.OK
    assert result.home_act_seconds / result.steps < 0.005


def test_the_env_says_which_getter_needs_a_reset_first():
    import robocup97

    env = robocup97.parallel_env()
    for getter in ("score", "events"):
        with pytest.raises(
            AttributeError, match=rf"RoboCup97Env.{getter} cannot be accessed before reset\(\)"
        ):
            getattr(env, getter)
    for method in ("state", "state_hash", "robot_stats"):
        with pytest.raises(
            AttributeError, match=rf"RoboCup97Env.{method}\(\) cannot be accessed before reset"
        ):
            getattr(env, method)()
