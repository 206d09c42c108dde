"""Functions the isolation tests run in a match process (importable there by name)."""

from __future__ import annotations

import os

from robocup97.match import isolate

ACT = isolate.DOING.index("act()")


def boom() -> None:
    raise ArithmeticError("no such number")


def exit_while_acting(side: int, code: int) -> None:
    isolate.marker().enter(side, ACT, 10.0)
    os._exit(code)


def hang_while_acting(side: int, limit_s: float) -> None:
    isolate.marker().enter(side, ACT, limit_s)
    sum(range(10**15))  # one C call: no signal handler runs inside it


def exit_while_nobody_acts() -> None:
    os._exit(0)
