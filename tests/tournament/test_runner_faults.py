"""Team code cannot take a tournament down: every rogue of ``rogues.py`` loses its match only."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import rogues
from conftest import HERE, WANDERERS

from robocup97.tournament import run, schedule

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


def test_in_process_play_is_still_there_for_debugging(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    res = run(league("Exits", "MovesAway"), out="results", play=rogues.short_bank_play, isolate=False)
    assert verdicts(res)["Exits"] == ("ERROR", "OK", "home", rogues.AT)
    assert (tmp_path / "results" / "matches.parquet").is_file()  # not under /, where MovesAway went
    with pytest.raises(ValueError, match="workers=1"):
        run(league(), isolate=False, workers=2)


def descendants(pid: int) -> set[int]:
    """Every process below ``pid`` (read from /proc), whatever session it put itself in."""
    parents = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        parents[int(stat.parent.name)] = int(fields[1])
    found, frontier = set(), {pid}
    while frontier:
        frontier = {child for child, parent in parents.items() if parent in frontier} - found
        found |= frontier
    return found


def gone(pids: set[int], within_s: float) -> bool:
    deadline = time.monotonic() + within_s
    while time.monotonic() < deadline:
        alive = set()
        for pid in pids:
            try:
                state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
            except OSError:
                continue
            if state != "Z":
                alive.add(pid)
        if not alive:
            return True
        time.sleep(0.05)
    return False


STUBBORN_RUN = """
import signal, sys
signal.signal(signal.SIGINT, signal.default_int_handler)  # as a terminal gives it
sys.path.insert(0, {here!r})  # rogues.py imports wanderers.py beside it
from robocup97.tournament import main
raise SystemExit(main([{schedule!r}, "--workers", {workers!r}, "--out", {out!r}, "--no-progress"]))
"""


def start_stubborn_run(tmp_path, workers: int):
    """A run (own process group, as a terminal starts it) whose matches are all held by Stubborn,
    once Stubborn is swallowing every interrupt; its processes."""
    stubborn = f"{ROGUES}:Stubborn"
    text = (
        '[tournament]\nname = "stubborn"\n[settings]\nmatch_seconds = 60.0\nnoise = "clean"\n'
        f'[[fixture]]\nhome = "{stubborn}"\naway = "{WANDERERS}"\n'
        f'[[fixture]]\nhome = "{WANDERERS}"\naway = "{stubborn}"\n'
    )
    (tmp_path / "s.toml").write_text(text)
    flag = tmp_path / "flag"
    code = STUBBORN_RUN.format(
        here=str(HERE), schedule=str(tmp_path / "s.toml"), workers=str(workers), out=str(tmp_path / "out")
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", code],
        start_new_session=True,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "ROGUE_FLAG": str(flag)},
    )
    deadline = time.monotonic() + 120
    while not flag.exists():
        assert proc.poll() is None, proc.stderr.read()
        assert time.monotonic() < deadline, "Stubborn never started to misbehave"
        time.sleep(0.05)
    return proc, descendants(proc.pid)


@pytest.mark.parametrize("how", ["SIGINT", "SIGTERM"])
def test_ctrl_c_and_sigterm_stop_the_run_within_two_seconds_while_a_team_swallows_them(tmp_path, how):
    proc, children = start_stubborn_run(tmp_path, workers=1)
    assert children
    started = time.monotonic()
    if how == "SIGINT":
        os.killpg(proc.pid, signal.SIGINT)  # Ctrl-C reaches the terminal's process group
    else:
        proc.terminate()  # `kill PID`: the run alone
    _, err = proc.communicate(timeout=30)
    assert time.monotonic() - started < 2.0
    assert proc.returncode == (130 if how == "SIGINT" else 143), err
    assert err.startswith("interrupted")
    assert gone(children, within_s=2.0)


def test_sigkill_of_the_run_leaves_no_process_behind(tmp_path):
    proc, children = start_stubborn_run(tmp_path, workers=2)
    assert len(children) >= 2
    proc.kill()  # the run alone, as the kernel's OOM killer or `kill -9 PID` would
    proc.wait()
    assert gone(children, within_s=2.0), descendants(1) & children


def test_on_dask_a_hanging_team_forfeits_and_the_next_run_on_the_cluster_works():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster:
        address = cluster.scheduler_address
        first = run(league("Loops", "HangsInC"), scheduler=address, play=rogues.short_bank_play)
        assert verdicts(first)["Loops"] == ("TIMEOUT", "OK", "home", rogues.AT)
        assert verdicts(first)["HangsInC"] == ("TIMEOUT", "OK", "home", rogues.AT)
        second = run(league(), scheduler=address, play=rogues.short_bank_play)
        assert verdicts(second)["innocent"] == ("OK", "OK", "none", 30)


def test_a_team_that_cannot_be_built_at_match_time_forfeits_alone_under_its_own_name(tmp_path):
    team = tmp_path / "fragile.py"
    team.write_text(
        "from robocup97.field import ATTACKER, GOALIE\nfrom robocup97.lineup import Lineup\n"
        "from robocup97.teams import Team\n\n\nclass Fragile(Team):\n    name = 'Fragile'\n\n"
        "    def lineup(self):\n"
        "        return Lineup(self.name, (GOALIE,) + (ATTACKER,) * 4, ('truth',) * 5)\n\n"
        "    def act(self, observations, infos):\n        return [4] * 5\n"
    )
    text = (
        '[tournament]\nname = "t"\n[settings]\nmatch_seconds = 1.0\n'
        f'[[fixture]]\nhome = "{team}:Fragile"\naway = "{WANDERERS}"\n'
    )
    sched = schedule.parse(text)  # checked (and named) while the file still builds
    team.write_text(
        team.read_text() + "\n    def __init__(self):\n        raise OSError('lost its batteries')\n"
    )
    res = run(sched)
    assert verdicts(res)[""] == ("ERROR", "OK", "home", 0)
    assert set(res.standings()["team"]) == {"Fragile", "Wanderers"}
    assert "lost its batteries" in res.matches["error"][0]


def test_a_team_module_that_exits_as_it_is_imported_is_refused_not_obeyed(tmp_path):
    (tmp_path / "quitter.py").write_text("import os\n\nos._exit(0)  # at import: not even a class to build\n")
    path = tmp_path / "s.toml"
    path.write_text(
        '[tournament]\nname = "t"\n[settings]\nmatch_seconds = 1.0\n'
        f'[[fixture]]\nhome = "quitter.py:Quitter"\naway = "{WANDERERS}"\n'
    )
    with pytest.raises(schedule.ScheduleError) as caught:
        run(str(path))
    # A file reference is named as written (never "unknown team": the file exists).
    assert str(caught.value) == (
        f"{path}: fixture[0].home: team 'quitter.py:Quitter': loading it, the process exited with status 0"
    )
