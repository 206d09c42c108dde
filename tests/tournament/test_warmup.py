"""A first run compiles the kernels once, says so, and plays each pairing briefly."""

from __future__ import annotations

import importlib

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
    _with_indexes(monkeypatch, lambda name: {} if name == "_geometric_frame" else {"signature": "entry"})
    assert warmup.needs_compiling()


def test_warm_up_does_nothing_when_every_kernel_is_cached(monkeypatch):
    monkeypatch.setattr(warmup, "needs_compiling", lambda: False)
    said = []
    assert warmup.warm_up("robocup97", announce=said.append) == 0.0
    assert said == []


def test_warm_up_says_so_once_and_plays_each_pairing_of_the_schedule_briefly(monkeypatch):
    import robocup97.match

    played = []
    monkeypatch.setattr(warmup, "needs_compiling", lambda: True)
    monkeypatch.setattr(warmup, "_probe_seconds", lambda: 0.1)
    monkeypatch.setattr(
        robocup97.match,
        "play_match",
        lambda home, away, **kw: played.append((home, away, kw["rules"].match_seconds, kw["vision_path"])),
    )
    said = []
    warmup.warm_up("robocup97", vision="pixels", announce=said.append)
    assert len(said) == 1 and "compiling" in said[0]
    assert f"about {warmup.COMPILE_PER_PROBE * 0.1:.0f} s" in said[0]
    # Table 1: five fixtures, the Trackies at home in each, USC Dreamteam met twice.
    aways = [away.rsplit(":", 1)[-1] for _, away, _, _ in played]
    assert len(played) == 4 and len(set(aways)) == 4
    assert {seconds for *_, seconds, _ in played} == {warmup.WARM_UP_SECONDS}
    assert {path for *_, path in played} == {"pixels"}


def test_the_line_comes_before_the_schedule_is_loaded(monkeypatch):
    # Loading a schedule builds its teams, and building a team compiles its kernels: on a
    # clean clone that is most of the wait, so the line must come first.
    order = []

    def load(schedule):
        order.append("load")
        raise ValueError("a bad schedule")  # the run reports it in its own words

    monkeypatch.setattr(warmup, "needs_compiling", lambda: True)
    monkeypatch.setattr(warmup, "_probe_seconds", lambda: 0.1)
    monkeypatch.setattr(warmup, "load", load)
    warmup.warm_up("robocup97", announce=lambda line: order.append("said"))
    assert order == ["said", "load"]
