from __future__ import annotations

import datetime as dt

import pytest

from robocup97.tournament import schedule
from robocup97.tournament.schedule import ScheduleError

GOOD = """
[tournament]
name = "t"
[settings]
match_seconds = 30.0
[[fixture]]
date = 1997-08-25
home = "a"
away = "b"
"""


def parse(text, known=("a", "b", "c")):
    return schedule.parse(
        text, source="test.toml", team_check=lambda r: None if r in known else f"known: {known}"
    )


def test_shipped_schedules_validate_with_the_real_team_registry():
    pytest.importorskip("robocup97.teams")
    names = schedule.shipped()
    assert {"robocup97", "round_robin"} <= set(names)
    for name in names:
        s = schedule.load(name)
        assert s.fixtures and s.settings.match_seconds > 0


def test_robocup97_is_table_1_trackies_first():
    s = schedule.load("robocup97", team_check=lambda r: None)
    assert s.settings.match_seconds == 600.0 and s.settings.match_steps == 18_000
    got = [(f.date, f.stage, f.away, f.played_1997.score, f.played_1997.result) for f in s.fixtures]
    assert got == [
        (dt.date(1997, 8, 25), "preliminary", "rmit_raiders", "1-0", "W"),
        (dt.date(1997, 8, 26), "preliminary", "usc_dreamteam", "2-2", "D"),
        (dt.date(1997, 8, 27), "exhibition", "uttori_united", "1-0", "W"),
        (dt.date(1997, 8, 28), "final", "usc_dreamteam", "0-0", "D"),
        (dt.date(1997, 8, 28), "exhibition", "spirit_of_bolivia", "0-1", "L"),
    ]
    assert all(f.home == "trackies" for f in s.fixtures)
    # 4 goals for (2 of them USC own goals), 3 against
    assert sum(f.played_1997.home_goals for f in s.fixtures) == 4
    assert sum(f.played_1997.away_goals for f in s.fixtures) == 2 + 0 + 0 + 1
    assert [f.played_1997.home_own_goals for f in s.fixtures] == [0, 2, 0, 0, 0]


def test_round_robin_pairs_every_team_once():
    s = schedule.load("round_robin", team_check=lambda r: None)
    pairs = {frozenset((f.home, f.away)) for f in s.fixtures}
    assert len(s.fixtures) == len(pairs) == 10
    assert [f.index for f in s.fixtures] == list(range(10))


def test_a_good_schedule_and_string_dates():
    s = parse(GOOD)
    assert s.fixtures[0].date == dt.date(1997, 8, 25) and s.settings.match_steps == 900
    s2 = parse(GOOD.replace("1997-08-25", '"1997-08-26"'))
    assert s2.fixtures[0].date == dt.date(1997, 8, 26)


@pytest.mark.parametrize(
    ("text", "key", "expected"),
    [
        (GOOD.replace("home =", "hmoe ="), "fixture[0].hmoe", "unknown key"),
        (GOOD.replace("match_seconds", "match_secs"), "settings.match_secs", "unknown key"),
        (GOOD.replace('"b"', '"zz"'), "fixture[0].away", "unknown team 'zz'"),
        (GOOD.replace("1997-08-25", '"25 August"'), "fixture[0].date", "YYYY-MM-DD"),
        (GOOD.replace("1997-08-25", "1997-08-25T10:00:00"), "fixture[0].date", "date-time"),
        (GOOD.replace("30.0", "-5.0"), "settings.match_seconds", "expected seconds of play"),
        (GOOD.replace("30.0", '"ten minutes"'), "settings.match_seconds", "number of seconds"),
        (GOOD.replace("match_seconds = 30.0", "halves = 0"), "settings.halves", ">= 1"),
        (GOOD.replace("match_seconds = 30.0", 'vision = "laser"'), "settings.vision", "geometric"),
        (GOOD.replace("match_seconds = 30.0", 'noise = "loud"'), "settings.noise", "robocup97"),
        (GOOD.replace("match_seconds = 30.0", 'stuck_spots = "corner"'), "settings.stuck_spots", "'quarter'"),
        (GOOD + "[fixture.played_1997]\nhome_goals = 1\naway_goals = -1\n", "played_1997.away_goals", ">= 0"),
        (
            GOOD + "[fixture.played_1997]\nhome_goals = 1\naway_goals = 0\nhome_own_goals = 2\n",
            "played_1997.home_own_goals",
            "cannot exceed",
        ),
        ('[tournament]\nname = "t"\n', "fixture", "at least one"),
        ("[tournament\n", "TOML", "not valid TOML"),
        (GOOD.replace('name = "t"', ""), "tournament.name", "missing"),
        ('[tournament]\nname="t"\n[round_robin]\nteams = ["a"]\n', "round_robin.teams", "at least two"),
        (GOOD.replace('"b"', '"a"'), "fixture[0].away", "the same team as home ('a')"),
        (
            '[tournament]\nname="t"\n[round_robin]\nteams = ["a", "b"]\nlegs = 3\n',
            "round_robin.legs",
            "expected 1",
        ),
    ],
)
def test_errors_name_the_file_the_key_and_the_expected_form(text, key, expected):
    with pytest.raises(ScheduleError) as info:
        parse(text)
    msg = str(info.value)
    assert msg.startswith("test.toml: ") and key in msg and expected in msg, msg


def test_load_by_path_and_unknown_names(tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text(GOOD)
    assert schedule.load(path, team_check=lambda r: None).source == str(path)
    with pytest.raises(ScheduleError, match="shipped"):
        schedule.load("no_such_schedule", team_check=lambda r: None)
    with pytest.raises(ScheduleError, match="no such schedule file"):
        schedule.load(tmp_path / "missing.toml", team_check=lambda r: None)


def test_round_robin_two_legs_swaps_home_and_away():
    s = parse('[tournament]\nname="t"\n[round_robin]\nteams = ["a", "b", "c"]\nlegs = 2\n')
    assert [(f.home, f.away) for f in s.fixtures] == [
        ("a", "b"),
        ("a", "c"),
        ("b", "c"),
        ("b", "a"),
        ("c", "a"),
        ("c", "b"),
    ]


def test_the_stuck_ball_spots_reach_the_referees_rules():
    assert parse(GOOD).settings.rules().stuck_spots == "halfway"
    s = parse(GOOD.replace("match_seconds = 30.0", 'stuck_spots = "quarter"'))
    rules = s.settings.rules()
    assert (rules.stuck_spots, rules.match_seconds, rules.halves) == ("quarter", 600.0, 2)


def test_settings_override_is_validated():
    s = parse(GOOD)
    assert s.with_settings(match_seconds=5.0, noise=None).settings.match_seconds == 5.0
    with pytest.raises(ScheduleError, match="match_seconds"):
        s.with_settings(match_seconds=0.0)


def test_relative_team_files_are_found_beside_the_schedule(tmp_path, monkeypatch):
    (tmp_path / "league").mkdir()
    (tmp_path / "league" / "mine.py").write_text("# a user's team file\n")
    path = tmp_path / "league" / "league.toml"
    path.write_text(GOOD.replace('"a"', '"mine.py:MyTeam"'))
    monkeypatch.chdir(tmp_path)  # not the schedule's folder
    seen = []
    s = schedule.load(path, team_check=lambda r: seen.append(r))
    assert s.fixtures[0].home == f"{(tmp_path / 'league' / 'mine.py').resolve()}:MyTeam"
    assert s.fixtures[0].away == "b" and seen == [s.fixtures[0].home, "b"]
    assert (s.fixtures[0].home_spec, s.fixtures[0].away_spec) == ("mine.py:MyTeam", "b")  # as written
    assert s.specs() == ("mine.py:MyTeam", "b") and s.teams() == (s.fixtures[0].home, "b")
    for same in ('"mine.py:MyTeam"', '"./mine.py:MyTeam"'):  # one file, spelt twice
        path.write_text(GOOD.replace('"a"', '"mine.py:MyTeam"').replace('"b"', same))
        with pytest.raises(ScheduleError, match=r"fixture\[0\]\.away: the same team as home"):
            schedule.load(path, team_check=lambda r: None)
    path.write_text('[tournament]\nname="t"\n[round_robin]\nteams = ["mine.py:MyTeam", "./mine.py:MyTeam"]\n')
    with pytest.raises(ScheduleError, match=r"round_robin\.teams: two entries name the same team file"):
        schedule.load(path, team_check=lambda r: None)


def test_a_fixture_of_a_team_against_itself_cannot_be_built():
    with pytest.raises(ValueError, match="home and away are the same team 'a'"):
        schedule.Fixture(0, "a", "a")


def test_a_binary_schedule_file_is_named(tmp_path):
    path = tmp_path / "league.toml"
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(range(256)))
    with pytest.raises(ScheduleError) as caught:
        schedule.load(path)
    assert str(caught.value) == f"{path}: file: not a text file (UTF-8 TOML expected; byte 0 is 0x89)"
