"""play_match: a complete result, seeds, arguments, and the forfeit rule."""

from __future__ import annotations

import dataclasses

import pytest

from robocup97.field import ATTACKER, GOALIE, VisionLink
from robocup97.match import MatchResult, Status, play_match
from robocup97.referee import Event
from robocup97.teams import TeamLoadError

from .players import HOLO, SHORT, Faulty, Pusher

PWS = (GOALIE,) + (ATTACKER,) * 4


def test_plays_to_full_time_with_a_complete_result():
    calls = []
    result = play_match(
        Pusher(), Pusher(), seed=4, rules=SHORT, noise="clean", progress=lambda s, t: calls.append(s)
    )
    assert isinstance(result, MatchResult)
    assert result.steps == SHORT.match_steps == 90
    assert result.home_status is Status.OK and result.away_status is Status.OK
    assert result.forfeit is None and result.error is None and result.log is None
    assert result.home == result.away == "Pushers"
    assert all(isinstance(e, Event) for e in result.events)
    assert result.events[0].kind == "kickoff" and result.events[-1].kind == "full_time"
    goals = [e for e in result.events if e.kind == "goal"]
    assert result.home_goals + result.away_goals == len(goals)
    assert len(result.robots) == 10
    assert [r["agent"] for r in result.robots] == [f"home_{k}" for k in range(5)] + [
        f"away_{k}" for k in range(5)
    ]
    assert result.robots[0]["role"] == "goalie" and result.robots[1]["drive"] == "pws"
    assert sum(r["distance"] for r in result.robots) > 1.0
    assert result.home_uses_truth and result.away_uses_truth
    assert calls and calls[-1] == 90
    assert result.home_act_seconds > 0 and result.wall_time > result.home_act_seconds


def test_same_seed_same_match_and_a_team_object_can_play_again():
    home, away = Pusher(), Pusher()
    a = play_match(home, away, seed=11, rules=SHORT, noise="clean", record=True)
    b = play_match(home, away, seed=11, rules=SHORT, noise="clean", record=True)
    c = play_match(Pusher(), Pusher(), seed=12, rules=SHORT, noise="clean", record=True)
    assert a.log.hashes == b.log.hashes
    assert a.events == b.events and a.robots == b.robots
    assert a.log.hashes != c.log.hashes


def test_seed_must_be_a_whole_number():
    for bad in (-1, 1.5, "abc", None, True):
        with pytest.raises(ValueError, match="seed"):
            play_match(Pusher(), Pusher(), seed=bad, rules=SHORT)


def test_one_team_object_cannot_play_both_sides():
    team = Pusher()
    with pytest.raises(ValueError, match="two team objects"):
        play_match(team, team, seed=0, rules=SHORT)


def test_unknown_reference_fails_before_play():
    with pytest.raises(TeamLoadError, match="no such team"):
        play_match("no_such_team", Pusher(), seed=0, rules=SHORT)


HOLONOMIC = (GOALIE,) + (HOLO,) * 4


@pytest.mark.parametrize(
    ("home", "away", "statuses", "named"),
    [
        # the Nine v Nine: both return 9s, which only the env's check refuses
        (("out of space", PWS), ("out of space", PWS), ("INVALID", "INVALID"), ("'home_2'", "'away_2'")),
        # one side raises, the other returns a bad value
        (("raise", PWS), ("out of space", PWS), ("ERROR", "INVALID"), ("divided by zero", "'away_2'")),
        # a bad value against a missing robot (the guard's own shape check)
        (("nan", HOLONOMIC), ("missing list", PWS), ("INVALID", "INVALID"), ("'home_1'", "'away_4'")),
        (("missing key", PWS), ("negative", PWS), ("INVALID", "INVALID"), ("'home_3'", "'away_3'")),
        (("raise", PWS), ("raise", PWS), ("ERROR", "ERROR"), ("home team", "away team")),
    ],
)
def test_both_sides_faulting_in_one_step_both_forfeit(home, away, statuses, named):
    result = play_match(
        Faulty(home[0], at=6, robots=home[1]),
        Faulty(away[0], at=6, robots=away[1]),
        seed=3,
        rules=SHORT,
        noise="clean",
    )
    assert (result.home_status.value, result.away_status.value) == statuses
    assert result.forfeit == "both" and result.winner is None and result.steps == 5
    for text in named:
        assert text in result.error


def test_a_fault_on_one_side_only_forfeits_that_side():
    result = play_match(Pusher(), Faulty("out of space", at=6), seed=3, rules=SHORT, noise="clean")
    assert (result.home_status, result.away_status, result.forfeit) == (Status.OK, Status.INVALID, "away")
    assert result.winner == "home" and "'away_2'" in result.error and "home team" not in result.error


def test_bad_arguments_name_themselves():
    with pytest.raises(ValueError, match="rules must be"):
        play_match(Pusher(), Pusher(), seed=0, rules={"match_seconds": 3})
    with pytest.raises(ValueError, match="noise must be"):
        play_match(Pusher(), Pusher(), seed=0, rules=SHORT, noise=None)
    with pytest.raises(ValueError, match="progress must be"):
        play_match(Pusher(), Pusher(), seed=0, rules=SHORT, progress=5)
    with pytest.raises(ValueError, match="vision_path"):
        play_match("spirit_of_bolivia", "usc_dreamteam", seed=0, rules=SHORT, vision_path="x-ray")


def test_budget_arguments_are_checked():
    with pytest.raises(ValueError, match="step_budget_s"):
        play_match(Pusher(), Pusher(), seed=0, rules=SHORT, step_budget_s=0)
    with pytest.raises(ValueError, match="overage_s"):
        play_match(Pusher(), Pusher(), seed=0, rules=SHORT, overage_s=-1)


def test_a_team_with_a_camera_on_board_is_marked_in_the_result():
    on_board = (GOALIE,) + (dataclasses.replace(ATTACKER, vision=VisionLink.ONBOARD),) * 4
    result = play_match(Pusher(on_board), Pusher(), seed=3, rules=SHORT, noise="clean")
    assert result.home_marks == ("onboard",) and result.away_marks == ()
