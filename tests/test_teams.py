"""The Team protocol's loader: every route, and clear load-time errors for broken teams."""

from __future__ import annotations

import dataclasses
import textwrap

import pytest

from robocup97.field import ATTACKER, GOALIE, VisionLink
from robocup97.lineup import Lineup
from robocup97.teams import (
    ONBOARD_MARK,
    Team,
    TeamLoadError,
    available_teams,
    check_team,
    lineup_marks,
    load_team,
)

GOOD = """
from robocup97.field import ATTACKER, GOALIE
from robocup97.field import ATTACKER, GOALIE
from robocup97.lineup import Lineup
from robocup97.teams import Team


class Spinners(Team):
    name = "Spinners"

    def __init__(self, direction: int = 2) -> None:
        self.direction = direction

    def lineup(self):
        return Lineup(self.name, (GOALIE,) + (ATTACKER,) * 4, ("truth",) * 5)

    def act(self, observations, infos):
        return [self.direction] * 5


def make():
    return Spinners(6)


INSTANCE = Spinners()
"""


def _write(tmp_path, name: str, text: str):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def test_a_file_reference_loads_a_class_a_factory_and_an_instance(tmp_path):
    path = _write(tmp_path, "spin.py", GOOD)
    team = load_team(f"{path}:Spinners")
    assert isinstance(team, Team) and team.name == "Spinners" and team.direction == 2
    assert load_team(f"{path}:make").direction == 6
    assert load_team(f"{path}:INSTANCE").direction == 2
    assert load_team(f"{path}:Spinners", direction=8).direction == 8


def test_a_file_and_its_module_name_load_one_module(tmp_path):
    # One file, one module (and one numba cache, whose kernels name their module): the path
    # route takes the name that already leads to the file.
    path = _write(tmp_path, "one_route.py", GOOD)
    by_path = load_team(f"{path}:Spinners")
    assert type(by_path).__module__ == "one_route"
    assert type(load_team("one_route:Spinners")) is type(by_path)
    import robocup97_teams.usc_dreamteam as usc

    assert type(load_team(f"{usc.__file__}:UscDreamteam")) is usc.UscDreamteam


def test_two_user_files_of_one_name_do_not_collide(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    a = _write(tmp_path / "a", "team.py", GOOD)
    b = _write(tmp_path / "b", "team.py", GOOD.replace('name = "Spinners"', 'name = "Other"'))
    assert load_team(f"{a}:Spinners").name == "Spinners"
    assert load_team(f"{b}:Spinners").name == "Other"


def test_a_module_reference_loads(tmp_path, monkeypatch):
    _write(tmp_path, "user_spinners_mod.py", GOOD)
    monkeypatch.syspath_prepend(str(tmp_path))
    assert load_team("user_spinners_mod:Spinners").name == "Spinners"


def test_a_team_object_is_checked_and_returned():
    team = load_team("spirit_of_bolivia")
    assert load_team(team) is team


def test_a_duck_typed_team_keeps_the_protocol():
    from robocup97.field import ATTACKER, GOALIE

    class Duck:
        name = "Ducks"

        def lineup(self):
            return Lineup(self.name, (GOALIE,) + (ATTACKER,) * 4, ("truth",) * 5)

        def reset(self, seed):
            pass

        def act(self, observations, infos):
            return [4] * 5

        def close(self):
            pass

    duck = Duck()
    assert check_team(duck) is duck


@pytest.mark.parametrize(
    ("text", "attr", "message"),
    [
        ("class Broken(:\n    pass\n", "Broken", r"syntax error in .*broken\.py line 1"),
        ("raise ImportError('no numpy for you')\n", "X", "no numpy for you"),
        (GOOD, "Missing", "has no attribute 'Missing'; teams defined there: INSTANCE, Spinners"),
        ("X = 1\n", "Y", "it defines no Team"),
        (
            GOOD.replace("def act(self, observations, infos):", "def act(self):"),
            "Spinners",
            r"act has signature \(\); expected act\(self, observations, infos\)",
        ),
        (
            GOOD.replace("def act(", "def not_act(").replace("INSTANCE = Spinners()", ""),
            "Spinners",
            "does not implement act",
        ),
        (GOOD.replace("def act(", "def not_act("), "Spinners", "Can't instantiate abstract class Spinners"),
        (GOOD.replace("return Lineup(", "return (").replace("), (", ", (", 1), "Spinners", "must return"),
        (GOOD.replace('("truth",)', '("x-ray",)'), "Spinners", "observation mode 'x-ray'"),
        (GOOD.replace('name = "Spinners"', "name = ''"), "Spinners", "name must be a non-empty string"),
        (GOOD, "Spinners.nope", "has no attribute 'Spinners.nope'"),
    ],
)
def test_a_broken_team_file_fails_at_load_time_naming_it(tmp_path, text, attr, message):
    path = _write(tmp_path, "broken.py", text)
    ref = f"{path}:{attr}"
    with pytest.raises(TeamLoadError, match=message) as info:
        load_team(ref)
    assert info.value.reference == ref
    assert str(path) in str(info.value)


def test_bad_constructor_parameters_are_a_load_error():
    with pytest.raises(TeamLoadError, match="unexpected keyword"):
        load_team("rmit_raiders", warp_drive=True)
    with pytest.raises(TeamLoadError, match="think_every"):
        load_team("usc_dreamteam", think_every=0)
    with pytest.raises(TeamLoadError, match=r"'rmit_raiders'.*speed must be a number in \[0.05, 1.0\]"):
        load_team("rmit_raiders", speed=2)
    assert load_team("rmit_raiders", speed=0.5, confusion=0.0).speed == 0.5


@pytest.mark.parametrize(
    ("ref", "message"),
    [
        ("", "empty"),
        (
            "no_such_team",
            "known short names: lone_keeper, rmit_raiders, spirit_of_bolivia, trackies, trackies_plus, usc",
        ),
        ("no_such_package.module:Team", "no module named 'no_such_package.module'"),
        ("robocup97.field:NoTeam", "module 'robocup97.field' has no attribute 'NoTeam'"),
        ("robocup97.field:", "nothing after ':'"),
        ("missing/dir/team.py:Team", "no such file"),
        ("teams/trackies.py", "needs the attribute"),
        ("robocup97.field:ATTACKER", "has no method lineup"),
    ],
)
def test_bad_references_name_what_was_asked_and_what_exists(ref, message):
    with pytest.raises(TeamLoadError, match=message):
        load_team(ref)


def test_available_teams_lists_the_shipped_ones_first():
    assert available_teams()[:7] == (
        "lone_keeper",
        "rmit_raiders",
        "spirit_of_bolivia",
        "trackies",
        "trackies_plus",
        "usc_dreamteam",
        "uttori_united",
    )


def test_a_syntax_error_is_reported_with_the_line_as_written(tmp_path):
    path = _write(tmp_path, "typo.py", GOOD.replace("class Spinners(Team):", "class Spinners(Team:"))
    with pytest.raises(TeamLoadError) as info:
        load_team(f"{path}:Spinners")
    message = str(info.value)
    assert "unknown" not in message and "no such team" not in message
    assert f"syntax error in {path} line " in message and message.endswith(": class Spinners(Team:")


def test_a_team_file_imports_a_helper_module_beside_it(tmp_path):
    folder = tmp_path / "my_team_folder"
    folder.mkdir()
    (folder / "my_helpers_23.py").write_text("DIRECTION = 6\n")
    text = "from my_helpers_23 import DIRECTION\n" + GOOD.replace(
        "direction: int = 2", "direction: int = DIRECTION"
    )
    path = _write(folder, "team.py", text)
    assert load_team(f"{path}:Spinners").direction == 6


def test_a_team_without_a_name_is_refused():
    class Nameless(Team):
        def lineup(self):
            return Lineup("x", (GOALIE,) + (ATTACKER,) * 4, ("truth",) * 5)

        def act(self, observations, infos):
            return [4] * 5

    with pytest.raises(TeamLoadError, match=r"Nameless\.name must be a non-empty string, got None"):
        load_team(Nameless())


def test_a_policy_function_makes_a_team():
    from robocup97.field import ATTACKER, GOALIE
    from robocup97.match import Status, play_match
    from robocup97.referee import MatchRules
    from robocup97.teams import PolicyTeam

    seeds = []
    team = PolicyTeam(
        Lineup("Functions", (GOALIE,) + (ATTACKER,) * 4, ("state",) * 5),
        lambda observations, infos: [8] * len(observations),
        reset=seeds.append,
    )
    assert check_team(team).name == "Functions"
    result = play_match(team, "spirit_of_bolivia", seed=1, rules=MatchRules(match_seconds=1.0))
    assert result.home_status is Status.OK and result.home == "Functions" and len(seeds) == 1
    with pytest.raises(ValueError, match="policy must be callable"):
        PolicyTeam(team.lineup(), policy=None)


def test_a_schedule_naming_a_team_file_with_a_syntax_error_says_so_as_written(tmp_path):
    from robocup97.tournament import schedule
    from robocup97.tournament.schedule import ScheduleError

    _write(tmp_path, "typo.py", GOOD.replace("class Spinners(Team):", "class Spinners(Team:"))
    text = '[tournament]\nname = "t"\n[[fixture]]\nhome = "typo.py:Spinners"\naway = "trackies"\n'
    with pytest.raises(ScheduleError) as info:
        schedule.parse(text, source=str(tmp_path / "t.toml"), base_dir=tmp_path)
    message = str(info.value)
    assert "team 'typo.py:Spinners'" in message and "unknown team" not in message
    assert "syntax error in" in message and message.endswith("class Spinners(Team:")


def test_a_line_up_with_a_camera_on_board_is_marked_and_one_over_the_link_is_not():
    remote = (GOALIE,) + (ATTACKER,) * 4
    assert GOALIE.vision is VisionLink.REMOTE and ATTACKER.vision is VisionLink.REMOTE
    assert lineup_marks(Lineup("r", remote, ("blobs",) * 5)) == ()
    one = (*remote[:4], dataclasses.replace(ATTACKER, vision=VisionLink.ONBOARD))
    assert lineup_marks(Lineup("o", one, ("blobs",) * 5)) == (ONBOARD_MARK,) == ("onboard",)


@pytest.mark.parametrize(
    "name", ["trackies", "usc_dreamteam", "rmit_raiders", "uttori_united", "spirit_of_bolivia"]
)
def test_the_1997_teams_on_board_are_marked(name):
    # docs/teams.md's team table, after the paper: USC, RMIT and Bolivia carry their cameras
    # on board; the Trackies and UTTORI send theirs over the radio link.
    on_board = name in ("usc_dreamteam", "rmit_raiders", "spirit_of_bolivia")
    assert lineup_marks(load_team(name).lineup()) == (("onboard",) if on_board else ())


UNBUILT = """
from robocup97.field import ATTACKER, GOALIE
from robocup97.lineup import Lineup
from robocup97.teams import Team

BUILT = []


class Declared(Team):
    name = "Declared"

    def __init__(self) -> None:
        BUILT.append(self)  # building it would compile its kernels

    def lineup(self):
        return Lineup(self.name, (GOALIE,) + (ATTACKER,) * 4, ("blobs",) + ("state",) * 4)

    def act(self, observations, infos):
        return [0] * 5


class Chosen(Declared):
    name = "Chosen"

    def __init__(self, mode: str = "truth") -> None:
        super().__init__()
        self.mode = mode

    def lineup(self):
        return Lineup(self.name, (GOALIE,) + (ATTACKER,) * 4, (self.mode,) * 5)


def make():
    return Declared()
"""


def test_an_unbuilt_line_up_is_read_without_running_the_constructor(tmp_path):
    from robocup97.teams import unbuilt_lineup

    path = _write(tmp_path, "unbuilt.py", UNBUILT)
    lineup = unbuilt_lineup(f"{path}:Declared")
    assert lineup.name == "Declared" and lineup.observations == ("blobs",) + ("state",) * 4
    # A line-up that reads what the constructor sets, and a factory, cannot be read unbuilt.
    assert unbuilt_lineup(f"{path}:Chosen") is None
    assert unbuilt_lineup(f"{path}:make") is None
    import unbuilt

    assert unbuilt.BUILT == []
    with pytest.raises(TeamLoadError, match="no attribute 'Missing'"):
        unbuilt_lineup(f"{path}:Missing")
    assert unbuilt_lineup("trackies") == load_team("trackies").lineup()
