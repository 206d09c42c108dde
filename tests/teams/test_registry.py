"""Every shipped team: registered, loadable by every route, and able to play every other.

The tests iterate over the shipped teams' entry points, so a newly registered team is
covered automatically.
"""

from __future__ import annotations

import importlib
import itertools
import tomllib
from pathlib import Path

import pytest
import robocup97_teams

import robocup97.teams
from robocup97.field import Drive, Role
from robocup97.match import Status, play_match
from robocup97.referee import MatchRules
from robocup97.teams import Team, load_team, shipped_teams, uses_truth

SHORT = MatchRules(match_seconds=4.0)
SHIPPED = shipped_teams()
NAMES = tuple(SHIPPED)


def test_the_1997_field_and_the_training_opponent_are_registered():
    assert set(NAMES) == {
        "trackies", "usc_dreamteam", "rmit_raiders", "uttori_united", "spirit_of_bolivia", "lone_keeper",
        "trackies_plus",
    }  # fmt: skip


def test_the_shipped_teams_are_found_through_entry_points_as_a_users_are():
    pyproject = tomllib.loads((Path(robocup97_teams.__file__).parent.parent / "pyproject.toml").read_text())
    assert pyproject["project"]["entry-points"]["robocup97.teams"] == SHIPPED
    assert not (Path(robocup97.teams.__file__).read_text().count("robocup97_teams"))  # the core names none


def test_every_team_module_on_disk_is_registered():
    folder = Path(robocup97_teams.__file__).parent
    modules = {p.stem for p in folder.glob("*.py") if not p.stem.startswith("_")}
    assert modules == {ref.split(":")[0].rsplit(".", 1)[1] for ref in SHIPPED.values()}


@pytest.fixture
def entry_points(tmp_path, monkeypatch):
    """A real distribution on sys.path that registers every shipped team under 'ep_<name>'."""
    dist = tmp_path / "user_teams-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: user-teams\nVersion: 1.0\n")
    lines = ["[robocup97.teams]"] + [f"ep_{name} = {ref}" for name, ref in SHIPPED.items()]
    (dist / "entry_points.txt").write_text("\n".join(lines) + "\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    importlib.invalidate_caches()
    return {f"ep_{name}": name for name in SHIPPED}


@pytest.mark.parametrize("name", NAMES)
def test_loads_by_every_route(name, entry_points):
    module, attr = SHIPPED[name].split(":")
    path = Path(importlib.import_module(module).__file__)
    routes = [name, SHIPPED[name], f"{path}:{attr}", f"ep_{name}"]
    teams = [load_team(ref) for ref in routes]
    assert all(isinstance(t, Team) for t in teams)
    assert len({t.name for t in teams}) == 1
    assert len({id(t) for t in teams}) == len(routes)  # each load is a fresh team


@pytest.mark.parametrize("name", NAMES)
def test_line_up_matches_what_is_known(name):
    team = load_team(name)
    lineup = team.lineup()
    assert lineup.name == team.name
    assert not uses_truth(lineup), f"{name}: shipped teams see through their own cameras"
    assert set(lineup.observations) <= {"state", "blobs"}
    assert sum(spec.role is Role.GOALIE for spec in lineup.robots) == 1
    drives = {spec.drive for spec in lineup.robots}
    if name in ("rmit_raiders", "uttori_united"):
        assert drives == {Drive.HOLONOMIC}
    else:
        assert drives == {Drive.PWS}
    assert (team.__doc__ or "") and (importlib.import_module(SHIPPED[name].split(":")[0]).__doc__ or "")


@pytest.mark.parametrize(("home", "away"), list(itertools.combinations(NAMES, 2)))
def test_plays_every_other_team(home, away):
    for h, a in ((home, away), (away, home)):
        result = play_match(h, a, seed=7, rules=SHORT, noise="robocup97")
        assert result.home_status is Status.OK and result.away_status is Status.OK, result.error
        assert result.steps == SHORT.match_steps
        for name, robots in ((h, result.robots[:5]), (a, result.robots[5:])):
            if name != "lone_keeper":  # its robots stand still by design (tests/teams/test_lone_keeper.py)
                assert sum(r["distance"] for r in robots) > 0.5


@pytest.mark.parametrize("name", NAMES)
def test_same_seed_same_match(name):
    opponent = "spirit_of_bolivia" if name != "spirit_of_bolivia" else "rmit_raiders"
    rules = MatchRules(match_seconds=2.0)
    a = play_match(name, opponent, seed=5, rules=rules, record=True)
    b = play_match(name, opponent, seed=5, rules=rules, record=True)
    assert a.log.hashes == b.log.hashes
    assert (a.log.pws_actions == b.log.pws_actions).all()


# The scripted 1997 teams (BrainTeam) take think_every; the Trackies (plus too) and the Lone Keeper do not.
@pytest.mark.parametrize("name", [n for n in NAMES if n not in ("trackies", "trackies_plus", "lone_keeper")])
def test_think_every_holds_each_decision(name):
    rules = MatchRules(match_seconds=2.0)
    result = play_match(load_team(name, think_every=3), "spirit_of_bolivia", seed=2, rules=rules, record=True)
    assert result.home_status is Status.OK
    log = result.log
    home = [j for j, agent in enumerate(log.pws_agents) if agent.startswith("home")]
    if home:
        held = log.pws_actions[:, home]
    else:
        held = log.holonomic_actions[
            :, [j for j, a in enumerate(log.holonomic_agents) if a.startswith("home")]
        ]
    # Between decisions (frames 1 and 2 of every 3) the actions repeat the decision's.
    assert (held[1::3] == held[0::3][: len(held[1::3])]).all()
    assert (held[2::3] == held[0::3][: len(held[2::3])]).all()
