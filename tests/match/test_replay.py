"""The replay: re-simulates a log hash for hash, finds a tampered step, films an MP4."""

from __future__ import annotations

import subprocess
import sys

import cv2
import numpy as np
import pytest

from robocup97.match import MatchLog, play_match, replay

from ..files import damaged
from .players import SHORT, Pusher


@pytest.fixture(scope="module")
def logged(tmp_path_factory):
    """A 3 s (90-step) match's log on disk."""
    result = play_match(Pusher(), Pusher(), seed=2, rules=SHORT, noise="clean", record=True)
    return result.log.save(tmp_path_factory.mktemp("logged") / "f0001-r00000.npz")


def test_replay_checks_every_hash(logged):
    report = replay.replay(logged)
    assert report.ok and report.steps == 90 and report.checked == 91
    proc = subprocess.run(
        [sys.executable, "-m", "robocup97.match.replay", str(logged)], capture_output=True, text=True
    )
    assert proc.returncode == 0 and "OK, 91 state hashes match" in proc.stdout


def _tampered(log: MatchLog, **changes) -> MatchLog:
    fields = {k: getattr(log, k) for k in log.__dataclass_fields__}
    return MatchLog(**(fields | changes))


def test_a_tampered_log_is_detected(logged, tmp_path):
    log = MatchLog.load(logged)
    hashes = list(log.hashes)
    hashes[40] = "0" * len(hashes[40])
    report = replay.replay(_tampered(log, hashes=tuple(hashes)))
    assert not report.ok and report.diverged_at == 39 and report.checked == 40
    actions = log.pws_actions.copy()
    actions[20, 3] = (actions[20, 3] + 4) % 9  # robot home_3 drives differently from step 20
    bad = _tampered(log, pws_actions=actions).save(tmp_path / "bad.npz")
    proc = subprocess.run(
        [sys.executable, "-m", "robocup97.match.replay", str(bad)], capture_output=True, text=True
    )
    assert proc.returncode == 1 and f"{bad}: DIVERGED after step 20: " in proc.stdout
    assert "(21 hashes matched before)" in proc.stdout  # the reset and steps 0-19
    report = replay.replay(bad)
    assert (report.diverged_at, report.checked) == (20, 21)  # the tampered step itself, no later
    assert report.expected == log.hashes[21] and report.got != report.expected
    (tmp_path / "junk.npz").write_bytes(b"not a log")
    proc = subprocess.run(
        [sys.executable, "-m", "robocup97.match.replay", str(tmp_path / "junk.npz")],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2 and "not a robocup97 match log" in proc.stderr


def test_replay_writes_an_mp4_that_opencv_opens(logged, tmp_path):
    video = tmp_path / "match.mp4"
    report = replay.replay(logged, video=video, every=3)
    assert report.ok and report.frames_written == 1 + 90 // 3
    cap = cv2.VideoCapture(str(video))
    try:
        assert cap.isOpened()
        assert int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) == report.frames_written
        ok, frame = cap.read()
        assert ok and frame.ndim == 3 and frame.shape[0] > 200 and frame.shape[1] > 400
        assert float(np.std(frame)) > 10  # a picture, not a blank frame
    finally:
        cap.release()


def test_a_damaged_log_gives_one_line_and_exit_2(logged, tmp_path, capsys):
    for what, bad in damaged(logged.read_bytes()).items():
        path = tmp_path / "bad.npz"
        path.write_bytes(bad)
        assert replay.main([str(path)]) == 2, what
        captured = capsys.readouterr()
        assert captured.out == "" and captured.err.count("\n") == 1, what
        assert captured.err.startswith(f"error: {path}: could not be read"), what
    path.write_bytes(logged.read_bytes()[:1000])  # and as a command: exit 2, not a traceback's 1
    proc = subprocess.run(
        [sys.executable, "-m", "robocup97.match.replay", str(path)], capture_output=True, text=True
    )
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and "could not be read" in proc.stderr


FSIZE_REPLAY = """
import resource, sys
resource.setrlimit(resource.RLIMIT_FSIZE, (20_000, 20_000))  # a disk that fills after 20 kB
from robocup97.match import replay
raise SystemExit(replay.main([{log!r}, "--video", {video!r}]))
"""


@pytest.mark.skipif(sys.platform == "win32", reason="RLIMIT_FSIZE (resource) is POSIX")
def test_a_video_onto_a_full_disk_is_an_error_not_success(logged, tmp_path):
    video = tmp_path / "match.mp4"
    code = FSIZE_REPLAY.format(log=str(logged), video=str(video))
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 3, proc.stderr
    assert proc.stderr.startswith(f"error: {video}: the video was not written whole (")
    assert proc.stderr.count("\n") == 1


@pytest.mark.parametrize("command", ["robocup97.match.replay", "robocup97.match", "robocup97.tournament"])
def test_a_bad_option_is_one_line(command):
    proc = subprocess.run(
        [sys.executable, "-m", command, "x", "--no-such-option"], capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 2
    assert proc.stderr.startswith(f"error: python -m {command}: ") and proc.stderr.count("\n") == 1, (
        proc.stderr
    )
    assert "--no-such-option" in proc.stderr and proc.stdout == ""
