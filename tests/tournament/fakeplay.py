"""A stand-in for ``robocup97.match.play_match`` used by the runner's tests.

It draws a plausible match result from the task's seed alone (numpy Generator), so the
runner's scheduling, seeding, storage and resume can be tested in milliseconds,
independently of the simulator. Team ``"crasher"`` raises, like a broken team.
"""

from __future__ import annotations

import time
from types import SimpleNamespace

import numpy as np

from robocup97.field import STEP_SECONDS
from robocup97.referee import Event


def fake_play(task):
    if "crasher" in (task.home, task.away):
        raise RuntimeError("crasher's act raised at step 3")
    rng = np.random.default_rng(task.seed)
    steps = task.settings.match_steps
    goals = {"home": 0, "away": 0}
    events = [Event(step=0, time=0.0, kind="kickoff", team="home")]
    for step in sorted(rng.integers(1, steps, size=rng.poisson(2.0)).tolist()):
        team = "home" if rng.random() < 0.5 else "away"
        own = bool(rng.random() < 0.2)
        scorer_side = ({"home": "away", "away": "home"}[team]) if own else team
        goals[team] += 1
        events.append(
            Event(
                step=step,
                time=step * STEP_SECONDS,
                kind="goal",
                team=team,
                robot=(scorer := f"{scorer_side}_{int(rng.integers(5))}"),
                own_goal=own,
                last_touch=scorer,
                last_touch_own_goal=own,
            )
        )
    events.append(Event(step=steps, time=steps * STEP_SECONDS, kind="full_time"))
    robots = [
        {
            "agent": f"{'home' if k < 5 else 'away'}_{k % 5}",
            "distance": float(rng.uniform(0, 50)),
            "touches": int(rng.integers(20)),
            "shots": int(rng.integers(5)),
            "frames_corrupted": int(rng.integers(steps // 4 + 1)),
            "role": "goalie" if k % 5 == 0 else "attacker",
        }
        for k in range(10)
    ]
    return SimpleNamespace(
        home=task.home,
        away=task.away,
        seed=task.seed,
        home_goals=goals["home"],
        away_goals=goals["away"],
        home_status="OK",
        away_status="OK",
        forfeit=None,
        error=None,
        events=events,
        robots=robots,
        steps=steps,
        wall_time=0.001,
        log=None,
    )


def slow_fake_play(task):
    """Like :func:`fake_play` but slow enough for a run to be killed mid-way."""
    time.sleep(0.15)
    return fake_play(task)


def dying_play(task):
    """Like :func:`fake_play`, but the worker process playing fixture 1 of replay 1 dies (SIGKILL)."""
    import os
    import signal

    if (task.fixture, task.replay) == (1, 1):
        time.sleep(0.3)  # let the other worker finish a few matches first
        os.kill(os.getpid(), signal.SIGKILL)
    return fake_play(task)


class _FullDiskLog:
    """A match log whose disk is full."""

    def save(self, path):
        raise OSError(28, "No space left on device")


def full_disk_log_play(task):
    """The real match, but the log of fixture 1 cannot be written (the disk is full)."""
    from robocup97.tournament.task import play_match_default

    result = play_match_default(task)
    if task.fixture == 1:
        object.__setattr__(result, "log", _FullDiskLog())
    return result
