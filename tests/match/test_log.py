"""The match log: saved, loaded, and re-simulated hash for hash without the teams."""

from __future__ import annotations

import numpy as np
import pytest

from robocup97.field import ATTACKER, GOALIE
from robocup97.match import MatchLog, MatchLogError, play_match
from robocup97.match.log import rules_from_dict, rules_to_dict
from robocup97.referee import MatchRules

from ..files import damaged
from .players import HOLO, SHORT, Faulty, Pusher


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


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    """A 90-step log on disk and its bytes."""
    holo = (GOALIE,) + (HOLO,) * 2 + (ATTACKER,) * 2
    log = play_match(Pusher(), Pusher(holo), seed=9, rules=SHORT, noise="clean", record=True).log
    path = log.save(tmp_path_factory.mktemp("saved") / "match.npz")
    return log, path.read_bytes()


def test_a_damaged_or_truncated_log_is_refused_naming_the_file(saved, tmp_path):
    _, data = saved
    for what, bad in damaged(data).items():
        path = tmp_path / "bad.npz"
        path.write_bytes(bad)
        with pytest.raises(MatchLogError, match="could not be read") as caught:
            MatchLog.load(path)
        assert str(path) in str(caught.value) and "\n" not in str(caught.value), what
    with pytest.raises(MatchLogError, match="No such file"):
        MatchLog.load(tmp_path / "absent.npz")


def test_a_log_whose_arrays_do_not_fit_its_configuration_is_refused(saved, tmp_path):
    log, _ = saved
    fields = {k: getattr(log, k) for k in log.__dataclass_fields__}
    cases = {
        "PWS action outside": {"pws_actions": log.pws_actions + 9},
        "not finite": {"holonomic_actions": log.holonomic_actions * np.nan},
        "hashes for 90 steps": {"hashes": log.hashes[:-1]},
        "PWS actions of shape": {"pws_actions": log.pws_actions[:, :3]},
        "holonomic actions of shape": {"holonomic_actions": log.holonomic_actions[:50]},
        "do not match the line-ups": {"pws_agents": log.pws_agents[::-1]},
        "configuration is damaged": {"config": {**log.config, "home": {"robots": []}}},
    }
    for message, change in cases.items():
        path = MatchLog(**(fields | change)).save(tmp_path / "odd.npz")
        with pytest.raises(MatchLogError, match=message):
            MatchLog.load(path)


def test_rules_round_trip_and_an_older_log_keeps_the_quarter_spots():
    # A log records every rule; one written before ``stuck_spots`` existed was played with
    # the quarter spots, and must replay with them, not today's default.
    rules = MatchRules(match_seconds=30.0, stuck_spots="quarter")
    assert rules_from_dict(rules_to_dict(rules)) == rules
    assert rules_from_dict({"match_seconds": 30.0}).stuck_spots == "quarter"
    assert rules_from_dict(rules_to_dict(MatchRules())).stuck_spots == "halfway"
