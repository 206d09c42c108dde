"""The Trackies' learned attackers: one compiled call for the team decides as each robot's own would."""

from __future__ import annotations

import numpy as np
import pytest
from robocup97_teams.trackies import SHOOT_TABLE, Trackies

from robocup97.vision.states import BALL_LOST_LEFT, BALL_LOST_RIGHT, BALL_UNSEEN


def _tie_tables(folder, max_hold):
    """Shooting and shoot-and-avoid tables of small integers: ties everywhere, for the generators."""
    from robocup97.learning.coordination import SHOOT_AVOID_SPACE, SHOOT_AVOID_STATES
    from robocup97.learning.qtable import QTable, make_meta, save_table

    rng = np.random.default_rng(7)
    settings = {"max_hold_steps": max_hold}
    for name, space, n in (
        (SHOOT_TABLE, "shooting", 360),
        ("trackies_avoid.npz", SHOOT_AVOID_SPACE, SHOOT_AVOID_STATES),
    ):
        values = rng.integers(0, 2, (n, 9)).astype(float)
        save_table(
            QTable(values, make_meta(space, values, gamma=0.8, steps=1, seed=0, settings=settings)),
            folder / name,
        )


def test_the_teams_one_call_decides_as_each_attacker_would_alone(tmp_path):
    # Trackies.act decides for its four attackers in one compiled call over the team's
    # records; attacker.act is the same decision for one robot. Two teams from one seed,
    # one played through the team, one robot by robot, must pick the same primitives and
    # draw the same ties from the same streams (tables full of ties, short holds, opponents
    # coming and going, the ball lost and found, kick-offs for some robots only): a row or
    # bit given to the wrong robot, or a tie drawn from the wrong stream, shows.
    from types import SimpleNamespace

    _tie_tables(tmp_path, max_hold=4)
    batched, alone = Trackies(data=tmp_path, search_after=0.3), Trackies(data=tmp_path, search_after=0.3)
    batched.reset(11)
    alone.reset(11)
    rng = np.random.default_rng(3)
    goalie_view = np.zeros(78, np.float32)
    kickoff = {"events": (SimpleNamespace(kind="kickoff"),)}
    picks = []
    for step in range(600):
        states = []
        for _ in range(4):
            ball = int(rng.choice([4, 5, 1, BALL_UNSEEN, BALL_LOST_LEFT, BALL_LOST_RIGHT]))
            goal = int(rng.integers(0, 30)) if step % 50 else 13
            opponent = int(rng.choice([9, 9, 4, 7]))
            states.append(np.array([ball * 30 + goal, ball, goal, opponent, int(rng.integers(0, 2))]))
        infos = [{}] + [kickoff if (step % 97 == 0 and k % 2) else {} for k in range(4)]
        got = batched.act((goalie_view, *states), infos)[1:]
        want = [a.act(s, i) for a, s, i in zip(alone.attackers, states, infos[1:])]
        assert got == want, step
        picks.append(got)
    assert len({p for step in picks for p in step}) > 5
    assert (batched._memory == alone._memory).all() and (batched._rows == alone._rows).all()
    assert [a.avoiding for a in batched.attackers] == [a.avoiding for a in alone.attackers]


def test_an_observation_outside_the_state_space_is_refused_as_the_controllers_word_it():
    team = Trackies()
    team.reset(0)
    goalie_view = np.zeros(78, np.float32)
    good = np.array([4 * 30 + 13, 4, 13, 9, 0])
    opponent = np.array([4 * 30 + 13, 4, 13, 99, 0])
    state = np.array([999, 4, 13, 9, 0])
    with pytest.raises(ValueError, match=r"opponent_sub 99 is outside \[0, 12\)"):
        team.act((goalie_view, good, opponent, good, good), [{}] * 5)
    with pytest.raises(ValueError, match=r"state_id 999 is outside \[0, 360\)"):
        team.act((goalie_view, good, good, state, good), [{}] * 5)
    with pytest.raises(ValueError, match="state-mode vector"):
        team.act((goalie_view, good, good, good, np.array([1, 2])), [{}] * 5)
