"""Teams inside the env: the learner's agents only, the PettingZoo contract, faults reported, exact copies."""

from __future__ import annotations

import copy
import pickle
import warnings

import numpy as np
import pytest
from pettingzoo.test import api_test, parallel_api_test
from pettingzoo.utils import parallel_to_aec

from robocup97 import ActionError, Lineup, MatchRules
from robocup97.field import ATTACKER, GOALIE
from robocup97.match import Status
from robocup97.rl import BENCH_DISTANCE, DrivenEnv, TeamFault, opponent_env
from robocup97.teams import PolicyTeam
from tests.test_env import assert_same

SHORT = MatchRules(match_seconds=20.0)
TRUTH = Lineup("learner", (GOALIE,) + (ATTACKER,) * 4, ("truth",) * 5)


def random_actions(env, rng):
    return {a: int(rng.integers(9)) for a in env.agents}


def test_the_learner_drives_five_robots_against_a_shipped_team():
    env = opponent_env("usc_dreamteam", rules=SHORT, noise="robocup97")
    assert env.possible_agents == [f"home_{k}" for k in range(5)]
    parallel_api_test(env, num_cycles=150)
    api_test(parallel_to_aec(opponent_env("spirit_of_bolivia", rules=SHORT)), num_cycles=40)


def test_the_learner_may_play_away_and_the_team_plays_for_real():
    env = opponent_env("trackies", side="away", rules=MatchRules(match_seconds=60.0))
    _, infos = env.reset(seed=1)
    assert env.possible_agents == [f"away_{k}" for k in range(5)]
    assert set(infos["away_0"]) >= {"step", "goals_for", "team_fault"} and "events" not in infos["away_0"]
    start = env.env.state()[4:].reshape(10, 6)[:5, :2].copy()
    rng = np.random.default_rng(0)
    for _ in range(200):
        env.step(random_actions(env, rng))
    moved = np.hypot(*(env.env.state()[4:].reshape(10, 6)[:5, :2] - start).T)
    assert moved.max() > 0.5  # the Trackies drive their robots


def test_a_team_reference_by_file_and_module_attr(tmp_path):
    path = tmp_path / "spinners.py"
    path.write_text(
        "from robocup97.teams import Team\nfrom robocup97.lineup import Lineup\n"
        "class Spinners(Team):\n    name = 'Spinners'\n"
        "    def lineup(self):\n        return Lineup(self.name)\n"
        "    def act(self, observations, infos):\n        return [2] * 5\n"
    )
    for reference in (f"{path}:Spinners", "robocup97_teams.spirit_of_bolivia:SpiritOfBolivia"):
        env = opponent_env(reference, rules=SHORT)
        env.reset(seed=0)
        env.step(dict.fromkeys(env.agents, 4))


def _team(policy, name="faulty"):
    return PolicyTeam(Lineup(name, (GOALIE,) + (ATTACKER,) * 4, ("truth",) * 5), policy)


def _raises_at(step):
    def policy(observations, infos):
        if infos[0]["step"] >= step:
            raise ZeroDivisionError("the team's own bug")
        return [4] * 5

    return policy


def _hangs(observations, infos):
    while infos[0]["step"] >= 2:
        pass
    return [4] * 5


FAULTS = {
    "raises": (_raises_at(5), {}, Status.ERROR, "ZeroDivisionError"),
    "nine": (lambda o, i: [9] * 5, {}, Status.INVALID, "away_0"),
    "four": (lambda o, i: [4] * 4, {}, Status.INVALID, "away_4"),
    "hangs": (_hangs, {"step_budget_s": 0.01, "overage_s": 0.1}, Status.TIMEOUT, "interrupted"),
}


@pytest.mark.parametrize("fault", FAULTS)
def test_a_faulty_team_raises_with_its_status(fault):
    policy, kw, status, named = FAULTS[fault]
    env = opponent_env(_team(policy), rules=SHORT, **kw)
    env.reset(seed=0)
    with pytest.raises(TeamFault) as info:
        for _ in range(20):
            env.step(dict.fromkeys(env.agents, 4))
    assert info.value.status is status and named in str(info.value) and info.value.side == "away"
    with pytest.raises(TeamFault):  # and again: a faulted team is not asked to play on
        env.step(dict.fromkeys(env.agents, 4))


@pytest.mark.parametrize("fault", FAULTS)
def test_a_faulty_team_forfeits_the_episode_when_asked(fault):
    policy, kw, status, named = FAULTS[fault]
    env = opponent_env(_team(policy), rules=SHORT, on_fault="forfeit", **kw)
    env.reset(seed=0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for _ in range(20):
            *_, truncations, infos = env.step(dict.fromkeys(env.agents, 4))
            if not env.agents:
                break
    assert env.agents == [] and all(truncations.values()) and infos["home_1"]["team_fault"]
    assert env.faults[0].status is status and named in env.faults[0].message
    assert any(named in str(w.message) for w in caught)
    env.reset(seed=1)  # the next episode starts with a fresh guard
    assert env.agents


def test_a_slow_team_times_out_on_its_budget():
    import time

    def slow(observations, infos):
        time.sleep(0.02)
        return [4] * 5

    env = opponent_env(_team(slow), rules=SHORT, step_budget_s=0.005, overage_s=0.05)
    env.reset(seed=0)
    with pytest.raises(TeamFault, match="overage bank") as info:  # spent, or interrupted once it is
        for _ in range(20):
            env.step(dict.fromkeys(env.agents, 4))
    assert info.value.status is Status.TIMEOUT and "faulty" in info.value.message


def test_the_learners_bad_action_is_its_own_error_and_no_team_moves():
    calls = []

    def counting(observations, infos):
        calls.append(infos[0]["step"])
        return [4] * 5

    env = opponent_env(_team(counting), rules=SHORT)
    env.reset(seed=0)
    env.step(dict.fromkeys(env.agents, 4))
    actions = dict.fromkeys(env.agents, 4)
    for bad in (9, "left", None):
        actions["home_2"] = bad
        with pytest.raises(ActionError, match="home_2"):
            env.step(actions)
    with pytest.raises(ActionError, match="home_4"):
        env.step({a: 4 for a in env.agents if a != "home_4"})
    with pytest.raises(ActionError, match="away_1"):
        env.step(dict.fromkeys(env.agents, 4) | {"away_1": 4})
    assert calls == [0]  # refused steps never reached the team


def test_benched_robots_stand_far_off_and_nobody_sees_them():
    home = Lineup("eyes", (GOALIE,) + (ATTACKER,) * 4, ("blobs",) * 5)
    bench = ("home_2", "home_3", "home_4", *(f"away_{k}" for k in range(5)))
    env = DrivenEnv(home=home, away=TRUTH, learners=("home_0", "home_1"), bench=bench, rules=SHORT)
    obs, _ = env.reset(seed=0)
    positions = env.env.state()[4:].reshape(10, 6)[:, :2]
    assert (positions[2:, 1] < -BENCH_DISTANCE).all()
    rng = np.random.default_rng(0)
    for _ in range(300):
        obs, *_ = env.step(random_actions(env, rng))
        for agent in ("home_0", "home_1"):
            robots = obs[agent].reshape(6, 13)[3:, 0]  # seen flags of the three robot slots
            assert robots.sum() <= 1, agent  # at most the other learner robot
    moved = env.env.state()[4:].reshape(10, 6)[2:, :2] - positions[2:]
    assert np.abs(moved).max() < 1e-9  # benched robots stand still


def test_every_robot_needs_a_driver():
    with pytest.raises(ValueError, match="home_4 has no driver"):
        DrivenEnv(home=TRUTH, learners=("home_0", "home_1", "home_2", "home_3"))
    with pytest.raises(ValueError, match="both learners and benched"):
        DrivenEnv(home=TRUTH, learners=("home_0",), bench=("home_0",))
    with pytest.raises(ValueError, match="referee"):
        DrivenEnv(home=TRUTH, learners=("referee",))
    with pytest.raises(ValueError, match="on_fault"):
        opponent_env(on_fault="ignore")
    with pytest.raises(ValueError, match="team reference"):
        DrivenEnv(away=42)


def test_a_learner_among_a_teams_robots_in_its_own_mode():
    """The learner takes robot 1 of the Trackies in ``truth``; the team sees a placeholder there."""
    seen = []

    class Recording(PolicyTeam):
        pass

    trackies = __import__("robocup97.teams", fromlist=["load_team"]).load_team("trackies")
    team = Recording(
        trackies.lineup(), lambda o, i: (seen.append(o[1]), trackies.act(o, i))[1], trackies.reset
    )
    env = DrivenEnv(
        home=team, away="spirit_of_bolivia", learners=("home_1",), observation="truth", rules=SHORT
    )
    obs, _ = env.reset(seed=0)
    assert env.observation_space("home_1").shape == (48,) and obs["home_1"].shape == (48,)
    for _ in range(10):
        env.step({"home_1": 8})
    assert all(np.array_equal(s, np.zeros(5, dtype=np.int64)) for s in seen)


def test_a_mid_episode_copy_replays_the_teams_too():
    env = opponent_env("trackies", rules=MatchRules(match_seconds=30.0), noise="robocup97")
    env.reset(seed=4)
    rng = np.random.default_rng(3)
    for _ in range(250):
        env.step(random_actions(env, rng))
    copies = {"pickle": pickle.loads(pickle.dumps(env)), "deepcopy": copy.deepcopy(env)}
    for _ in range(200):
        actions = random_actions(env, rng)
        expected = env.step(actions)
        for other in copies.values():
            assert_same(expected, other.step(dict(actions)))
    assert all(c.state_hash() == env.state_hash() for c in copies.values())


def test_a_team_that_breaks_the_protocol_makes_the_copy_fail_loudly():
    state = {"calls": 0}

    def sloppy(observations, infos):  # keeps match state outside reset(): a copy cannot replay it
        state["calls"] += 1
        return [8 if state["calls"] % 7 < 3 else 2] * 5

    team = _team(sloppy)
    env = opponent_env(team, rules=SHORT)
    env.reset(seed=0)
    for _ in range(80):
        env.step(dict.fromkeys(env.agents, 4))
    with pytest.raises(RuntimeError, match="not deterministic"):
        copy.deepcopy(env)


def test_the_state_leaves_benched_robots_out_and_lies_in_its_space():
    # shoot: home_1 and the ball on the field, the other nine benched 10 km away.
    bench = [f"home_{k}" for k in (0, 2, 3, 4)] + [f"away_{k}" for k in range(5)]
    env = DrivenEnv(home=TRUTH, away=TRUTH, learners=["home_1"], bench=bench, rules=SHORT)
    env.reset(seed=3)
    assert env.state_robots == ("home_1",)
    assert env.state_space.shape == (4 + 6,)
    for _ in range(40):
        env.step({"home_1": 2})  # spin on the spot: the heading winds up past pi
    state = env.state()
    assert env.state_space.contains(state)
    robot = env.env.physics.robots[1]
    np.testing.assert_array_equal(state[:4], env.env.physics.ball)
    np.testing.assert_allclose(state[4:6], robot[:2])
    assert -np.pi <= state[6] < np.pi and np.isclose(np.cos(state[6]), np.cos(robot[2]))


def test_a_team_and_its_opponents_are_all_in_the_state():
    env = opponent_env("spirit_of_bolivia", rules=SHORT)
    env.reset(seed=0)
    assert len(env.state_robots) == 10 and env.state_space.contains(env.state())
