"""The calibrated settings: knobs, their ranges, the shipped file and the defaults it sets."""

from __future__ import annotations

import json

import pytest

from robocup97 import calibration
from robocup97.calibration import KNOB_BY_NAME, KNOBS


def test_every_knob_has_a_meaning_a_range_and_a_prior_inside_it():
    assert len({k.name for k in KNOBS}) == len(KNOBS)
    for k in KNOBS:
        assert k.low < k.high and k.low <= k.prior <= k.high, k.name
        assert len(k.meaning) > 30 and k.unit, k.name
        assert k.owner == "robocup97" or k.owner in __import__("robocup97.teams").teams.shipped_teams()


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


def test_the_shipped_file_sets_the_teams_and_the_noise_profile_defaults():
    from robocup97_teams.rmit_raiders import RmitRaiders
    from robocup97_teams.usc_dreamteam import UscDreamteam

    from robocup97.vision.noise import PROFILES

    values = calibration.values()
    assert calibration.shipped().keys() <= KNOB_BY_NAME.keys()
    usc = UscDreamteam()
    assert usc.aim_cone == values["usc_dreamteam.aim_cone"]
    assert usc.think_every == values["usc_dreamteam.think_every"]
    assert RmitRaiders().confusion == values["rmit_raiders.confusion"]
    link = PROFILES["robocup97"].link
    assert link.bad_fraction == pytest.approx(values["robocup97.bad_frames"])
    assert link.mean_burst_frames == pytest.approx(30 * values["robocup97.burst_seconds"])


def test_the_link_parameters_give_the_share_and_the_spell_length_asked_for():
    p_bad, p_good = calibration.link_parameters(0.2, 0.5)
    assert p_bad / (p_bad + p_good) == pytest.approx(0.2)
    assert 1.0 / p_good == pytest.approx(15.0)
    assert calibration.team_settings(
        "rmit_raiders", {"rmit_raiders.speed": 0.5, "robocup97.bad_frames": 0.1}
    ) == {"speed": 0.5}
