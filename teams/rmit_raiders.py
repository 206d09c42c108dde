"""RMIT Raiders (Melbourne, RoboCup-97): omnidirectional drive, enthusiastic chaos.

Known (``shared/design/FACTS.md``, opponents): five autonomous robots (so on-board
vision: ``ONBOARD``); the Engineering Challenge Award for a novel omnidirectional drive
(``HOLONOMIC``); 1997-era play was chaotic, robots "headed off in the wrong direction,
kicked own goals"; their first match win came in 1999. They lost 0-1 to the Trackies.

Ours (assumptions): the tactics below. Four *swarmers* make for the ball by the
straightest path (a holonomic robot needs no turning to move), pushing it whichever way
they arrive, and now and then lose the plot and wander off in a random direction for a
while (``confusion``); a holonomic line keeper (looking through a mirror, like every
goalie here) guards the goal.
"""

from __future__ import annotations

import dataclasses
import math

from robocup97_teams._skills import (
    Brain,
    BrainTeam,
    HolonomicKeeper,
    KeeperSettings,
    View,
    bearing,
    check_setting,
    clip,
    distance,
    holonomic,
)

from robocup97.field import ATTACKER, STEP_SECONDS, Drive, Role, VisionLink
from robocup97.lineup import Lineup

#: An omnidirectional-drive robot with an on-board camera (body numbers as the attacker's, L).
OMNI_ROBOT = dataclasses.replace(ATTACKER, drive=Drive.HOLONOMIC, vision=VisionLink.ONBOARD)
OMNI_KEEPER = dataclasses.replace(OMNI_ROBOT, role=Role.GOALIE)
#: The keeper follows the ball less and never predicts a shot (a simpler keeper than UTTORI's).
RMIT_KEEPER = KeeperSettings(follow=0.5, predict_speed=math.inf, speed=0.7)


class Swarmer(Brain):
    """Straight at the ball, turning to keep it in view; spin when it is lost. With
    ``confusion`` episodes per minute it wanders off in a random direction for
    ``confusion_seconds``."""

    def __init__(self, speed: float, confusion: float, confusion_seconds: float) -> None:
        super().__init__()
        self.speed = speed
        self.p_confused = confusion / 60.0 * STEP_SECONDS
        self.confused_steps = max(1, round(confusion_seconds / STEP_SECONDS))
        self.rng = None
        self.confused, self.wander = 0, (0.0, 0.0, 0.0)
        self._draws, self._next = None, 0

    def reset(self, rng: object) -> None:
        super().reset(rng)
        self.rng = rng
        self.confused, self.wander = 0, (0.0, 0.0, 0.0)
        self._draws, self._next = None, 0

    def _uniform(self) -> float:
        # Draw in blocks: one numpy call per 1024 frames instead of one per frame.
        if self._draws is None or self._next >= len(self._draws):
            self._draws, self._next = self.rng.random(1024).tolist(), 0
        self._next += 1
        return self._draws[self._next - 1]

    def decide(self, view: View, info: dict) -> tuple[float, float, float]:
        if self.confused > 0:
            self.confused -= 1
            return self.wander
        if self._uniform() < self.p_confused:
            angle = 2.0 * math.pi * self._uniform()
            self.confused = self.confused_steps
            self.wander = holonomic(math.cos(angle) * self.speed, math.sin(angle) * self.speed, 0.0)
            return self.wander
        ball = view.ball
        if ball is None:
            return holonomic(0.0, 0.0, 0.8)
        d = distance(ball) or 1.0
        return holonomic(ball[0] / d * self.speed, ball[1] / d * self.speed, clip(2.0 * bearing(ball)))


class RmitRaiders(BrainTeam):
    """Robot 0 a holonomic line keeper, robots 1-4 swarmers.

    Strength settings: ``speed`` (fraction of top speed), ``confusion`` (wander episodes
    per robot per minute), ``confusion_seconds``, ``keeper`` (:class:`KeeperSettings`),
    ``think_every``.
    """

    name = "RMIT Raiders"
    colours = ((0, 51, 153), (230, 0, 0))

    def __init__(
        self,
        speed: float = 0.9,
        confusion: float = 2.0,
        confusion_seconds: float = 2.0,
        keeper: KeeperSettings = RMIT_KEEPER,
        think_every: int = 1,
    ) -> None:
        check_setting(self.name, "speed", speed, 0.05, 1.0)
        check_setting(self.name, "confusion", confusion, 0.0, 60.0)
        check_setting(self.name, "confusion_seconds", confusion_seconds, STEP_SECONDS, 60.0)
        self.speed, self.confusion, self.confusion_seconds, self.keeper = (
            speed,
            confusion,
            confusion_seconds,
            keeper,
        )
        super().__init__(think_every)

    def lineup(self) -> Lineup:
        return Lineup(self.name, (OMNI_KEEPER,) + (OMNI_ROBOT,) * 4, (self.observation,) * 5)

    def make_brains(self) -> list[Brain]:
        return [
            HolonomicKeeper(OMNI_KEEPER, self.keeper),
            *(Swarmer(self.speed, self.confusion, self.confusion_seconds) for _ in range(4)),
        ]
