"""Errors raised at the simulator's boundaries, each naming the thing and the expected form."""

from __future__ import annotations

import argparse
from typing import Any, NoReturn


class ActionError(ValueError):
    """An action that the env refuses: outside its robot's space, of a wrong type, or missing.

    ``agent`` names the robot (or the unknown key) and ``value`` is what was given.
    """

    def __init__(self, agent: str, value: Any, expected: str) -> None:
        self.agent, self.value, self.expected = agent, value, expected
        super().__init__(f"action for robot {agent!r} is {value!r}; expected {expected}")


def describe(exc: BaseException) -> str:
    """An error's kind and message on one line, for a one-line message:
    ``"PermissionError: Permission denied"``, ``"zipfile.BadZipFile: File is not a zip file"``."""
    kind = type(exc).__name__
    if type(exc).__module__ != "builtins":
        kind = f"{type(exc).__module__}.{kind}"
    text = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
    text = " ".join(str(text).split())
    return f"{kind}: {text}" if text else kind


class OneLineParser(argparse.ArgumentParser):
    """An :class:`argparse.ArgumentParser` whose errors are one line, ``error: ...`` (exit 2),
    like every other failure of the commands, instead of the usage block and the error."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"error: {self.prog}: {message} (see --help)\n")
