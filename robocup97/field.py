"""Every number of the RoboCup-97 middle-size world: field, goals, ball, robots, colours, clock.

This is the one place that holds them. Units are SI: metres, seconds, kilograms,
radians. Each value carries the confidence level of ``shared/design/FACTS.md``:

* **H**: read in a primary or official source,
* **M**: a related source or a strong inference,
* **L**: an assumption of ours. Every L value is a field of a frozen dataclass with a
  documented default, so a study can change it (``dataclasses.replace``) instead of
  editing a literal.

Coordinates: the origin is the centre spot, ``+x`` points from the blue goal to the
yellow goal along the field's length, ``+y`` to the left of ``+x``; headings are
counter-clockwise from ``+x``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum, StrEnum

# --- the clock ---------------------------------------------------------------------------

#: Seconds per control/vision step (H: "video frame rate (33ms)"). We use the exact NTSC
#: frame period rounded to 1/30 s, so ten minutes are exactly 18,000 steps.
STEP_SECONDS: float = 1.0 / 30.0

#: Seconds of play in one match (H: "time of one match was 10 minutes").
MATCH_SECONDS: float = 600.0


# --- colours (RGB, 0-255) ------------------------------------------------------------------


class Colour(tuple, Enum):
    """The colour-coded objects of the 1997 rules (H), as rendered RGB values.

    The exact shades are ours (L): saturated enough for an HSV tracker, dark enough
    that uneven lighting can push them over a threshold.
    """

    CARPET = (34, 139, 34)
    WALL = (235, 235, 235)
    LINE = (250, 250, 250)
    BALL = (220, 30, 30)
    BLUE_GOAL = (30, 60, 200)
    YELLOW_GOAL = (230, 200, 20)
    ROBOT = (15, 15, 15)


class Side(StrEnum):
    """A goal, named by its colour (H: one goal blue, the other yellow)."""

    BLUE = "blue"
    YELLOW = "yellow"

    @property
    def sign(self) -> int:
        """-1 for the blue goal (at -x), +1 for the yellow goal (at +x)."""
        return -1 if self is Side.BLUE else 1

    @property
    def other(self) -> Side:
        return Side.YELLOW if self is Side.BLUE else Side.BLUE

    @property
    def colour(self) -> Colour:
        return Colour.BLUE_GOAL if self is Side.BLUE else Colour.YELLOW_GOAL


# --- the field -------------------------------------------------------------------------------


#: The kinds of neutral spots :meth:`FieldSpec.neutral_spots` knows.
NEUTRAL_SPOTS: tuple[str, ...] = ("halfway", "quarter")


@dataclass(frozen=True)
class FieldSpec:
    """Geometry of the walled field and its two goals."""

    #: Nine ping-pong tables, 3 x 2740 mm (H, Kitano's 1997 field regulations).
    length: float = 8.22
    #: 3 x 1525 mm (H).
    width: float = 4.575
    #: White walls 500 mm high all round except at the goal mouths (H/M).
    wall_height: float = 0.5
    #: 45-degree corner panels, 200 mm along each wall (H/M).
    corner_panel: float = 0.20
    #: Goal mouth width and crossbar height (H).
    goal_width: float = 1.5
    goal_height: float = 0.5
    #: Depth of the goal box behind the goal line (L: not in the sources).
    goal_depth: float = 0.45
    #: Penalty area, measured from the goal line (H).
    penalty_area_depth: float = 0.675
    penalty_area_width: float = 3.0
    #: Centre circle radius (L: the circle is in the rules, its radius is not in our sources).
    centre_circle_radius: float = 0.5
    #: Simulation-only thickness of every wall, goal side and back (L). Thick walls are
    #: how we guarantee nothing tunnels through them (RELIABILITY.md: a small ball went
    #: through a thin wall in a dense pymunk scene).
    wall_thickness: float = 0.20

    @property
    def half_length(self) -> float:
        return self.length / 2.0

    @property
    def half_width(self) -> float:
        return self.width / 2.0

    def goal_line_x(self, side: Side) -> float:
        """x of the goal line (the inner face of the end wall) of ``side``'s goal."""
        return side.sign * self.half_length

    def goal_centre(self, side: Side) -> tuple[float, float]:
        return (self.goal_line_x(side), 0.0)

    def wall_outline(self) -> list[tuple[float, float]]:
        """The inner outline of the walls, counter-clockwise, corners cut by the panels.

        The goal mouths are gaps in the end walls between ``y = +-goal_width/2``.
        """
        hl, hw, c = self.half_length, self.half_width, self.corner_panel
        return [
            (-hl + c, -hw),
            (hl - c, -hw),
            (hl, -hw + c),
            (hl, hw - c),
            (hl - c, hw),
            (-hl + c, hw),
            (-hl, hw - c),
            (-hl, -hw + c),
        ]

    def neutral_spots(self, kind: str) -> tuple[tuple[float, float], ...]:
        """Where a stuck ball may be dropped again (L): ``"quarter"``, the centre spot and the
        four quarter spots (half way between the halfway line and each goal line, half way
        to each side wall); ``"halfway"``, the centre spot and the two points of the halfway
        line half way to the side walls. The match's choice is ``MatchRules.stuck_spots``."""
        qx, qy = self.half_length / 2.0, self.half_width / 2.0
        if kind == "quarter":
            return ((0.0, 0.0), (-qx, -qy), (-qx, qy), (qx, -qy), (qx, qy))
        if kind == "halfway":
            return ((0.0, 0.0), (0.0, -qy), (0.0, qy))
        raise ValueError(f"unknown neutral spots {kind!r}; expected one of {list(NEUTRAL_SPOTS)}")


@dataclass(frozen=True)
class BallSpec:
    """The red ball (H: colour) of FIFA size 4/5 (L: size and mass)."""

    radius: float = 0.105
    mass: float = 0.43
    #: Rolling resistance on carpet as an exponential speed decay rate (1/s) (L): a ball
    #: kicked at 2 m/s rolls roughly 4 m.
    rolling_decay: float = 0.5
    #: Below this speed (m/s) the ball is considered at rest and stopped (L).
    rest_speed: float = 0.02
    #: Speed cap (m/s) (L). Together with the substeps and thick walls it bounds how far
    #: the ball moves in one physics substep, so it cannot tunnel.
    max_speed: float = 4.0
    elasticity: float = 0.6
    friction: float = 0.4


# --- robots ------------------------------------------------------------------------------


class Role(StrEnum):
    ATTACKER = "attacker"
    GOALIE = "goalie"


class Drive(StrEnum):
    """PWS: two independent motors, tank-steered (the Trackies' RC cars, H).
    HOLONOMIC: omnidirectional drive (RMIT Raiders and UTTORI United won awards for it, H).
    """

    PWS = "pws"
    HOLONOMIC = "holonomic"


class VisionLink(StrEnum):
    """REMOTE: the image goes over a UHF radio video link to a remote PC (Trackies, H).
    ONBOARD: camera and computer on the robot, no link noise (USC Dreamteam, H).
    """

    REMOTE = "remote"
    ONBOARD = "onboard"


class Plate(StrEnum):
    """Where the ball-pushing plate sits (H: attacker in front, goalie on its side)."""

    FRONT = "front"
    SIDE = "side"
    NONE = "none"


@dataclass(frozen=True)
class RobotSpec:
    """A robot body. Footprint, mass and speeds are L (not in the sources)."""

    role: Role = Role.ATTACKER
    drive: Drive = Drive.PWS
    vision: VisionLink = VisionLink.REMOTE
    plate: Plate = Plate.FRONT
    #: Footprint along and across the heading (L: about 450 x 300 mm for an RC car).
    length: float = 0.45
    width: float = 0.30
    mass: float = 3.0
    #: Top ground speed with both motors forward (L).
    max_speed: float = 0.9
    #: Distance between the left and right wheel tracks (L); for PWS it sets the turn
    #: rate: omega = (v_right - v_left) / track.
    track: float = 0.26
    #: Top turn rate of a holonomic robot (L).
    max_turn_rate: float = 3.0
    #: Tyre grip as a horizontal force limit per kg (m/s^2) (L): above this a push makes
    #: the robot slide.
    grip: float = 6.0
    #: Pushing plate: length along the side it sits on, and thickness (L).
    plate_length: float = 0.36
    plate_thickness: float = 0.02
    #: Wings of a front plate (L): two pieces of ``plate_wing_length`` from the plate's
    #: ends, opening outward by ``plate_wing_angle`` degrees from straight ahead. 0 is a
    #: flat plate. A shallow funnel centres a ball it meets and holds it through part of
    #: a turn; a flat plate loses it within a few frames of any turn.
    plate_wing_length: float = 0.0
    plate_wing_angle: float = 30.0
    #: Camera lens height above the carpet (L).
    camera_height: float = 0.30

    def __post_init__(self) -> None:
        for name in ("length", "width", "mass", "max_speed", "track", "grip"):
            if not getattr(self, name) > 0:
                raise ValueError(f"RobotSpec.{name} must be > 0, got {getattr(self, name)!r}")
        if not (self.plate_wing_length >= 0 and 0 <= self.plate_wing_angle <= 90):
            raise ValueError(
                "RobotSpec: plate_wing_length must be >= 0 and plate_wing_angle in [0, 90] degrees, "
                f"got {self.plate_wing_length!r} and {self.plate_wing_angle!r}"
            )

    def plate_pieces(self) -> list[list[tuple[float, float]]]:
        """The plate as convex quadrilaterals in the robot frame (x ahead, y left),
        ``plate_thickness`` thick: the plate itself, then its wings (front plate only)."""
        hl, hw, t, half = self.length / 2.0, self.width / 2.0, self.plate_thickness, self.plate_length / 2.0
        if self.plate is Plate.SIDE:
            # The goalie's plate runs along its left flank, so it blocks while driving
            # along the goal line.
            return [[(-half, hw), (half, hw), (half, hw + t), (-half, hw + t)]]
        if self.plate is not Plate.FRONT:
            return []
        pieces = [[(hl, -half), (hl + t, -half), (hl + t, half), (hl, half)]]
        if self.plate_wing_length > 0:
            a, w = math.radians(self.plate_wing_angle), self.plate_wing_length
            for side in (-1.0, 1.0):
                # From the plate's front corner outward and ahead; thickness on the outer side.
                nx, ny = -math.sin(a), side * math.cos(a)
                x0, y0 = hl + t, side * half
                x1, y1 = x0 + w * math.cos(a), side * (half + w * math.sin(a))
                pieces.append([(x0, y0), (x0 + nx * t, y0 + ny * t), (x1 + nx * t, y1 + ny * t), (x1, y1)])
        return pieces

    def plate_segments(self) -> list[tuple[float, float, float, float]]:
        """The centre line (ax, ay, bx, by) of each of :meth:`plate_pieces`, in the robot frame."""
        segments = []
        for q in self.plate_pieces():
            # The two short (thickness) edges' midpoints are the ends of the centre line.
            first = math.dist(q[0], q[1]) <= math.dist(q[1], q[2])
            (a0, a1), (b0, b1) = ((0, 1), (2, 3)) if first else ((1, 2), (3, 0))
            ax, ay = (q[a0][0] + q[a1][0]) / 2, (q[a0][1] + q[a1][1]) / 2
            bx, by = (q[b0][0] + q[b1][0]) / 2, (q[b0][1] + q[b1][1]) / 2
            segments.append((ax, ay, bx, by))
        return segments

    @property
    def radius(self) -> float:
        """Radius of the circle that encloses the footprint (used for placement)."""
        return 0.5 * math.hypot(self.length, self.width)


#: A generic RC car of the 1997 field: PWS, a wide-lens camera, a flat plate in front. The
#: scripted teams' bodies start from it (L: nothing is known of their plates).
CAR = RobotSpec()
#: The Trackies attacker: Nikko "Black Beast", PWS, wide-lens camera, plate in front (H).
#: Its plate is shaped like a shallow funnel, a 0.22 m plate with 0.10 m wings opening
#: 30 degrees (L: the paper's learnt robot dribbled the ball; with a flat plate the ball
#: leaves the plate within 5-8 frames of any turn, docs/learning.md, the body).
ATTACKER = RobotSpec(plate_length=0.22, plate_wing_length=0.10, plate_wing_angle=30.0)
#: The Trackies goalie: Kyosho "Blizzard", PWS, omnidirectional camera, plate on its side (H).
GOALIE = RobotSpec(role=Role.GOALIE, plate=Plate.SIDE, camera_height=0.45)


@dataclass(frozen=True)
class World:
    """Field, ball and the physics settings that bind them; passed to every room."""

    field: FieldSpec = FieldSpec()
    ball: BallSpec = BallSpec()
    #: Physics substeps per control step (L). Three keeps contacts stiff and bounds the
    #: ball's travel per substep to 4 m/s * 11 ms = 45 mm, less than its radius.
    substeps: int = 3
    #: Constraint solver iterations (pymunk default is 10).
    iterations: int = 10

    def __post_init__(self) -> None:
        if self.substeps < 1:
            raise ValueError(f"World.substeps must be >= 1, got {self.substeps!r}")
        per_substep = self.ball.max_speed * STEP_SECONDS / self.substeps
        if per_substep >= min(self.ball.radius, self.field.wall_thickness):
            raise ValueError(
                f"the ball could tunnel: it moves {per_substep:.3f} m per substep, "
                "which must stay below its radius and the wall thickness"
            )


WORLD = World()
