"""play_match: results, the fault statuses and forfeit rule, time budgets, logs that re-simulate."""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np
import pytest

from robocup97.field import ATTACKER, GOALIE, Drive
from robocup97.lineup import Lineup
from robocup97.match import MatchLog, MatchResult, Status, play_match
from robocup97.referee import Event, MatchRules
from robocup97.teams import Team, TeamLoadError

SHORT = MatchRules(match_seconds=3.0)  # 90 steps
HOLO = dataclasses.replace(ATTACKER, drive=Drive.HOLONOMIC)


class Pusher(Team):
    """Drives everything forward; seeded wobble so seeds matter to the team too."""

    name = "Pushers"

    def __init__(self, robots: tuple = (GOALIE,) + (ATTACKER,) * 4) -> None:
        self.robots = robots
        self.steps = 0

    def lineup(self) -> Lineup:
        return Lineup(self.name, self.robots, ("truth",) * 5)

    def reset(self, seed: int) -> None:
        self.rng = np.random.default_rng(seed)
        self.steps = 0

    def act(self, observations, infos):
        assert len(observations) == 5 and len(infos) == 5
        self.steps += 1
        out = []
        for spec in self.robots:
            if spec.drive is Drive.PWS:
                out.append(int(self.rng.choice([5, 7, 8, 8, 8])))
            else:
                out.append(self.rng.uniform(-1, 1, size=3))
        return out


class Faulty(Pusher):
    """A pusher that misbehaves at step ``at`` in the way ``how`` says."""

    name = "Faulty"

    def __init__(self, how: str, at: int = 10, robots: tuple = (GOALIE,) + (ATTACKER,) * 4) -> None:
        super().__init__(robots)
        self.how, self.at = how, at

    def reset(self, seed: int) -> None:
        if self.how == "reset":
            raise RuntimeError("cannot find the batteries")
        super().reset(seed)

    def act(self, observations, infos):
        actions = super().act(observations, infos)
        if self.steps < self.at:
            return actions
        how = self.how
        if how == "raise":
            raise ZeroDivisionError("the motor controller divided by zero")
        if how == "sleep":
            time.sleep(0.03)
            return actions
        if how == "hang":
            while True:
                pass
        if how == "out of space":
            actions[2] = 9
        elif how == "negative":
            actions[3] = -1
        elif how == "float":
            actions[1] = 3.5
        elif how == "none":
            actions[4] = None
        elif how == "string":
            actions[0] = "fast"
        elif how == "nan":
            actions[1] = np.array([0.0, math.nan, 0.0])
        elif how == "too big":
            actions[1] = (0.0, 2.0, 0.0)
        elif how == "missing list":
            actions = actions[:4]
        elif how == "missing key":
            actions = {k: a for k, a in enumerate(actions) if k != 3}
        elif how == "unknown key":
            actions = {**dict(enumerate(actions)), 7: 8}
        elif how == "not a container":
            actions = None
        return actions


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


def test_act_raising_is_an_error_and_a_forfeit_not_a_crash():
    result = play_match(Pusher(), Faulty("raise", at=10), seed=1, rules=SHORT, noise="clean")
    assert result.away_status is Status.ERROR and result.home_status is Status.OK
    assert result.forfeit == "away" and result.winner == "home"
    assert "ZeroDivisionError" in result.error and "divided by zero" in result.error
    assert "Traceback" in result.error and "test_match.py" in result.error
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


@pytest.mark.parametrize("how", ["nan", "too big", "string"])
def test_invalid_holonomic_actions(how):
    robots = (GOALIE,) + (HOLO,) * 4
    result = play_match(Pusher(), Faulty(how, at=3, robots=robots), seed=2, rules=SHORT, noise="clean")
    assert result.away_status is Status.INVALID and result.forfeit == "away"
    assert "away_" in result.error


def test_both_sides_faulting_in_one_step_both_forfeit():
    result = play_match(
        Faulty("raise", at=6), Faulty("out of space", at=6), seed=3, rules=SHORT, noise="clean"
    )
    assert result.home_status is Status.ERROR
    # The away team's actions are judged only if the home team's act returned; here it
    # raised, so the env never saw the away team's bad action.
    assert result.forfeit in ("home", "both")
    result = play_match(Faulty("raise", at=6), Faulty("raise", at=6), seed=3, rules=SHORT, noise="clean")
    assert result.home_status is Status.ERROR and result.away_status is Status.ERROR
    assert result.forfeit == "both" and result.winner is None


def test_a_slow_team_times_out_when_its_overage_bank_is_spent():
    result = play_match(
        Pusher(),
        Faulty("sleep", at=5),
        seed=5,
        rules=SHORT,
        noise="clean",
        step_budget_s=0.01,
        overage_s=0.05,
    )
    assert result.away_status is Status.TIMEOUT and result.forfeit == "away"
    assert "budget" in result.error
    # 20 ms over budget per slow step, a 50 ms bank: the third slow step spends it.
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


def _resimulate(log: MatchLog) -> list[str]:
    env = log.make_env()
    env.reset(seed=log.seed)
    hashes = [env.state_hash()]
    for k in range(log.steps):
        env.step(log.actions(k))
        hashes.append(env.state_hash())
    return hashes


def test_a_log_re_simulates_hash_for_hash_without_the_teams(tmp_path):
    holo = (GOALIE,) + (HOLO,) * 2 + (ATTACKER,) * 2
    result = play_match(Pusher(), Pusher(holo), seed=9, rules=SHORT, noise="clean", record=True)
    log = result.log
    assert log.steps == result.steps == 90 and len(log.hashes) == 91
    assert log.pws_actions.dtype == np.int8 and log.pws_actions.shape == (90, 8)
    assert log.holonomic_actions.shape == (90, 2, 3)
    assert log.versions["numpy"] == np.__version__
    path = log.save(tmp_path / "match.npz")
    loaded = MatchLog.load(path)
    assert loaded.config == log.config and loaded.hashes == log.hashes and loaded.seed == 9
    assert np.array_equal(loaded.holonomic_actions, log.holonomic_actions)
    assert _resimulate(loaded) == list(log.hashes)


def test_a_forfeited_match_logs_the_steps_played():
    result = play_match(Pusher(), Faulty("raise", at=20), seed=3, rules=SHORT, noise="clean", record=True)
    assert result.log.steps == result.steps == 19
    assert _resimulate(result.log) == list(result.log.hashes)


def test_a_broken_log_file_is_refused(tmp_path):
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a log")
    with pytest.raises(ValueError, match="not a robocup97 match log"):
        MatchLog.load(bad)


def test_the_command_line_plays_lists_and_refuses_bad_teams(tmp_path, capsys):
    from robocup97.match import main

    log = tmp_path / "m.npz"
    assert (
        main(["spirit_of_bolivia", "usc_dreamteam", "--seconds", "1", "--seed", "3", "--record", str(log)])
        == 0
    )
    out = capsys.readouterr().out
    assert "The Spirit of Bolivia" in out and "OK" in out and MatchLog.load(log).seed == 3
    assert main(["--list"]) == 0 and "trackies" in capsys.readouterr().out
    assert main(["no_such_team", "trackies", "--seconds", "1"]) == 2
    assert "no such team" in capsys.readouterr().err
