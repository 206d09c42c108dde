"""Team code cannot take a tournament down: every rogue of ``rogues.py`` loses its match only."""

from __future__ import annotations

import os
import sys

import pytest
import rogues
from conftest import HERE, WANDERERS

from robocup97 import schedule
from robocup97.tournament import run

ROGUES = HERE / "rogues.py"
ROAMERS = f"{HERE / 'wanderers.py'}:Roamers"
pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="signals and prctl: Linux")


def league(*rogue_names: str) -> schedule.Schedule:
    """A 1 s league: each rogue at home against Wanderers, then one innocent match."""
    fixtures = "".join(
        f'[[fixture]]\nstage = "{name}"\nhome = "{ROGUES}:{name}"\naway = "{WANDERERS}"\n'
        for name in rogue_names
    )
    fixtures += f'[[fixture]]\nstage = "innocent"\nhome = "{WANDERERS}"\naway = "{ROAMERS}"\n'
    text = f'[tournament]\nname = "rogues"\n[settings]\nmatch_seconds = 1.0\nnoise = "clean"\n{fixtures}'
    return schedule.parse(text)


def verdicts(res) -> dict[str, tuple[str, str, str, int]]:
    m = res.matches
    return {
        str(r.stage): (str(r.home_status), str(r.away_status), str(r.forfeit), int(r.steps))
        for r in m.itertuples()
    }


def test_every_rogue_forfeits_its_own_match_and_the_run_goes_on(tmp_path, monkeypatch):
    names = [
        "Exits",
        "HardExits",
        "Interrupts",
        "Segfaults",
        "Stubborn",
        "HangsInC",
        "StopsTheAlarm",
        "MovesAway",
    ]
    monkeypatch.chdir(tmp_path)
    res = run(league(*names), out="results", play=rogues.short_bank_play, workers=2)
    got = verdicts(res)
    # The rogue (home) forfeits at the step it misbehaved; its opponent is never charged.
    for name, status in [
        ("Exits", "ERROR"),
        ("HardExits", "ERROR"),
        ("Interrupts", "ERROR"),
        ("Segfaults", "ERROR"),
        ("Stubborn", "TIMEOUT"),
        ("HangsInC", "TIMEOUT"),
        ("StopsTheAlarm", "TIMEOUT"),
    ]:
        assert got[name] == (status, "OK", "home", rogues.AT), name
    assert got["MovesAway"] == ("OK", "OK", "none", 30)
    assert got["innocent"] == ("OK", "OK", "none", 30)
    errors = dict(zip(res.matches["stage"].astype(str), res.matches["error"]))
    assert "SystemExit: 2" in errors["Exits"]
    assert "exited with status 3" in errors["HardExits"] and "act()" in errors["HardExits"]
    assert "KeyboardInterrupt" in errors["Interrupts"]
    assert "SIGSEGV" in errors["Segfaults"]
    assert "was killed" in errors["HangsInC"]
    # The results folder stayed where the run was started, whatever MovesAway did.
    assert (tmp_path / "results" / "matches.parquet").is_file()
    assert os.getcwd() == str(tmp_path)


def test_in_process_play_is_still_there_for_debugging():
    res = run(league("Exits", "MovesAway"), play=rogues.short_bank_play, isolate=False)
    assert verdicts(res)["Exits"] == ("ERROR", "OK", "home", rogues.AT)
    with pytest.raises(ValueError, match="workers=1"):
        run(league(), isolate=False, workers=2)
