"""Vision speed: per robot-frame cost of both paths, and full matches with all ten robots seeing.

* Per robot-frame: a recorded match (snapshots of a ``truth`` run with random actions)
  is replayed through :class:`~robocup97.vision.sight.Sight` for all ten robots, on the
  geometric path and on the pixel path (render + noise + track; render and track also
  alone, tracking the recorded match's own frames); the geometric path's two camera kinds
  also alone (the goalies' two mirrors, the attackers' eight wide lenses). Medians of
  repeats, CPU time of this process and wall time.
* Full match: the same seeded match (same actions) in ``truth`` mode and with all ten
  robots in ``state`` mode on each vision path, in one run; the difference is what vision
  adds (for the geometric path the median over five alternating truth/state pairs).
  The issue's targets: geometric adds under 1 s, pixels under 20 s for the match
  on one core, so OpenCV is held to one thread (``cv2.setNumThreads(1)``; by default it
  would also use a second core, which process CPU time counts too); the pixel match is
  also shown with OpenCV's default threads, for reference.
* Agreement of the two paths on random poses (the test's figure, on more poses).
"""

from __future__ import annotations

import os
import statistics
import time
from collections.abc import Callable

import cv2
import numpy as np

import robocup97
from robocup97 import Lineup
from robocup97.field import Role
from robocup97.vision.agreement import LINEUP, compare_paths
from robocup97.vision.sight import Sight


def _plan(steps: int, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).integers(0, 9, size=(steps, 10))


def _env(mode: str, steps: int, path: str, noise: str):
    return robocup97.parallel_env(
        home=Lineup("home", LINEUP[:5], (mode,) * 5),
        away=Lineup("away", LINEUP[5:], (mode,) * 5),
        noise=noise, observation_options={"vision_path": path}, max_cycles=steps,
    )  # fmt: skip


def record(steps: int, seed: int) -> list:
    """Snapshots of a ``truth`` match with random actions."""
    env = _env("truth", steps, "geometric", "clean")
    env.reset(seed=seed)
    out = []
    for row in _plan(steps, seed):
        env.step(dict(zip(env.possible_agents, row.tolist())))
        out.append(env.snapshot())
    return out


def _timed(fn, repeats: int) -> tuple[float, float]:
    """Median CPU and wall seconds of ``fn()`` over ``repeats``."""
    cpu, wall = [], []
    for _ in range(repeats):
        c, w = time.process_time(), time.perf_counter()
        fn()
        cpu.append(time.process_time() - c)
        wall.append(time.perf_counter() - w)
    return statistics.median(cpu), statistics.median(wall)


def _replay(snapshots: list, robots, noise: str, path: str) -> tuple[Sight, Callable[[], None]]:
    """A sight of ``robots`` as the state and blobs modes run it (the pixels mode also
    lights carpet and walls), warmed up, and a function that replays ``snapshots`` through it."""
    sight = Sight(LINEUP, robots, snapshots[0].world, noise, path, tracking_only=True)
    sight.reset(np.random.default_rng(0))
    sight.step(snapshots[0])  # compile / warm up

    def replay():
        for snap in snapshots:
            sight.step(snap)

    return sight, replay


#: The geometric path's camera kinds timed alone: (label, the robots of LINEUP that carry it).
CAMERA_KINDS = (
    ("geometric: 2 mirrors", [i for i, s in enumerate(LINEUP) if s.role is Role.GOALIE]),
    ("geometric: 8 lenses", [i for i, s in enumerate(LINEUP) if s.role is not Role.GOALIE]),
)


def per_frame(snapshots: list, repeats: int, noise: str = "robocup97") -> dict[str, tuple[float, float]]:
    """Microseconds per step for ten robots: (cpu, wall) of each stage; the geometric path's
    camera kinds also alone (each in its own sight, so each carries the frame's fixed cost)."""
    out = {}
    for path in ("geometric", "pixels"):
        sight, replay = _replay(snapshots, range(10), noise, path)
        out[path] = _timed(replay, repeats)
        if path == "geometric":
            for label, robots in CAMERA_KINDS:
                out[label] = _timed(_replay(snapshots, robots, noise, path)[1], repeats)
        if path == "pixels":

            def render(sight=sight):
                for snap in snapshots:
                    sight._prepare(snap)
                    sight.render(snap, light_background=False)

            def render_lit(sight=sight):
                for snap in snapshots:
                    sight._prepare(snap)
                    sight.render(snap)

            # The frames as tracked in the replay (rendered and corrupted), up to 300 of
            # them kept (a few hundred kilobytes each), cycled through.
            frames = []
            for snap in snapshots[:300]:
                sight.step(snap)
                frames.append(sight.prev_stack.copy())  # the frame just delivered

            def track(sight=sight, frames=frames):
                for i in range(len(snapshots)):
                    sight.tracker.track_stack(
                        frames[i % len(frames)], sight.row0, sight.rows, sight.cols, sight.omni,
                        sight._target_cls, sight._own_cls, sight.blobs,
                    )  # fmt: skip

            out["pixels: render"] = _timed(render, repeats)
            out["  (lit, pixels mode)"] = _timed(render_lit, repeats)
            out["pixels: track"] = _timed(track, repeats)
    n = len(snapshots)
    return {k: (c / n * 1e6, w / n * 1e6) for k, (c, w) in out.items()}


def match_seconds(
    mode: str, path: str, steps: int, seed: int, noise: str = "robocup97"
) -> tuple[float, float]:
    """CPU and wall seconds to play ``steps`` of one seeded match with every robot in ``mode``."""
    env = _env(mode, steps, path, noise)
    env.reset(seed=seed)
    plan = _plan(steps, seed)
    agents = env.possible_agents
    env.step(dict(zip(agents, plan[0].tolist())))  # compile / warm up outside the clock
    env.reset(seed=seed)

    def play():
        for row in plan:
            env.step(dict(zip(agents, row.tolist())))

    return _timed(play, 1)


def run(quick: bool = False) -> None:
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"load average at start: {load:.2f} (CPU times are this process's own; wall times include waiting)")
    default_threads = cv2.getNumThreads()
    cv2.setNumThreads(1)  # the targets are for one core
    try:
        _run(quick, default_threads)
    finally:
        cv2.setNumThreads(default_threads)


def _run(quick: bool, default_threads: int) -> None:
    print("OpenCV on one thread (cv2.setNumThreads(1)) unless said otherwise")
    steps = 1800 if quick else 18000
    frames = 300 if quick else 1500
    repeats = 3 if quick else 5
    snaps = record(frames, seed=1)
    print(f"per step, all ten robots (8 wide-lens + 2 mirror), noise robocup97, {frames} recorded steps,")
    print(f"median of {repeats}; CPU time of this process / wall time:")
    cameras = {label: len(robots) for label, robots in CAMERA_KINDS}
    for stage, (cpu, wall) in per_frame(snaps, repeats).items():
        per_camera = cpu / cameras.get(stage, 10)
        print(
            f"  {stage:20s} {cpu:8.1f} us/step  {per_camera:7.1f} us/robot-frame   (wall {wall:8.1f} us/step)"
        )
    print(f"\nfull match of {steps} steps ({steps / 30:.0f} s of play), all ten robots seeing every step:")
    rows = {}
    runs = 1 if quick else 5
    # Truth and geometric-state matches alternate, each pair on one seed, so that drifts
    # in the host's speed fall on both; what vision adds is the median of the pairs'
    # differences.
    pairs = {("truth", "geometric"): [], ("state", "geometric"): []}
    for k in range(runs):
        for key in pairs:
            pairs[key].append(match_seconds(*key, steps, seed=100 + k % 3))
    pairs[("state", "pixels")] = [match_seconds("state", "pixels", steps, seed=100)]
    for (mode, path), runs_of in pairs.items():
        rows[(mode, path)] = tuple(statistics.median(r[i] for r in runs_of) for i in (0, 1))
        label = "truth (no vision)" if mode == "truth" else f"state, {path} path"
        cpu, wall = rows[(mode, path)]
        spread = f"   ({len(runs_of)} runs, median)" if len(runs_of) > 1 else ""
        print(f"  {label:22s} {cpu:7.2f} s CPU   {wall:7.2f} s wall{spread}")
    truth, state = pairs[("truth", "geometric")], pairs[("state", "geometric")]
    added_geometric = tuple(statistics.median(b[i] - a[i] for a, b in zip(truth, state)) for i in (0, 1))
    cv2.setNumThreads(default_threads)
    c, w = match_seconds("state", "pixels", steps, seed=100)
    cv2.setNumThreads(1)
    label = f"  (OpenCV {default_threads} threads)"
    print(f"  {label:22s} {c:7.2f} s CPU   {w:7.2f} s wall   (for reference; not the target figure)")
    base_c, base_w = rows[("truth", "geometric")]
    scale = 18000 / steps  # the targets are for a full 10-minute match
    for path, target in (("geometric", 1.0), ("pixels", 20.0)):
        c, w = rows[("state", path)]
        if path == "geometric":  # the median of the paired differences
            added, added_wall = added_geometric[0] * scale, added_geometric[1] * scale
        else:
            added, added_wall = (c - base_c) * scale, (w - base_w) * scale
        total = c * scale if path == "pixels" else added
        what = "full match" if path == "pixels" else "added by vision"
        verdict = "meets" if total < target else "MISSES"
        print(
            f"  {path:9s} vision, per full match: adds {added:6.2f} s CPU "
            f"({added_wall:6.2f} s wall); {what} {total:.2f} s CPU "
            f"-> {verdict} the < {target:.0f} s target"
        )
    poses = 200 if quick else 1000
    agreement = compare_paths(poses, seed=5)
    print(f"\npath agreement on {poses} random poses x 10 robots:")
    print("  " + agreement.summary().replace("\n", "\n  "))
