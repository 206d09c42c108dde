"""A first run compiles the kernels once, says so, and splits the work in two halves that share none."""

from __future__ import annotations

import dataclasses
import importlib
import json
import operator
import os
import subprocess
import sys

import numba
import pytest

from robocup97.tournament import warmup


class _Index:
    def __init__(self, entries):
        self.entries = entries

    def _load_index(self):
        return self.entries


def _with_indexes(monkeypatch, entries_of):
    """Give each sentinel kernel a cache index of ``entries_of(name)`` entries."""
    for module, name in warmup.SENTINELS:
        kernel = getattr(importlib.import_module(module), name)
        monkeypatch.setattr(kernel._cache, "_cache_file", _Index(entries_of(name)))


def test_needs_compiling_when_any_sentinel_kernel_has_no_cache_entry(monkeypatch):
    _with_indexes(monkeypatch, lambda name: {"signature": "entry"})
    assert not warmup.needs_compiling()
    for stale in ("_geometric_frame", "observed_points5"):  # vision's frame; the kit's eyes
        _with_indexes(monkeypatch, lambda name, stale=stale: {} if name == stale else {"signature": "entry"})
        assert warmup.needs_compiling(), stale


def test_warm_up_does_nothing_when_every_kernel_is_cached(monkeypatch):
    monkeypatch.setattr(warmup, "needs_compiling", lambda: False)
    said = []
    assert warmup.warm_up("robocup97", announce=said.append) == 0.0
    assert said == []


def _recording_halves(monkeypatch, vision=None, teams=None):
    """Replace both halves by recorders (or by ``vision``/``teams``); returns what they were given."""
    given = {}

    def recorder(name, then):
        def half(work, settings):
            given[name] = (work, settings)
            return then(work, settings) if then else len(work)

        return half

    monkeypatch.setattr(warmup, "needs_compiling", lambda: True)
    monkeypatch.setattr(warmup, "_probe_seconds", lambda: 0.1)
    monkeypatch.setattr(warmup, "vision_half", recorder("vision", vision))
    monkeypatch.setattr(warmup, "teams_half", recorder("teams", teams))
    return given


def test_warm_up_says_so_once_and_gives_each_half_the_schedule(monkeypatch):
    given = _recording_halves(monkeypatch)
    said = []
    warmup.warm_up("robocup97", vision="pixels", announce=said.append, processes=1)
    assert len(said) == 1 and "compiling" in said[0] and "in one process" in said[0]
    assert f"about {warmup.COMPILE_PER_PROBE[1] * 0.1:.0f} s" in said[0]
    # Table 1: five fixtures, the Trackies at home in each, USC Dreamteam met twice.
    pairings, settings = given["vision"]
    assert [home.name for home, _ in pairings] == ["Trackies"] * 4 and len({a.name for _, a in pairings}) == 4
    teams = ["trackies", "rmit_raiders", "usc_dreamteam", "uttori_united", "spirit_of_bolivia"]
    assert given["teams"][0] == teams
    assert settings.match_seconds == warmup.WARM_UP_SECONDS and settings.vision == "pixels"
    assert given["teams"][1] == settings


def test_the_line_comes_before_the_schedule_is_loaded(monkeypatch):
    # Loading a schedule can build its teams, and building a team compiles its kernels: on a
    # clean clone that is most of the wait, so the line must come first.
    order = []

    def load(schedule, **kw):
        order.append("load")
        raise ValueError("a bad schedule")  # the run reports it in its own words

    monkeypatch.setattr(warmup, "needs_compiling", lambda: True)
    monkeypatch.setattr(warmup, "_probe_seconds", lambda: 0.1)
    monkeypatch.setattr(warmup, "load", load)
    warmup.warm_up("robocup97", announce=lambda line: order.append("said"))
    assert order == ["said", "load"]


def test_a_failing_half_is_said_in_one_line_and_the_other_half_still_runs(monkeypatch):
    def boom(work, settings):
        raise RuntimeError("boom")

    given = _recording_halves(monkeypatch, vision=boom)
    said = []
    assert warmup.warm_up("robocup97", announce=said.append, processes=1) > 0.0
    assert "teams" in given
    assert len(said) == 2
    assert "vision's half (RuntimeError: boom) failed" in said[1] and "as they go" in said[1]


def test_two_cores_run_the_halves_in_processes_one_core_here(monkeypatch):
    _recording_halves(monkeypatch)
    used = []
    here = warmup._here
    monkeypatch.setattr(warmup, "_in_processes", lambda halves: used.append("processes") or here(halves))
    monkeypatch.setattr(warmup, "_here", lambda halves: used.append("here") or here(halves))
    said = []
    for n in (1, 4):
        monkeypatch.setattr(warmup, "cores", lambda n=n: n)
        warmup.warm_up("robocup97", announce=said.append)
    assert used == ["here", "processes"]
    assert "in one process" in said[0] and "in two processes" in said[1]
    assert f"about {warmup.COMPILE_PER_PROBE[2] * 0.1:.0f} s" in said[1]


def test_halves_in_processes_report_a_death_and_an_error_and_keep_the_other_s_value():
    out = warmup._in_processes(
        {"dies": (os._exit, (3,)), "raises": (int, ("three",)), "works": (operator.add, (2, 3))}
    )
    assert out["dies"] == (False, "its process exited with status 3")
    assert out["raises"][0] is False and out["raises"][1].startswith("ValueError: invalid literal")
    assert out["works"] == (True, 5)


def _settings():
    from robocup97.tournament.schedule import load

    plan = load("robocup97", team_check=warmup._any_team)
    return dataclasses.replace(plan.settings, match_seconds=warmup.WARM_UP_SECONDS)


@pytest.mark.parametrize("ref", ["trackies", "usc_dreamteam"])
def test_the_teams_half_hands_a_team_what_a_match_does(ref):
    # numba keys a compiled kernel on its arguments' types (dtype, dimensions, layout, literal
    # values): observations of another type would compile again in the match.
    import robocup97
    from robocup97.teams import unbuilt_lineup

    settings = _settings()
    lineup = unbuilt_lineup(ref)
    env = robocup97.parallel_env(
        home=lineup, away=lineup, rules=settings.rules(), noise=settings.noise,
        observation_options={"vision_path": settings.vision}, info_mode="rich",
    )  # fmt: skip
    real_obs, real_infos = env.reset(seed=3)
    steps = list(warmup.sampled_steps(lineup, settings))
    assert len(steps) == 60  # 2 s of 1/30 s steps
    for k in range(5):
        agent = f"home_{k}"
        sampled, info = steps[0][0][k], steps[0][1][k]
        assert numba.typeof(sampled) == numba.typeof(real_obs[agent])
        assert env.observation_space(agent).contains(sampled)
        assert info.keys() == real_infos[agent].keys()
        real = real_infos[agent]
        assert {key: type(v) for key, v in info.items()} == {key: type(v) for key, v in real.items()}
        assert [e.kind for e in info["events"]] == [e.kind for e in real["events"]] == ["kickoff"]
    # The second half (steps 30-59) starts with the referee's half-time and kick-off.
    assert [step[1][0]["half"] for step in steps] == [0] * 30 + [1] * 30
    assert [e.kind for e in steps[30][1][0]["events"]] == ["half_time", "kickoff"]
    assert all(not step[1][0]["events"] and not step[1][0]["kickoff"] for step in steps[1:30] + steps[31:])
    env.close()


#: A fresh process: the cached kernels (module.qualname and signature) loaded by the teams'
#: half of one team, or by a real warm-up-length match of that team against itself.
_LOADED = """
import dataclasses, gc, json, sys
from numba.core.registry import CPUDispatcher
from robocup97.tournament import warmup
from robocup97.tournament.schedule import load

def loaded():  # the kernels with a disk cache (numba's own overloads have none)
    return {f"{d.py_func.__module__}.{d.py_func.__qualname__} {sig}" for d in gc.get_objects()
            if isinstance(d, CPUDispatcher) and type(d._cache).__name__ != "NullCache" for sig in d.overloads}

plan = load("robocup97", team_check=warmup._any_team)
settings = dataclasses.replace(plan.settings, match_seconds=warmup.WARM_UP_SECONDS)
before = loaded()
if sys.argv[1] == "half":
    warmup.teams_half([sys.argv[2]], settings)
else:
    from robocup97.match import play_match
    play_match(sys.argv[2], sys.argv[2], seed=5, rules=settings.rules(), noise=settings.noise,
               vision_path=settings.vision)
json.dump(sorted(loaded() - before), sys.stdout)
"""
#: The rooms of vision's half (the env, physics, referee and cameras).
_VISION_SIDE = (
    "robocup97.vision", "robocup97.world", "robocup97.env", "robocup97.referee", "robocup97.observations",
)  # fmt: skip


def test_the_teams_half_loads_exactly_the_kernels_a_match_of_that_team_runs_of_its_own():
    def loaded(what):
        done = subprocess.run(
            [sys.executable, "-c", _LOADED, what, "lone_keeper"], capture_output=True, text=True, check=True
        )
        return set(json.loads(done.stdout))

    half, match = loaded("half"), loaded("match")
    assert not [k for k in half if k.startswith(_VISION_SIDE)]  # none of the other half's
    assert half == {k for k in match if not k.startswith(_VISION_SIDE)}
    # The lone keeper's own: its eyes' blob points and its rule goalie's step.
    assert {k.split(" ")[0] for k in half} >= {
        "robocup97.kit.blobs.observed_points",
        "robocup97_teams.trackies._goalie_step",
    }


def test_a_team_module_that_exits_as_it_loads_is_left_to_the_run(tmp_path):
    # A faulty team never ends a tournament: reading its line-up here must not either.
    path = tmp_path / "exits_at_import.py"
    path.write_text("import sys\nsys.exit(3)\n")
    assert warmup._unbuilt_lineups([f"{path}:Team", "trackies"]).keys() == {"trackies"}
