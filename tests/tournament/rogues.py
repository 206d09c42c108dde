"""Teams that try to take a tournament down, loaded by file path like a user's team.

Each plays like ``Wanderers`` until step :data:`AT`, then does one thing a team must
never get away with. :func:`short_bank_play` plays a task with a 0.3 s overage bank, so
that the hangs are judged in well under a second.
"""

from __future__ import annotations

import ctypes
import functools
import os
import signal
import sys

from wanderers import Wanderers

from robocup97.tournament.task import play_match_default

#: The step at which each rogue misbehaves.
AT = 5


class _Rogue(Wanderers):
    def act(self, observations, infos):
        if infos[0]["step"] >= AT:
            if os.environ.get("ROGUE_FLAG"):  # tell a test the misbehaviour has begun
                open(os.environ["ROGUE_FLAG"], "w").close()
            self.misbehave()
        return super().act(observations, infos)

    def misbehave(self) -> None:
        raise NotImplementedError


class Exits(_Rogue):
    name = "Exits"

    def misbehave(self):
        sys.exit(2)


class HardExits(_Rogue):
    name = "HardExits"

    def misbehave(self):
        os._exit(3)


class Interrupts(_Rogue):
    name = "Interrupts"

    def misbehave(self):
        raise KeyboardInterrupt


class Segfaults(_Rogue):
    name = "Segfaults"

    def misbehave(self):
        ctypes.string_at(0)  # reads address 0: SIGSEGV


class Stubborn(_Rogue):
    """Swallows everything, the watchdog's interrupt included, and SIGTERM too."""

    name = "Stubborn"

    def misbehave(self):
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
        while True:
            try:
                while True:
                    pass
            except BaseException:  # swallowing everything is the point of this team
                continue


class Loops(_Rogue):
    """A plain endless loop in Python."""

    name = "Loops"

    def misbehave(self):
        while True:
            pass


class HangsInC(_Rogue):
    """A loop inside one C call: no Python signal handler runs until it returns."""

    name = "HangsInC"

    def misbehave(self):
        sum(range(10**15))


class StopsTheAlarm(_Rogue):
    """Turns off the interval timer the in-process watchdog relies on, then loops."""

    name = "StopsTheAlarm"

    def misbehave(self):
        signal.setitimer(signal.ITIMER_REAL, 0.0, 0.0)
        signal.signal(signal.SIGALRM, signal.SIG_IGN)
        while True:
            pass


class MovesAway(_Rogue):
    """Changes the working folder (relative results paths must not follow it), then plays on."""

    name = "MovesAway"

    def misbehave(self):
        os.chdir("/")


#: Play a task with the match room and a 0.3 s overage bank (hangs judged fast).
short_bank_play = functools.partial(play_match_default, overage_s=0.3)
