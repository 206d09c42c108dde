"""Errors raised at the simulator's boundaries, each naming the thing and the expected form."""

from __future__ import annotations

from typing import Any


class ActionError(ValueError):
    """An action that the env refuses: outside its robot's space, of a wrong type, or missing.

    ``agent`` names the robot (or the unknown key) and ``value`` is what was given.
    """

    def __init__(self, agent: str, value: Any, expected: str) -> None:
        self.agent, self.value, self.expected = agent, value, expected
        super().__init__(f"action for robot {agent!r} is {value!r}; expected {expected}")
