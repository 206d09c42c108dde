"""Replays: re-simulate a match from its log, check it step by step, and film it.

``python -m robocup97.match.replay LOG`` reads a :class:`robocup97.match.MatchLog` (written
by ``python -m robocup97.tournament --out DIR --logs`` into ``DIR/logs/``), rebuilds
the match's env from the log's configuration, resets it with the log's seed and plays
the logged actions, comparing ``env.state_hash()`` with the logged hash after the reset
and after every step. No team code runs: the log alone is the match (pymunk snapshots
are not exact, so a replay re-simulates rather than restores). The first step whose
hash differs is reported and the command exits with status 1: a tampered log, or a
replay on versions that simulate differently (the log records the versions it was
made with, and a mismatch is reported beside a failure).

``--video OUT.mp4`` also writes the top-down view (the env's ``rgb_array`` render, with
the robots' camera views after noise beside it when their observation mode renders
them), with the teams, score and clock drawn on it and a robot whose camera frame the
link corrupted that step marked, with OpenCV's ``VideoWriter``.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from robocup97.errors import OneLineParser, describe
from robocup97.field import STEP_SECONDS
from robocup97.match import MatchLog, MatchLogError, package_versions

#: FourCC of the MP4 video codec (MPEG-4 part 2: in every OpenCV build, no extra codecs needed).
VIDEO_FOURCC = "mp4v"
#: Video frames per second of match time (the 1997 control rate is 30 frames a second).
MATCH_FPS = round(1.0 / STEP_SECONDS)
#: Colour (RGB) of the "link dropout" marks.
DROPOUT_RGB = (255, 60, 60)


@dataclass
class ReplayReport:
    """What a replay found. ``ok`` when every logged hash matched."""

    path: str
    steps: int
    checked: int = 0
    #: First step whose hash differs (-1: the hash after reset), or None.
    diverged_at: int | None = None
    expected: str | None = None
    got: str | None = None
    #: Package versions of the log that differ from this installation: name -> (log, here).
    version_changes: dict[str, tuple[str, str]] = field(default_factory=dict)
    score: dict[str, int] = field(default_factory=dict)
    video: str | None = None
    frames_written: int = 0

    @property
    def ok(self) -> bool:
        return self.diverged_at is None

    def describe(self) -> str:
        if self.ok:
            text = (
                f"{self.path}: OK, {self.checked} state hashes match ({self.steps} steps); score {self.score}"
            )
        else:
            where = "after reset" if self.diverged_at == -1 else f"after step {self.diverged_at}"
            text = (
                f"{self.path}: DIVERGED {where}: logged hash {self.expected}, re-simulated {self.got} "
                f"({self.checked} hashes matched before)"
            )
        if self.version_changes:
            diffs = ", ".join(f"{k} {a} -> {b}" for k, (a, b) in sorted(self.version_changes.items()))
            text += f"\n  note: made with other package versions: {diffs}"
        if self.video:
            text += f"\n  video: {self.video} ({self.frames_written} frames)"
        return text


class _VideoOut:
    """An MP4 writer of RGB frames of one fixed size (smaller frames are padded, larger cropped)."""

    def __init__(self, path: str | Path, fps: float) -> None:
        self.path, self.fps = str(path), fps
        self.writer: Any = None
        self.size: tuple[int, int] | None = None
        self.frames = 0

    def write(self, rgb: np.ndarray) -> None:
        import cv2

        if self.writer is None:
            # Its write failures are judged in close(), in one line: not OpenCV's warning per frame.
            self._log_level = cv2.utils.logging.getLogLevel()
            cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_ERROR)
            h, w = rgb.shape[:2]
            self.size = (w - w % 2, h - h % 2)  # even sizes: what MPEG-4 encoders want
            self.writer = cv2.VideoWriter(
                self.path, cv2.VideoWriter_fourcc(*VIDEO_FOURCC), self.fps, self.size
            )
            if not self.writer.isOpened():
                raise OSError(f"OpenCV could not open {self.path!r} for writing ({VIDEO_FOURCC!r} MP4)")
        w, h = self.size
        frame = np.zeros((h, w, 3), dtype=np.uint8)
        fh, fw = min(h, rgb.shape[0]), min(w, rgb.shape[1])
        frame[:fh, :fw] = rgb[:fh, :fw]
        self.writer.write(cv2.cvtColor(frame, cv2.COLOR_RGB2BGR))
        self.frames += 1

    def close(self) -> None:
        """Finish the file and read it back: OpenCV's writer reports no write error (a full
        disk leaves a short or empty file), so a video that does not hold every frame raises."""
        if self.writer is None:
            return
        import cv2

        self.writer.release()
        self.writer = None
        cv2.utils.logging.setLogLevel(self._log_level)
        readable = 0
        if _mp4_whole(self.path):  # (FFmpeg complains aloud about a file cut short: look first)
            cap = cv2.VideoCapture(self.path)
            try:
                readable = int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) if cap.isOpened() else 0
            finally:
                cap.release()
        if readable != self.frames:
            raise VideoNotWritten(
                f"{self.path}: the video was not written whole ({readable} of {self.frames} frames can be "
                "read back; a full disk?)"
            )


def _mp4_whole(path: str) -> bool:
    """Whether an MP4 file's top-level boxes (4-byte size, 4-byte type) fill it exactly and
    include the ``moov`` index, which the writer adds last."""
    try:
        with open(path, "rb") as fh:
            size, at, kinds = os.fstat(fh.fileno()).st_size, 0, set()
            while at < size:
                fh.seek(at)
                head = fh.read(16)
                if len(head) < 8:
                    return False
                box, kind = int.from_bytes(head[:4], "big"), head[4:8]
                if box == 1 and len(head) == 16:  # a 64-bit size follows the type
                    box = int.from_bytes(head[8:16], "big")
                if box < 8:
                    return False
                kinds.add(kind)
                at += box
    except OSError:
        return False
    return at == size and b"moov" in kinds


class VideoNotWritten(OSError):
    """The replay's video could not be written whole."""


def annotate(
    frame: np.ndarray, log: MatchLog, step: int, score: dict[str, int], corrupted: Sequence[str]
) -> np.ndarray:
    """Draw the team names, score, clock and the link-dropout marks on a rendered frame."""
    import cv2

    out = np.ascontiguousarray(frame)
    c = log.config
    minutes, seconds = divmod(int(step * STEP_SECONDS), 60)
    text = (
        f"{c.get('home_team', 'home')} {score['home']} - {score['away']} {c.get('away_team', 'away')}"
        f"   {minutes:02d}:{seconds:02d}"
    )
    h = out.shape[0]
    cv2.rectangle(out, (0, h - 26), (out.shape[1], h), (0, 0, 0), -1)
    cv2.putText(out, text, (8, h - 8), cv2.FONT_HERSHEY_SIMPLEX, 0.55, (255, 255, 255), 1, cv2.LINE_AA)
    if corrupted:
        drop = "link dropout: " + " ".join(corrupted)
        cv2.putText(
            out, drop, (out.shape[1] // 2, h - 8), cv2.FONT_HERSHEY_SIMPLEX, 0.5, DROPOUT_RGB, 1, cv2.LINE_AA
        )
    return out


def replay(
    log: MatchLog | str | Path,
    *,
    video: str | Path | None = None,
    fps: float = MATCH_FPS,
    every: int = 1,
    stop_at_divergence: bool = True,
    progress: Callable[[int, int], None] | None = None,
) -> ReplayReport:
    """Re-simulate ``log`` (a :class:`MatchLog` or its file) and check every state hash.

    ``video``: an ``.mp4`` path to film the replay; ``every``: film every n-th step (with
    ``fps`` frames per second of video). ``stop_at_divergence``: stop at the first hash
    that differs (the rest of a diverged replay means nothing).
    """
    path = str(log) if not isinstance(log, MatchLog) else "<log>"
    if isinstance(every, bool) or not isinstance(every, int) or every < 1:
        raise ValueError(f"every must be an integer >= 1, got {every!r}")
    if not (isinstance(fps, int | float) and fps > 0):
        raise ValueError(f"fps must be a number > 0, got {fps!r}")
    if isinstance(log, MatchLog):
        log.check(path)
    else:
        log = MatchLog.load(log)  # MatchLogError (a ValueError) naming the file if it is not a whole log
    here = package_versions()
    report = ReplayReport(
        path,
        log.steps,
        version_changes={k: (v, here.get(k, "absent")) for k, v in log.versions.items() if here.get(k) != v},
    )
    try:
        env = log.make_env(render_mode="rgb_array" if video is not None else None)
    except ValueError as exc:  # a configuration this version cannot build
        raise MatchLogError(path, f"its configuration cannot be played ({describe(exc)})") from exc
    out = _VideoOut(video, fps) if video is not None else None
    try:
        _, infos = env.reset(seed=log.seed)
        if not _check(report, -1, log.hashes[0], env.state_hash()) and stop_at_divergence:
            return report
        if out is not None:
            out.write(annotate(env.render(), log, 0, env.score, []))
        for k in range(log.steps):
            try:
                _, _, _, _, infos = env.step(log.actions(k))
            except ValueError as exc:  # an action the env refuses
                raise MatchLogError(path, f"step {k}: {describe(exc)}") from exc
            if not _check(report, k, log.hashes[k + 1], env.state_hash()) and stop_at_divergence:
                break
            if out is not None and (k + 1) % every == 0:
                corrupted = [a for a, info in infos.items() if info.get("frame_corrupted", False)]
                out.write(annotate(env.render(), log, k + 1, env.score, corrupted))
            if progress is not None and (k + 1) % 300 == 0:
                progress(k + 1, log.steps)
        report.score = dict(env.score)
    finally:
        env.close()
        if out is not None:
            out.close()
            report.video, report.frames_written = out.path, out.frames
    return report


def _check(report: ReplayReport, step: int, expected: str, got: str) -> bool:
    if expected == got:
        report.checked += 1
        return True
    if report.diverged_at is None:
        report.diverged_at, report.expected, report.got = step, expected, got
    return False


def main(argv: Sequence[str] | None = None) -> int:
    p = OneLineParser(
        prog="python -m robocup97.match.replay",
        description="Re-simulate a match log, check every per-step state hash, optionally write an MP4.",
        epilog="Exit status: 0 every hash matched, 1 the replay diverged (tampered log or other versions), "
        "2 the log could not be read (missing, damaged, truncated, another format) or a bad option, "
        "3 the video could not be written whole (a full disk), 130 interrupted.",
    )
    p.add_argument("log", help="a match log (.npz) written by the tournament's --logs or MatchLog.save")
    p.add_argument("--video", metavar="OUT.mp4", help="write the replay as an MP4 video (OpenCV, 'mp4v')")
    p.add_argument("--every", type=int, default=1, metavar="N", help="film every N-th step (default: 1)")
    p.add_argument(
        "--fps", type=float, default=MATCH_FPS, help="video frames per second (default: %(default)s)"
    )
    p.add_argument("--keep-going", action="store_true", help="play on after a divergence (to film it anyway)")
    args = p.parse_args(argv)
    try:
        report = replay(
            args.log, video=args.video, fps=args.fps, every=args.every, stop_at_divergence=not args.keep_going
        )
    except VideoNotWritten as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 3
    except (OSError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    print(report.describe())
    return 0 if report.ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
