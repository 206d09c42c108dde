"""The Trackies: learned attackers when a table is shipped, a marked stand-in when not."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
from robocup97_teams.trackies import DATA, SHOOT_TABLE, StandInShooter, Trackies

from robocup97.match import Status, play_match
from robocup97.referee import MatchRules
from robocup97.teams import TeamLoadError, load_team
from robocup97.vision.states import BALL_LOST_LEFT, BALL_LOST_RIGHT, BALL_UNSEEN, GOAL_UNSEEN

SHORT = MatchRules(match_seconds=2.0)


def test_without_a_table_the_stand_in_plays_and_results_say_so(tmp_path):
    team = Trackies(data=tmp_path)
    assert not team.learned and team.marks == ("stand-in attackers",)
    result = play_match(team, "spirit_of_bolivia", seed=1, rules=SHORT)
    assert result.home_status is Status.OK and result.home_marks == ("stand-in attackers",)


@pytest.mark.skipif(not (DATA / SHOOT_TABLE).is_file(), reason="no trained table shipped yet")
def test_the_shipped_table_drives_the_attackers():
    team = Trackies()
    assert team.learned and team.avoids and team.marks == ()  # the paper's configuration
    result = play_match(team, "usc_dreamteam", seed=2, rules=SHORT)
    assert result.home_status is Status.OK and result.home_marks == ()
    # A learned controller holds its primitive while the state does not change.
    attacker = team.attackers[0]
    attacker.reset(None)
    row = np.array([4 * 30 + 13, 4, 13, 9, 0])
    first = attacker.act(row, {})
    assert all(attacker.act(row, {}) == first for _ in range(20))


def test_each_attacker_breaks_ties_with_its_own_stream_from_the_team_seed(tmp_path):
    from robocup97.learning.qtable import QTable, make_meta, save_table

    values = np.zeros((360, 9))  # nothing learnt: every row is all ties
    meta = make_meta("shooting", values, gamma=0.8, steps=0, seed=0, settings={"max_hold_steps": 2})
    save_table(QTable(values, meta), tmp_path / SHOOT_TABLE)

    def picks(seed):
        team = Trackies(data=tmp_path, avoid_table=None)
        team.reset(seed)
        row = np.array([4 * 30 + 13, 4, 13, 9, 0])
        return [[a.act(row, {}) for _ in range(40)] for a in team.attackers]

    first = picks(3)
    assert first == picks(3)  # same seed, same choices
    assert len({tuple(p) for p in first}) > 1  # robots differ: not all the lowest id
    assert len(set(first[0])) > 2


def test_a_corrupt_table_fails_at_load_time(tmp_path):
    (tmp_path / SHOOT_TABLE).write_bytes(b"not a table")
    with pytest.raises(TeamLoadError, match="not a readable"):
        load_team("trackies", data=tmp_path)


def test_stand_in_answers_every_state_with_a_primitive():
    shooter = StandInShooter()
    seen = set()
    for ball in range(12):
        for goal in range(30):
            for opponent in (0, 4, 5, BALL_UNSEEN):
                action = shooter.act(ball * 30 + goal, ball, goal, opponent)
                assert 0 <= action < 9
                seen.add(action)
    assert {8, 2, 6} <= seen  # pushes, and searches both ways
    assert shooter.act(BALL_UNSEEN * 30 + GOAL_UNSEEN, BALL_UNSEEN, GOAL_UNSEEN, BALL_UNSEEN) == 2


def _first_actions(team, states):
    """Each state's first primitive from a fresh attacker (the ball unseen: no search)."""
    attacker = team.attackers[0]
    out = []
    for s in states:
        attacker.reset(None)
        out.append(attacker.act(np.array([s, s // 30, s % 30, 9, 0]), {}))
    return out


def test_a_copied_table_folder_is_used(tmp_path):
    # The attackers play the table in the folder given, not the shipped one: the copy's
    # greedy primitive in every state with one best primitive, and the greedy primitive of
    # a changed table (values negated: the worst becomes the best) once it is changed.
    from robocup97.learning.policy import load_table
    from robocup97.learning.qtable import QTable, save_table

    if not (DATA / SHOOT_TABLE).is_file():
        pytest.skip("no trained table shipped yet")
    shutil.copy(DATA / SHOOT_TABLE, tmp_path / SHOOT_TABLE)
    values = load_table(tmp_path / SHOOT_TABLE).values
    unique = [s for s in range(360) if np.sum(values[s] == values[s].max()) == 1]
    unique = [s for s in unique if np.sum(-values[s] == (-values[s]).max()) == 1]
    assert len(unique) > 100
    team = Trackies(data=tmp_path, avoid_table=None, search_after=None)
    assert _first_actions(team, unique) == [int(np.argmax(values[s])) for s in unique]
    table = load_table(tmp_path / SHOOT_TABLE)
    save_table(QTable(-values, table.meta), tmp_path / SHOOT_TABLE)
    team = Trackies(data=tmp_path, avoid_table=None, search_after=None)
    assert _first_actions(team, unique) == [int(np.argmin(values[s])) for s in unique]


def test_the_search_turns_towards_the_lost_side_after_the_set_time_blind(tmp_path):
    # search_after = 0.45 s at 30 frames a second is 13.5 frames, rounded to 14 (truncated it
    # would be 13). A table whose best primitive is STOP in every state shows who decides: the
    # table while at most 14 frames have gone by blind before the current one (blind frames 1
    # to 15), the search once more than 14 have (0.45 s), from the 16th blind frame on,
    # spinning towards the side the ball was lost to (PWS ids 3 * (left + 1) + (right + 1):
    # 2 spins left, 6 right). Catches a search time truncated or in the wrong unit, a >= for a
    # > (one frame early), a turn the wrong way, a count that goes on after the ball was seen.
    from robocup97.learning.qtable import QTable, make_meta, save_table

    stop, spin_left, spin_right = 4, 2, 6
    values = np.zeros((360, 9))
    values[:, stop] = 1.0
    save_table(
        QTable(values, make_meta("shooting", values, gamma=0.8, steps=1, seed=0)), tmp_path / SHOOT_TABLE
    )
    team = Trackies(data=tmp_path, avoid_table=None, search_after=0.45)
    team.reset(0)
    attacker = team.attackers[0]

    def run(ball, frames):
        return [attacker.act(np.array([ball * 30 + 13, ball, 13, 9, 0]), {}) for _ in range(frames)]

    assert run(4, 3) == [stop] * 3  # the ball in view, centred
    assert run(BALL_LOST_RIGHT, 20) == [stop] * 15 + [spin_right] * 5
    assert run(4, 1) == [stop]  # seen again: back to the table
    assert run(BALL_LOST_LEFT, 10) + run(4, 1) == [stop] * 11  # blind a while, then seen ...
    assert run(BALL_LOST_LEFT, 20) == [stop] * 15 + [spin_left] * 5  # ... the count starts afresh
    # A kick-off re-places the robots: an attacker that was searching starts counting afresh.
    from types import SimpleNamespace

    kickoff = {"events": [SimpleNamespace(kind="kickoff")]}
    assert attacker.act(np.array([BALL_LOST_LEFT * 30 + 13, BALL_LOST_LEFT, 13, 9, 0]), kickoff) == stop
    assert run(BALL_LOST_LEFT, 16) == [stop] * 14 + [spin_left] * 2


def test_a_shoot_and_avoid_table_takes_over_when_an_opponent_is_in_view(tmp_path):
    from robocup97.learning.coordination import SHOOT_AVOID_SPACE, SHOOT_AVOID_STATES
    from robocup97.learning.qtable import QTable, make_meta, save_table

    rng = np.random.default_rng(0)
    shoot = rng.uniform(0, 1, (360, 9))
    avoid = rng.uniform(0, 1, (SHOOT_AVOID_STATES, 9))
    save_table(
        QTable(shoot, make_meta("shooting", shoot, gamma=0.8, steps=1, seed=0)), tmp_path / SHOOT_TABLE
    )
    save_table(
        QTable(avoid, make_meta(SHOOT_AVOID_SPACE, avoid, gamma=0.8, steps=1, seed=0)),
        tmp_path / "trackies_avoid.npz",
    )
    team = Trackies(data=tmp_path)
    attacker = team.attackers[0]
    assert attacker.avoid is not None
    attacker.reset(None)
    alone = np.array([4 * 30 + 13, 4, 13, 9, 0])  # ball centre medium, no opponent in view
    crowded = np.array([4 * 30 + 13, 4, 13, 4, 0])  # the same with an opponent centred
    assert attacker.act(alone, {}) == int(np.argmax(shoot[4 * 30 + 13]))
    assert not attacker.avoiding
    attacker.act(crowded, {})
    assert attacker.avoiding
    result = play_match(team, "usc_dreamteam", seed=4, rules=SHORT)
    assert result.home_status is Status.OK, result.error


def test_shooting_only_can_be_chosen_and_is_marked():
    team = load_team("trackies", avoid_table=None)
    assert team.learned and not team.avoids and team.marks == ("shooting only",)
    result = play_match(team, "usc_dreamteam", seed=5, rules=SHORT)
    assert result.home_status is Status.OK and result.home_marks == ("shooting only",), result.error
    with pytest.raises(TeamLoadError, match=r"no shoot-and-avoid table 'missing\.npz'"):
        load_team("trackies", avoid_table="missing.npz")


def test_an_attacker_that_has_not_seen_the_ball_for_a_while_turns_to_look_for_it():
    from robocup97.kit.actions import pws_primitive
    from robocup97.vision.states import BALL_LOST_RIGHT

    team = Trackies(search_after=0.5, avoid_table=None)  # 15 frames
    attacker = team.attackers[0]
    team.reset(1)
    lost_right = np.array([BALL_LOST_RIGHT * 30 + 13, BALL_LOST_RIGHT, 13, 9, 0])
    actions = [attacker.act(lost_right, {}) for _ in range(40)]
    assert actions[16:] == [pws_primitive(0.0, -1.0)] * 24  # spins towards where it went
    unseen = np.array([BALL_UNSEEN * 30 + 13, BALL_UNSEEN, 13, 9, 0])
    assert [attacker.act(unseen, {}) for _ in range(5)] == [pws_primitive(0.0, 1.0)] * 5
    # Seen again: the table decides, as a robot that never searched would.
    seen = np.array([4 * 30 + 13, 4, 13, 9, 0])
    fresh = Trackies(avoid_table=None)
    fresh.reset(1)
    assert attacker.act(seen, {}) == fresh.attackers[0].act(seen, {})
    assert attacker.unseen_frames == 0


@pytest.mark.parametrize("bad", [0, -1.0, "2", 100.0])
def test_search_after_is_checked(bad):
    with pytest.raises(ValueError, match="search_after"):
        Trackies(search_after=bad)


def test_a_ball_lost_at_the_plate_is_pushed_on_blind_not_searched_for(tmp_path):
    from robocup97.learning.qtable import QTable, make_meta, save_table
    from robocup97.world.drive import PWS_FORWARD

    values = np.zeros((360, 9))
    values[:, PWS_FORWARD] = 1.0  # a table that pushes straight on in every state
    meta = make_meta("shooting", values, gamma=0.8, steps=0, seed=0, settings={"max_hold_steps": 1000})
    save_table(QTable(values, meta), tmp_path / SHOOT_TABLE)
    team = Trackies(data=tmp_path, avoid_table=None, search_after=0.5)
    team.reset(1)
    attacker = team.attackers[0]
    at_plate = np.array([5 * 30 + 13, 5, 13, 9, 0])  # centre, large: at the plate
    unseen = np.array([BALL_UNSEEN * 30 + 13, BALL_UNSEEN, 13, 9, 0])
    attacker.act(at_plate, {})
    assert [attacker.act(unseen, {}) for _ in range(60)] == [PWS_FORWARD] * 60  # a blind dribble
    further = np.array([4 * 30 + 13, 4, 13, 9, 0])  # centre, medium: not at the plate
    attacker.act(further, {})
    assert PWS_FORWARD not in [attacker.act(unseen, {}) for _ in range(40)][16:]  # a lost ball
