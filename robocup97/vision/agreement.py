"""How often the geometric fast path and the pixel path give the same discrete state, and
how close their blobs are.

Random poses (ten robots and the ball placed uniformly on the field, bodies apart) are
seen by every robot on both paths, with fresh tracker memory; the ball, goal and
opponent substates are compared, and every disagreement is filed by its kind
(``"ball size"``, ``"goal orientation"``, ``"ball seen/unseen"``, ...). The blobs
themselves are kept in pairs (geometric, pixels) by camera and object, for the values
no state reads (a blob's area, its centre).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from robocup97.field import ATTACKER, GOALIE, WORLD, Role, Side, World
from robocup97.vision import geometry as g
from robocup97.vision import states as st
from robocup97.vision.sight import Sight
from robocup97.world.physics import inside_field
from robocup97.world.snapshot import Snapshot

#: Five robots a side: a goalie and four attackers, as in 1997.
LINEUP = (GOALIE, ATTACKER, ATTACKER, ATTACKER, ATTACKER) * 2


#: The objects whose blobs are paired, by their tracker slot.
BLOB_OBJECTS: dict[str, int] = {
    "ball": g.SLOT_BALL, "target goal": g.SLOT_TARGET, "own goal": g.SLOT_OWN, "largest robot": g.SLOT_ROBOTS,
}  # fmt: skip


@dataclass
class Agreement:
    """Counts of robot-poses compared and of disagreements by kind; the blobs both paths saw.

    ``blobs[(camera, object)]`` (camera ``"wide lens"`` or ``"mirror"``, object a key of
    :data:`BLOB_OBJECTS`) holds ``(geometric, pixels)`` blob pairs where both paths see the
    object; ``seen_by_one`` counts those where only one does.
    """

    compared: int = 0
    agreed: int = 0
    kinds: Counter = field(default_factory=Counter)
    examples: list = field(default_factory=list)
    blobs: dict = field(default_factory=dict)
    seen_by_one: Counter = field(default_factory=Counter)

    def blob_field(self, camera: str, obj: str, name: str) -> tuple[np.ndarray, np.ndarray]:
        """One field of the paired blobs: (geometric values, pixel values)."""
        pairs = np.array(self.blobs.get((camera, obj), []), dtype=np.float64).reshape(-1, 2, g.BLOB_SIZE)
        column = g.BLOB_FIELDS.index(name)
        return pairs[:, 0, column], pairs[:, 1, column]

    @property
    def rate(self) -> float:
        return self.agreed / self.compared if self.compared else float("nan")

    def summary(self) -> str:
        lines = [f"{self.agreed}/{self.compared} robot-poses agree ({100 * self.rate:.2f} %)"]
        lines += [f"  {kind}: {n}" for kind, n in self.kinds.most_common()]
        return "\n".join(lines)


def random_snapshot(rng: np.random.Generator, world: World = WORLD, specs=LINEUP) -> Snapshot:
    """Ten robots and the ball at uniform random places on the field (bodies at least 0.5 m apart)."""
    f = world.field
    points: list[tuple[float, float]] = []
    while len(points) < len(specs) + 1:
        x = rng.uniform(-f.half_length + 0.3, f.half_length - 0.3)
        y = rng.uniform(-f.half_width + 0.3, f.half_width - 0.3)
        if not inside_field(f, np.array([x]), np.array([y]), np.array([0.3]))[0]:
            continue
        if all((x - a) ** 2 + (y - b) ** 2 > 0.5**2 for a, b in points):
            points.append((x, y))
    robots = np.zeros((len(specs), 6))
    robots[:, :2] = points[1:]
    robots[:, 2] = rng.uniform(-np.pi, np.pi, len(specs))
    ball = np.array([points[0][0], points[0][1], 0.0, 0.0])
    team = np.repeat([0, 1], len(specs) // 2)
    return Snapshot(0, 0.0, ball, robots, team, tuple(specs), (Side.YELLOW, Side.BLUE), 0.0, world)


def _kinds(a: np.ndarray, b: np.ndarray) -> list[str]:
    """What differs between two state rows (shooting id, ball, goal, opponent, occluded)."""
    out = []
    for name, x, y, n_seen, per in (
        ("ball", a[1], b[1], 9, 3),
        ("goal", a[2], b[2], 27, 9),
        ("opponent", a[3], b[3], 9, 3),
    ):
        if x == y:
            continue
        if (x < n_seen) != (y < n_seen):
            out.append(f"{name} seen/unseen")
            continue
        if x // per != y // per:
            out.append(f"{name} position")
        if name == "goal":
            if (x // 3) % 3 != (y // 3) % 3:
                out.append("goal size")
            if x % 3 != y % 3:
                out.append("goal orientation")
        elif x % 3 != y % 3:
            out.append(f"{name} size")
    return out


def compare_paths(poses: int, seed: int = 0, noise: str = "clean", world: World = WORLD) -> Agreement:
    """See ``poses`` random poses with every robot on both paths; count agreement of the
    states and pair the blobs."""
    rng = np.random.default_rng(seed)
    robots = list(range(len(LINEUP)))
    paths = {p: Sight(LINEUP, robots, world, noise, p) for p in ("geometric", "pixels")}
    for sight in paths.values():
        sight.reset(np.random.default_rng(seed))
    result = Agreement()
    for _ in range(poses):
        snap = random_snapshot(rng, world)
        rows = {}
        for name, sight in paths.items():
            sight.memory[:] = np.array(st.FRESH_MEMORY, np.int64)
            sight.step(snap)
            rows[name] = sight.states.copy()
        a, b = rows["geometric"], rows["pixels"]
        fast, pixels = paths["geometric"].blobs, paths["pixels"].blobs
        for k in robots:
            camera = "mirror" if LINEUP[k].role is Role.GOALIE else "wide lens"
            for obj, slot in BLOB_OBJECTS.items():
                x, y = fast[k, slot], pixels[k, slot]
                if x[g.SEEN] and y[g.SEEN]:
                    result.blobs.setdefault((camera, obj), []).append((x.copy(), y.copy()))
                elif x[g.SEEN] or y[g.SEEN]:
                    result.seen_by_one[(camera, obj)] += 1
            result.compared += 1
            kinds = _kinds(a[k], b[k])
            if not kinds:
                result.agreed += 1
            else:
                result.kinds.update(kinds)
                if len(result.examples) < 20:
                    result.examples.append((snap, k, a[k].copy(), b[k].copy(), kinds))
    return result
