"""trackies_plus: registered, playing, and every attacker action the learned model's own choice."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from robocup97_teams.trackies_plus import MODEL, TrackiesPlus

from robocup97 import parallel_env
from robocup97.learning.plus import PlusModel, load_plus
from robocup97.learning.plus.senses import fresh_memory
from robocup97.match import Status, play_match
from robocup97.referee import MatchRules
from robocup97.teams import load_team


def _always(primitive: int) -> PlusModel:
    """A model whose every state prefers ``primitive``."""
    shipped = load_plus(MODEL)
    values = np.zeros_like(shipped.values)
    values[:, primitive] = 1.0
    return PlusModel(values, shipped.meta)


def test_it_is_registered_with_blobs_eyes_and_the_shipped_model():
    team = load_team("trackies_plus")
    assert isinstance(team, TrackiesPlus)
    assert team.lineup().observations == ("blobs",) * 5
    assert np.array_equal(team.model.values, load_plus(MODEL).values)
    with pytest.raises(TypeError, match="PlusModel"):
        TrackiesPlus(model="teams/data/trackies_plus.npz")


@pytest.mark.parametrize("primitive", [2, 6])
def test_every_attacker_action_is_the_models_choice_with_no_reflex(primitive):
    # Whatever the attackers see (ball in view or not, for 60 frames), a model that
    # prefers one primitive everywhere is all they drive: nothing overrides it.
    team = TrackiesPlus(model=_always(primitive))
    env = parallel_env(home=team.lineup(), noise="robocup97")
    obs, infos = env.reset(seed=4)
    team.reset(4)
    home = [f"home_{k}" for k in range(5)]
    seen = set()
    for _ in range(60):
        actions = team.act([obs[a] for a in home], [infos[a] for a in home])
        seen.update(int(x) for x in actions[1:])
        step = {agent: 4 for agent in env.agents} | dict(zip(home, actions, strict=True))
        obs, _, _, _, infos = env.step(step)
    env.close()
    assert seen == {primitive}


def _actions(team: TrackiesPlus, seed: int, frames: int = 40) -> list[list[int]]:
    env = parallel_env(home=team.lineup(), noise="clean")
    obs, infos = env.reset(seed=1)
    team.reset(seed)
    home = [f"home_{k}" for k in range(5)]
    played = []
    for _ in range(frames):
        actions = team.act([obs[a] for a in home], [infos[a] for a in home])
        played.append([int(x) for x in actions[1:]])
        obs, _, _, _, infos = env.step(
            {agent: 4 for agent in env.agents} | dict(zip(home, actions, strict=True))
        )
    env.close()
    return played


def test_sampled_decisions_come_from_the_teams_own_seeded_generator():
    shipped = load_plus(MODEL)
    uniform = PlusModel(np.full_like(shipped.values, 1.0 / 9.0), shipped.meta)
    # Every primitive equally likely: what is drawn is the team seed's doing, and only its.
    first, again = (
        _actions(TrackiesPlus(uniform, sample=True), 7),
        _actions(TrackiesPlus(uniform, sample=True), 7),
    )
    assert first == again
    assert _actions(TrackiesPlus(uniform, sample=True), 8) != first
    assert len({a for frame in first for a in frame}) > 3


def test_a_kickoff_makes_each_attacker_forget_what_it_saw():
    team = TrackiesPlus()
    attacker = team.attackers[0]
    attacker.memory[:] = 7
    blank = np.zeros(78, dtype=np.float32)
    attacker.act(blank, {"events": [SimpleNamespace(kind="kickoff")]})
    # A blank frame after a fresh start leaves the memory fresh (nothing seen, ever).
    assert np.array_equal(attacker.memory, fresh_memory())


def test_it_plays_a_match():
    result = play_match("trackies_plus", "lone_keeper", seed=3, rules=MatchRules(match_seconds=4.0))
    assert result.home_status is Status.OK and result.away_status is Status.OK
