"""Measure a robot's steady speed under one command in the full physics (for the drive tables)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

import robocup97
from robocup97.field import ATTACKER, CAR, Drive
from robocup97.lineup import Lineup
from robocup97.world.drive import PWS_STOP

HOLONOMIC = dataclasses.replace(CAR, drive=Drive.HOLONOMIC)


def steady(command, holonomic: bool = False, robot: int = 4) -> tuple[float, float, float]:
    """(forward m/s, leftward m/s, turn rad/s) of home robot ``robot`` in its own frame, after
    0.5 s of ``command`` (others stopped), averaged over the next 0.3 s (truth velocities)."""
    body = HOLONOMIC if holonomic else ATTACKER
    lineup = Lineup("probe", (body,) * 5, ("truth",) * 5)
    env = robocup97.parallel_env(home=lineup, away=lineup)
    obs, _ = env.reset(seed=0)
    stop = np.zeros(3, np.float32) if holonomic else PWS_STOP
    actions = {a: stop for a in env.agents}
    actions[f"home_{robot}"] = np.asarray(command, np.float32) if holonomic else command
    samples = []
    for step in range(24):
        obs, *_ = env.step(actions)
        if step >= 15:
            _, _, c, s, vx, vy, omega = obs[f"home_{robot}"][:7].tolist()
            samples.append((c * vx + s * vy, -s * vx + c * vy, omega))
    env.close()
    forward, leftward, turn = np.mean(samples, axis=0).tolist()
    return forward, leftward, turn


if __name__ == "__main__":
    from robocup97.world.drive import PWS_PRIMITIVE_NAMES, PWS_PRIMITIVES

    for k in range(9):
        print(k, PWS_PRIMITIVE_NAMES[k], PWS_PRIMITIVES[k], [round(v, 3) for v in steady(k)])
    for cmd in ((1, 0, 0), (0, 1, 0), (1, 1, 0), (0, 0, 1), (0, 0, -1)):
        print(cmd, [round(v, 3) for v in steady(cmd, holonomic=True)], math.hypot(*steady(cmd, True)[:2]))
