"""The calibrated settings: knobs the teams declare, their ranges, the shipped file, the defaults it sets."""

from __future__ import annotations

import ast
import json
from pathlib import Path

import pytest

import robocup97.calibration
from robocup97 import calibration
from robocup97.knobs import Knob
from robocup97.teams import load_team, shipped_teams

#: The knobs of the shipped calibration file, fitted in the first release (owner.setting).
FITTED = {
    "robocup97.bad_frames", "robocup97.burst_seconds", "usc_dreamteam.aim_cone", "usc_dreamteam.think_every",
    "rmit_raiders.confusion", "rmit_raiders.speed", "uttori_united.speed", "uttori_united.zone_radius",
    "spirit_of_bolivia.aim_cone", "spirit_of_bolivia.think_every",
}  # fmt: skip


def test_every_knob_has_a_meaning_a_range_and_a_prior_inside_it():
    knobs = calibration.knobs()
    assert len({k.name for k in knobs}) == len(knobs)
    assert {k.name for k in knobs} == FITTED  # the shipped teams declare the knobs the file holds
    for k in knobs:
        assert k.low < k.high and k.low <= k.prior <= k.high, k.name
        assert len(k.meaning) > 30 and k.unit, k.name
        assert k.owner == "robocup97" or k.owner in shipped_teams()


def test_a_knob_declared_badly_is_refused_by_name():
    with pytest.raises(ValueError, match=r"knob speed: expected low < high and the prior within them"):
        Knob("speed", 0.4, 1.0, 1.5, "of top speed", "the speed the drives run at")
    with pytest.raises(ValueError, match="Python identifier"):
        Knob("top speed", 0.4, 1.0, 0.5, "of top speed", "the speed the drives run at")


def test_the_calibration_names_no_team():
    source = Path(robocup97.calibration.__file__).read_text()
    strings = {n.value for n in ast.walk(ast.parse(source)) if isinstance(n, ast.Constant)}
    assert not any(isinstance(s, str) and name in s for s in strings for name in shipped_teams())


def test_values_outside_a_range_or_unknown_are_refused_by_name():
    with pytest.raises(ValueError, match=r"rmit_raiders.speed must be a number in \[0.4, 1.0\]"):
        calibration.check_values({"rmit_raiders.speed": 1.5}, "here")
    with pytest.raises(ValueError, match="whole number"):
        calibration.check_values({"usc_dreamteam.think_every": 2.5}, "here")
    with pytest.raises(ValueError, match=r"unknown knob 'usc\.speed'"):
        calibration.check_values({"usc.speed": 0.5}, "here")


def test_a_calibration_file_is_checked(tmp_path):
    bad = tmp_path / "c.json"
    bad.write_text(json.dumps({"format": 1, "settings": {"robocup97.bad_frames": 0.9}}))
    with pytest.raises(ValueError, match=r"c\.json: robocup97\.bad_frames"):
        calibration.read(bad)
    bad.write_text("{not json")
    with pytest.raises(ValueError, match="not a readable calibration file"):
        calibration.read(bad)


def _shipped_file() -> dict[str, float]:
    """The shipped calibration file's settings, read as JSON (not through the module under test)."""
    from importlib import resources

    text = resources.files("robocup97").joinpath("data/calibration.json").read_text(encoding="utf-8")
    return json.loads(text)["settings"]


def test_the_shipped_file_names_every_knob():
    # A knob missing from the file silently keeps its hand-set prior.
    assert set(_shipped_file()) == set(calibration.knob_by_name())


@pytest.mark.parametrize("name", [k.name for k in calibration.knobs() if k.owner != "robocup97"])
def test_every_team_knob_takes_the_shipped_files_value(name):
    # Catches a team whose default ignores the file (a literal default, a misspelt knob
    # name, a knob read for the wrong team): each loaded team carries the file's value,
    # which differs from the knob's prior, so falling back to the prior fails here too.
    owner, setting = name.split(".")
    value = _shipped_file()[name]
    assert value != calibration.knob_by_name()[name].prior  # else this test could not tell them apart
    assert getattr(load_team(owner), setting) == pytest.approx(value, rel=1e-12)


def test_the_robocup97_profile_takes_the_shipped_link_from_the_file():
    # A Gilbert-Elliott bad spell lasts 1 / p_good frames and the chain spends
    # p_bad / (p_bad + p_good) of its frames bad, so at 30 frames a second:
    #   p_good = 1 / (30 * burst_seconds),  p_bad = p_good * share / (1 - share).
    from robocup97.vision.noise import profile

    share, burst = _shipped_file()["robocup97.bad_frames"], _shipped_file()["robocup97.burst_seconds"]
    p_good = 1.0 / (30.0 * burst)
    link = profile("robocup97").link
    assert link.p_good == pytest.approx(p_good, rel=1e-12)
    assert link.p_bad == pytest.approx(p_good * share / (1.0 - share), rel=1e-12)
    # the priors (1/11 of the frames, 1/3 s spells) are p_bad 0.01, p_good 0.1: not these
    assert link.p_good != pytest.approx(0.1) and link.p_bad != pytest.approx(0.01)


def test_the_shipped_file_sets_the_teams_and_the_noise_profile_defaults():
    from robocup97.vision.noise import PROFILES

    written = json.loads(calibration.data_path().read_text())["settings"]
    assert written.keys() == FITTED
    # Built by short name, by module:attr, and directly: the file's numbers reach every route.
    for ref in ("usc_dreamteam", "robocup97_teams.usc_dreamteam:UscDreamteam"):
        usc = load_team(ref)
        assert usc.aim_cone == written["usc_dreamteam.aim_cone"]
        assert usc.think_every == written["usc_dreamteam.think_every"]
    from robocup97_teams.rmit_raiders import RmitRaiders
    from robocup97_teams.uttori_united import UttoriUnited

    assert RmitRaiders().confusion == written["rmit_raiders.confusion"]
    assert UttoriUnited().zone_radius == written["uttori_united.zone_radius"]
    assert load_team("spirit_of_bolivia").think_every == written["spirit_of_bolivia.think_every"]
    link = PROFILES["robocup97"].link
    assert link.bad_fraction == pytest.approx(written["robocup97.bad_frames"])
    assert link.mean_burst_frames == pytest.approx(30 * written["robocup97.burst_seconds"])


def test_a_team_file_loaded_by_path_gets_its_calibrated_defaults_too():
    import robocup97_teams.usc_dreamteam as module

    written = json.loads(calibration.data_path().read_text())["settings"]
    assert load_team(f"{module.__file__}:UscDreamteam").aim_cone == written["usc_dreamteam.aim_cone"]


def test_the_link_parameters_give_the_share_and_the_spell_length_asked_for():
    p_bad, p_good = calibration.link_parameters(0.2, 0.5)
    assert p_bad / (p_bad + p_good) == pytest.approx(0.2)
    assert 1.0 / p_good == pytest.approx(15.0)
    assert calibration.team_settings(
        "rmit_raiders", {"rmit_raiders.speed": 0.5, "robocup97.bad_frames": 0.1}
    ) == {"speed": 0.5}


def test_values_are_the_files_with_checked_overrides_on_top():
    # Every knob at the file's value, but an override; whole-number knobs come back as ints
    # and in-range values pass the check unchanged. Catches overrides ignored or unchecked,
    # a knob dropped from the table, an integer knob returned as a float.
    file = _shipped_file()
    got = calibration.values({"rmit_raiders.speed": 0.5, "usc_dreamteam.think_every": 4.0})
    assert got == {**file, "rmit_raiders.speed": 0.5, "usc_dreamteam.think_every": 4}
    assert type(got["usc_dreamteam.think_every"]) is int and type(got["spirit_of_bolivia.think_every"]) is int
    assert calibration.check_values({"uttori_united.zone_radius": 0.6}, "here") == {
        "uttori_united.zone_radius": 0.6
    }
    with pytest.raises(ValueError, match=r"overrides: rmit_raiders\.speed must be"):
        calibration.values({"rmit_raiders.speed": 0.1})
    # the noise settings of given knob values, the rest from the file
    assert calibration.noise_settings({"robocup97.bad_frames": 0.2}) == pytest.approx(
        dict(zip(("p_bad", "p_good"), calibration.link_parameters(0.2, file["robocup97.burst_seconds"])))
    )
