"""The supervised match process: team code runs in a child process that the parent watches and kills.

A team is never trusted (as in chess-engine tournament runners and rcssserver): it may
call ``sys.exit`` or ``os._exit``, crash the interpreter, catch every exception in a loop,
hang inside C code, turn off the alarm timer or change the working folder. So a match is
played in a :class:`MatchProcess`, a child started with :mod:`subprocess` (no
``multiprocessing`` start method: no resource tracker, and it works inside daemonic Dask
workers), in a session of its own (Ctrl-C at the terminal reaches the parent only) and,
on Linux, bound to its parent by ``PR_SET_PDEATHSIG`` (a parent killed with SIGKILL leaves
no child behind; elsewhere the child ends when its pipe closes). One child plays match
after match, so its imports and compiled kernels are loaded once; a child that died or
was killed is replaced before the next match.

The *marker*: before the child calls a team's code (loading, ``lineup``, ``reset``,
``act``, ``close``) the match loop writes into a small shared-memory block which side is
acting, what it is doing, the time it may take and a sequence number (the heartbeat);
it also writes the step and the score each step. The parent's watchdog (:meth:`poll`,
not an in-process alarm a team can disable) kills a child whose heartbeat has not moved
for longer than the acting side's limit plus :data:`GRACE_S`; when a child dies or is
killed, the marker names the culprit and what it was doing. A team's code shares the
child with the opponent's, so a team that writes into the block itself could frame the
other side: the marker protects against accidents and bugs, not against a team written
to cheat (that needs a process per team).

Results come back over a pipe of their own (team code printing to stdout cannot garble
them): ``("ok", value)``, ``("raised", exception)``, and ``("teams", names)`` once both
teams are built.
"""

from __future__ import annotations

import contextlib
import ctypes
import mmap
import os
import pickle
import signal
import subprocess
import sys
import tempfile
import threading
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from multiprocessing.connection import Connection, Pipe
from typing import Any

#: Seconds a child may stay silent past its acting side's limit before it is killed (the
#: child's own clock judges first: this covers only teams that stop the child itself).
GRACE_S = 0.5
#: How often the parent looks at its children (s).
POLL_S = 0.05
#: Seconds a team may take to load (import, build) and for ``lineup``/``reset``/``close``:
#: generous, as a team may compile its kernels there on a clean clone of a busy machine.
SETUP_LIMIT_S = 300.0
#: Seconds without a heartbeat while no team is acting (the simulator itself; a clean
#: clone compiles its kernels during the first match, which takes a minute or two).
ENGINE_LIMIT_S = 600.0
#: What the acting side does, as stored in the block.
DOING = ("nothing", "loading", "lineup()", "reset()", "act()", "close()")
_SEQ, _SIDE, _DOING, _STEP, _HOME_GOALS, _AWAY_GOALS, _LIMIT = range(7)
_BLOCK_BYTES = 8 * 8
_SIDES = ("home", "away")
#: The child's program (not ``-m``: this module must be imported once, under its own name).
_CHILD_MAIN = "import sys; from robocup97.match.isolate import _serve; _serve(*map(int, sys.argv[1:4]))"


class Marker:
    """The child's side of the block: who is acting. The no-op default (in-process play) marks nothing."""

    #: Exceptions from team code that are the team's fault. In-process, KeyboardInterrupt is the
    #: user's Ctrl-C; in a match process (a session of its own) only a team can raise it.
    team_faults: tuple[type[BaseException], ...] = (Exception, SystemExit)

    def enter(self, side: int, doing: int, limit_s: float) -> None:
        """Side ``side`` (0 home, 1 away) starts ``DOING[doing]``, allowed ``limit_s`` seconds."""

    def leave(self) -> None:
        """No team is acting (the simulator is)."""

    def step(self, step: int, home_goals: int, away_goals: int) -> None:
        """A step was played."""

    def teams(self, home: str, away: str) -> None:
        """Both teams are built: their own names."""


#: The marker of this process: the no-op one unless this is a match process.
NO_MARKER = Marker()
_marker: Marker = NO_MARKER


def marker() -> Marker:
    """This process's marker (the match loop reads it once per match)."""
    return _marker


class _BlockMarker(Marker):
    team_faults = (Exception, SystemExit, KeyboardInterrupt)

    def __init__(self, block: mmap.mmap, conn: Connection) -> None:
        self.words = memoryview(block).cast("q")
        self.limits = memoryview(block).cast("d")
        self.conn = conn

    def enter(self, side: int, doing: int, limit_s: float) -> None:
        words = self.words
        self.limits[_LIMIT] = limit_s
        words[_DOING] = doing
        words[_SIDE] = side + 1
        words[_SEQ] += 1

    def leave(self) -> None:
        words = self.words
        words[_SIDE] = 0
        words[_SEQ] += 1

    def step(self, step: int, home_goals: int, away_goals: int) -> None:
        words = self.words
        words[_STEP] = step
        words[_HOME_GOALS] = home_goals
        words[_AWAY_GOALS] = away_goals

    def teams(self, home: str, away: str) -> None:
        self.conn.send(("teams", (home, away)))

    def clear(self) -> None:
        for k in range(_BLOCK_BYTES // 8):
            self.words[k] = 0


@dataclass(frozen=True)
class Death:
    """How a match process ended a call it never returned from."""

    #: "home", "away" or None (no team was acting: the simulator, or something outside any team call).
    side: str | None
    #: What that side was doing (``DOING``).
    doing: str
    #: True: the watchdog killed it for hanging; False: it died by itself.
    hung: bool
    #: The exit status (>= 0) or minus the signal number, as :class:`subprocess.Popen` reports it.
    returncode: int | None
    step: int
    score: tuple[int, int]
    #: The teams' own names, if both were built before.
    names: tuple[str, str] | None
    #: Seconds the culprit had been silent when killed (0 for a crash).
    silent_s: float = 0.0

    def how(self) -> str:
        """``"exited with status 3"``, ``"was killed by SIGSEGV"``, ``"hung"``..."""
        if self.hung:
            return f"stopped answering for {self.silent_s:.1f} s and was killed"
        code = self.returncode
        if code is None:
            return "ended"
        if code < 0:
            try:
                return f"was killed by {signal.Signals(-code).name}"
            except ValueError:
                return f"was killed by signal {-code}"
        return f"exited with status {code}"


def adopt() -> MatchProcess:
    """This thread's match process of :func:`call` (it has loaded what was checked there), handed
    over to the caller to supervise; a new one if there is none."""
    proc: MatchProcess | None = getattr(_local, "proc", None)
    _local.proc = None
    return proc if proc is not None and proc.alive and not proc.busy else MatchProcess()


def release() -> None:
    """Stop this thread's match process of :func:`call`, if any."""
    proc: MatchProcess | None = getattr(_local, "proc", None)
    _local.proc = None
    if proc is not None:
        proc.close()


class ChildDied(Exception):
    """A supervised call never returned: its match process died or was killed; ``death`` says how."""

    def __init__(self, death: Death) -> None:
        self.death = death
        if death.side is None:
            text = (
                f"the match process {death.how()} outside any team's code (at step {death.step}): "
                "a crash in the simulator or a native library, or a kill from outside"
            )
        else:
            text = f"the match process {death.how()} while the {death.side} team was in {death.doing}"
        super().__init__(text)


class MatchProcess:
    """A supervised child that runs picklable calls (:meth:`submit`, :meth:`poll`) one at a time."""

    def __init__(self) -> None:
        self._block_file = tempfile.TemporaryFile()  # noqa: SIM115 - lives as long as the child; unlinked at once: nothing to clean up
        self._block_file.truncate(_BLOCK_BYTES)
        self.block = mmap.mmap(self._block_file.fileno(), _BLOCK_BYTES)
        self._words = memoryview(self.block).cast("q")
        self._limits = memoryview(self.block).cast("d")
        parent_end, child_end = Pipe()
        fds = (self._block_file.fileno(), child_end.fileno())
        self.proc = subprocess.Popen(
            [sys.executable, "-c", _CHILD_MAIN, *map(str, fds), str(os.getpid())],
            stdin=subprocess.DEVNULL,
            pass_fds=fds,
            start_new_session=True,  # Ctrl-C at the terminal is the parent's to handle
        )
        child_end.close()
        self.conn = parent_end
        self.conn.send(list(sys.path))  # what the parent can import, the child can unpickle
        self.busy = False
        self.names: tuple[str, str] | None = None
        self._seen: tuple[int, float] = (0, 0.0)

    def submit(self, fn: Callable[..., Any], *args: Any) -> None:
        """Start ``fn(*args)`` in the child (both picklable by reference)."""
        if self.busy:
            raise RuntimeError("MatchProcess.submit: the previous call has not finished")
        payload = pickle.dumps((fn, args))  # a pickling error is raised here, in the caller
        self._words[_SEQ] = self._words[_SIDE] = self._words[_STEP] = 0
        self._words[_HOME_GOALS] = self._words[_AWAY_GOALS] = 0
        self.names = None
        self._seen = (0, time.monotonic())
        self.conn.send_bytes(payload)
        self.busy = True

    def poll(self) -> tuple[str, Any] | None:
        """The finished call's ``("ok", value)`` or ``("raised", exception)``, ``("died", Death)``
        after a death or a kill, or None while it runs. Never blocks for long."""
        try:
            while self.conn.poll():
                kind, value = self.conn.recv()
                if kind == "teams":
                    self.names = value
                    continue
                self.busy = False
                return kind, value
        except (EOFError, OSError):
            return "died", self._death(hung=False)
        except Exception as exc:  # an answer this process cannot unpickle (a class it cannot import)
            self.busy = False
            return "raised", RuntimeError(f"the match process's answer cannot be read here: {exc!r}")
        now = time.monotonic()
        seq = self._words[_SEQ]
        if seq != self._seen[0]:
            self._seen = (seq, now)
            return None
        side = self._words[_SIDE]
        limit = self._limits[_LIMIT] if side else ENGINE_LIMIT_S
        silent = now - self._seen[1]
        if silent > limit + GRACE_S:
            return "died", self._death(hung=True, silent_s=silent)
        if self.proc.poll() is not None:  # died with its pipe still open (cannot be, but cheap to see)
            return "died", self._death(hung=False)
        return None

    def _death(self, hung: bool, silent_s: float = 0.0) -> Death:
        words = self._words
        side, doing = int(words[_SIDE]), int(words[_DOING])
        step, score = int(words[_STEP]), (int(words[_HOME_GOALS]), int(words[_AWAY_GOALS]))
        self.kill()
        self.busy = False
        return Death(
            side=_SIDES[side - 1] if side in (1, 2) else None,
            doing=DOING[doing] if side and 0 <= doing < len(DOING) else DOING[0],
            hung=hung,
            returncode=None if hung else self.proc.returncode,
            step=step,
            score=score,
            names=self.names,
            silent_s=silent_s,
        )

    @property
    def alive(self) -> bool:
        return self.proc.poll() is None

    def kill(self) -> None:
        """Kill the child now and reap it."""
        with contextlib.suppress(ProcessLookupError):
            self.proc.kill()
        self.proc.wait()
        self.conn.close()

    def close(self) -> None:
        """Stop the child (it is idle: closing its pipe ends it; a busy one is killed)."""
        if self.busy or self.proc.poll() is not None:
            self.kill()
        else:
            self.conn.close()
            try:
                self.proc.wait(timeout=2.0)
            except subprocess.TimeoutExpired:
                self.kill()
        self._words.release()
        self._limits.release()
        self.block.close()
        self._block_file.close()


_local = threading.local()


def call(fn: Callable[..., Any], *args: Any) -> Any:
    """``fn(*args)`` in this thread's match process (started on first use, replaced after a death).

    Returns its value or raises its exception; a death raises :class:`ChildDied` carrying
    the :class:`Death`. Blocks until done; Ctrl-C (KeyboardInterrupt) kills the child.
    """
    proc: MatchProcess | None = getattr(_local, "proc", None)
    if proc is None or not proc.alive:
        proc = _local.proc = MatchProcess()
    proc.submit(fn, *args)
    try:
        while (out := proc.poll()) is None:
            proc.conn.poll(POLL_S)
    except BaseException:
        _local.proc = None
        proc.close()  # busy: killed
        raise
    kind, value = out
    if kind == "ok":
        return value
    if kind == "died":
        _local.proc = None
        proc.close()
        raise ChildDied(value)
    raise value


# --- the child ------------------------------------------------------------------------------------


def _die_with_parent(parent_pid: int) -> None:
    """Linux: be killed when the parent dies (SIGKILL included); then check it had not already."""
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(1, signal.SIGKILL, 0, 0, 0)  # PR_SET_PDEATHSIG = 1
    if os.getppid() != parent_pid:
        os._exit(0)


def _serve(block_fd: int, conn_fd: int, parent_pid: int) -> None:
    global _marker
    _die_with_parent(parent_pid)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # a session of its own; the parent stops it
    conn = Connection(conn_fd)
    sys.path[:] = conn.recv()
    block = mmap.mmap(block_fd, _BLOCK_BYTES)
    mark = _BlockMarker(block, conn)
    _marker = mark
    home = os.getcwd()
    while True:
        try:
            fn, args = pickle.loads(conn.recv_bytes())
        except EOFError:  # the parent is done with us (or gone)
            return
        try:
            out: tuple[str, Any] = ("ok", fn(*args))
        except BaseException as exc:  # everything goes back to the parent
            out = ("raised", exc)
        mark.leave()
        with contextlib.suppress(OSError):
            os.chdir(home)  # a team may have moved us
        try:
            conn.send(out)
        except Exception:  # an unpicklable value or exception: send its text
            conn.send(("raised", RuntimeError("".join(traceback.format_exception(out[1])))))
