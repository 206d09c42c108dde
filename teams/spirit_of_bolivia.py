"""The Spirit of Bolivia (RoboCup-97): minimal reactive control.

Known (``shared/design/FACTS.md``, opponents, **L**): believed to be a USC-related team
built on minimal reactive control: a few simple behaviours, little state. It beat the
Trackies 1-0 in an exhibition match.

Ours (assumptions): PWS trucks with an on-board wide-lens camera, like USC's (the
goalkeeper, like every goalie here, looks through a mirror); the three
reflexes below, with no memory at all from one frame to the next.
"""

from __future__ import annotations

import dataclasses
import math

from robocup97_teams._skills import (
    Brain,
    BrainTeam,
    View,
    check_setting,
    pws_primitive,
    steer_pws,
)

from robocup97.field import ATTACKER, Role, VisionLink
from robocup97.lineup import Lineup
from robocup97.world.drive import PWS_STOP

ROBOT = dataclasses.replace(ATTACKER, vision=VisionLink.ONBOARD)
KEEPER = dataclasses.replace(ROBOT, role=Role.GOALIE)


class Reflexes(Brain):
    """Three reflexes, first match wins, nothing remembered:

    1. a ball in view (nearer than ``reach`` m) -> drive at it;
    2. a robot close ahead (``bump`` m, within 30 degrees) -> back away turning;
    3. otherwise -> spin on the spot (always the same way).
    """

    def __init__(self, reach: float, aim_cone: float, bump: float = 0.45) -> None:
        super().__init__()
        self.reach2, self.aim_cone, self.bump = reach * reach, aim_cone, bump

    def decide(self, view: View, info: dict) -> int:
        ball = view.ball
        if ball is not None and ball[0] * ball[0] + ball[1] * ball[1] < self.reach2:
            return pws_primitive(*steer_pws(ball, self.aim_cone))
        other = view.robot
        if other is not None and 0 < other[0] < self.bump and abs(other[1]) < 0.6 * other[0]:
            return pws_primitive(-1.0, 0.5)
        if ball is not None:  # seen but beyond reach (the goalkeeper): face it
            return (
                pws_primitive(0.0, 1.0 if ball[1] > 0 else -1.0) if abs(ball[1]) > 0.3 * ball[0] else PWS_STOP
            )
        return pws_primitive(0.0, -1.0)


class SpiritOfBolivia(BrainTeam):
    """Five copies of :class:`Reflexes`; robot 0 only chases balls within ``keeper_reach``.

    Strength settings: ``keeper_reach`` (m), ``aim_cone`` (rad), ``think_every``.
    """

    name = "The Spirit of Bolivia"
    colours = ((0, 122, 51), (255, 215, 0))

    def __init__(self, keeper_reach: float = 1.0, aim_cone: float = 0.5, think_every: int = 1) -> None:
        check_setting(self.name, "keeper_reach", keeper_reach, 0.0, 10.0)
        check_setting(self.name, "aim_cone", aim_cone, 0.01, math.pi)
        self.keeper_reach, self.aim_cone = keeper_reach, aim_cone
        super().__init__(think_every)

    def lineup(self) -> Lineup:
        return Lineup(self.name, (KEEPER,) + (ROBOT,) * 4, (self.observation,) * 5)

    def make_brains(self) -> list[Brain]:
        reaches = [self.keeper_reach] + [float("inf")] * 4
        return [Reflexes(r, self.aim_cone) for r in reaches]
