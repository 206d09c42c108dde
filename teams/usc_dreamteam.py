"""USC Dreamteam (USC/ISI, RoboCup-97): robust, simple, every robot on its own.

Known (``shared/design/FACTS.md``, opponents): five converted toy trucks, each fully
autonomous with an **on-board** camera and computer (so no radio-video noise:
``ONBOARD``), one shared architecture with different roles (goalkeeper, defender,
forwards), and "least sophistication" for robustness. They drew 2-2 and 0-0 with the
Trackies and shared the 1997 title; two of the Trackies' goals were USC own goals.

Ours (assumptions): the trucks are PWS-driven (tank-steered) like the Trackies' cars,
with the same wide-lens forward camera, except the goalkeeper, which (like every goalie
here) looks through an omnidirectional mirror; the behaviours and their settings below. The
roles share one skill set (:class:`~robocup97_teams._skills.Striker` and :class:`Guard`),
differing only in how far from home they go.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from robocup97_teams._skills import Brain, BrainTeam, Striker, View, check_setting, pws_primitive

from robocup97.field import ATTACKER, Role, VisionLink
from robocup97.lineup import Lineup

#: A converted toy truck: PWS, camera and computer on board (body numbers as the attacker's, L).
TRUCK = dataclasses.replace(ATTACKER, vision=VisionLink.ONBOARD)
#: The goalkeeper truck (starts on its goal line, like every goalie).
KEEPER_TRUCK = dataclasses.replace(TRUCK, role=Role.GOALIE)


@dataclass(frozen=True)
class GuardSettings:
    """How a guarding robot reacts (L). ``reach``: rush a ball nearer than this (m);
    ``burst``: frames a rush lasts, after which it backs up as many frames to its spot."""

    reach: float = 0.9
    burst: int = 30


class Guard(Brain):
    """Goalkeeper and defender: stay home, turn to face the ball, rush a ball that comes
    within ``reach`` for ``burst`` frames, then back up the same number of frames (dead
    reckoning by counting: the least sophisticated way home)."""

    def __init__(self, settings: GuardSettings) -> None:
        super().__init__()
        self.settings = settings
        self.rushing = self.backing = 0

    def reset(self, rng: object) -> None:
        super().reset(rng)
        self.rushing = self.backing = 0

    def on_kickoff(self) -> None:
        super().on_kickoff()
        self.rushing = self.backing = 0

    def decide(self, view: View, info: dict) -> int:
        s = self.settings
        if self.backing > 0:
            self.backing -= 1
            return pws_primitive(-1.0, 0.0)
        if self.rushing > 0:
            self.rushing -= 1
            if self.rushing == 0:
                self.backing = s.burst
            if view.ball is not None:
                return pws_primitive(1.0, 2.0 * view.ball[1] / max(view.ball[0], 0.1))
            return pws_primitive(1.0, 0.0)
        if view.ball is None:
            return pws_primitive(0.0, 1.0)
        bx, by = view.ball
        if bx * bx + by * by < s.reach * s.reach and bx > 0:
            self.rushing = s.burst
            return pws_primitive(1.0, 0.0)
        if abs(by) > 0.3 * abs(bx) or bx < 0:
            return pws_primitive(0.0, 1.0 if by > 0 else -1.0)
        return pws_primitive(0.0, 0.0)


class UscDreamteam(BrainTeam):
    """Robot 0 goalkeeper, robot 1 defender, robots 2-4 forwards.

    Strength settings: ``keeper`` and ``defender`` (:class:`GuardSettings`), the
    forwards' ``aim_cone`` (rad: how straight they must face their target before
    driving) and ``think_every`` (frames per decision).
    """

    name = "USC Dreamteam"
    colours = ((153, 0, 0), (255, 204, 0))

    def __init__(
        self,
        keeper: GuardSettings = GuardSettings(reach=0.8, burst=25),
        defender: GuardSettings = GuardSettings(reach=1.6, burst=45),
        aim_cone: float = 0.35,
        think_every: int = 1,
    ) -> None:
        check_setting(self.name, "aim_cone", aim_cone, 0.01, math.pi)
        self.keeper, self.defender, self.aim_cone = keeper, defender, aim_cone
        super().__init__(think_every)

    def lineup(self) -> Lineup:
        return Lineup(self.name, (KEEPER_TRUCK,) + (TRUCK,) * 4, (self.observation,) * 5)

    def make_brains(self) -> list[Brain]:
        return [
            Guard(self.keeper),
            Guard(self.defender),
            *(Striker(aim_cone=self.aim_cone) for _ in range(3)),
        ]
