"""Pictures for people: the top-down field view, camera insets, the score and the clock.

Drawn with OpenCV from a :class:`~robocup97.world.snapshot.Snapshot`. Vision never reads
these pictures: robots see through :mod:`robocup97.vision`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import cv2
import numpy as np

from robocup97.field import Colour, Side
from robocup97.world.physics import wall_segments
from robocup97.world.snapshot import Snapshot

PIXELS_PER_METRE = 80
MARGIN = 0.75  # metres of floor drawn around the walls
BANNER = 36  # pixels of score/clock strip above the field
#: Team marker colours (RGB): home cyan, away magenta (our choice; 1997 robots were black).
TEAM_MARKERS = ((0, 200, 255), (255, 0, 200))
INSET_WIDTH = 160


def _to_pixels(snapshot: Snapshot, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    field = snapshot.world.field
    ox = field.half_length + field.goal_depth + MARGIN
    oy = field.half_width + MARGIN
    px = (np.asarray(x) + ox) * PIXELS_PER_METRE
    py = (oy - np.asarray(y)) * PIXELS_PER_METRE + BANNER
    return np.stack([px, py], axis=-1)


def _pt(snapshot: Snapshot, x: float, y: float) -> tuple[int, int]:
    p = _to_pixels(snapshot, x, y)
    return round(float(p[0])), round(float(p[1]))


def draw_field(snapshot: Snapshot, score: dict[str, int] | None = None) -> np.ndarray:
    """The top-down view: carpet, lines, walls, goals, ball, robots with team markers."""
    field, world = snapshot.world.field, snapshot.world
    width = round((field.length + 2 * (field.goal_depth + MARGIN)) * PIXELS_PER_METRE)
    height = round((field.width + 2 * MARGIN) * PIXELS_PER_METRE) + BANNER
    img = np.full((height, width, 3), (90, 90, 90), dtype=np.uint8)
    outline = _to_pixels(snapshot, *np.array(field.wall_outline()).T).astype(np.int32)
    cv2.fillPoly(img, [outline], Colour.CARPET.value)
    line, aa = Colour.LINE.value, cv2.LINE_AA
    hw = field.half_width
    cv2.line(img, _pt(snapshot, 0, -hw), _pt(snapshot, 0, hw), line, 2, aa)
    cv2.circle(img, _pt(snapshot, 0, 0), int(field.centre_circle_radius * PIXELS_PER_METRE), line, 2, aa)
    for side in Side:
        x0 = field.goal_line_x(side)
        x1 = x0 - side.sign * field.penalty_area_depth
        half = field.penalty_area_width / 2
        cv2.rectangle(img, _pt(snapshot, min(x0, x1), half), _pt(snapshot, max(x0, x1), -half), line, 2, aa)
        back = x0 + side.sign * field.goal_depth
        cv2.rectangle(
            img,
            _pt(snapshot, min(x0, back), field.goal_width / 2),
            _pt(snapshot, max(x0, back), -field.goal_width / 2),
            side.colour.value,
            -1,
        )
    thickness = max(2, int(field.wall_thickness * PIXELS_PER_METRE * 0.5))
    for a, b in wall_segments(field):
        cv2.line(img, _pt(snapshot, *a), _pt(snapshot, *b), Colour.WALL.value, thickness, aa)
    for i, (x, y, h) in enumerate(snapshot.robots[:, :3]):
        spec = snapshot.specs[i]
        c, s = math.cos(h), math.sin(h)
        corners = np.array([(1, 1), (1, -1), (-1, -1), (-1, 1)]) * (spec.length / 2, spec.width / 2)
        world_xy = corners @ np.array([[c, s], [-s, c]]) + (x, y)
        cv2.fillConvexPoly(img, _to_pixels(snapshot, *world_xy.T).astype(np.int32), Colour.ROBOT.value, aa)
        marker = TEAM_MARKERS[int(snapshot.team[i])]
        cv2.circle(img, _pt(snapshot, x, y), int(0.07 * PIXELS_PER_METRE), marker, -1, aa)
        # Plate: in front (attackers, with any wings) or along the left flank (goalie), grey.
        for piece in spec.plate_pieces():
            pts = np.array(piece) @ np.array([[c, s], [-s, c]]) + (x, y)
            cv2.fillConvexPoly(img, _to_pixels(snapshot, *pts.T).astype(np.int32), (170, 170, 170), aa)
        tip = (x + c * spec.length * 0.6, y + s * spec.length * 0.6)
        cv2.line(img, _pt(snapshot, x, y), _pt(snapshot, *tip), marker, 2, aa)
    bx, by = snapshot.ball[:2]
    cv2.circle(
        img, _pt(snapshot, bx, by), int(world.ball.radius * PIXELS_PER_METRE), Colour.BALL.value, -1, aa
    )
    minutes, seconds = divmod(int(snapshot.time), 60)
    score = score or {"home": 0, "away": 0}
    text = f"home {score['home']} - {score['away']} away    {minutes:02d}:{seconds:02d}"
    cv2.putText(img, text, (12, BANNER - 10), cv2.FONT_HERSHEY_SIMPLEX, 0.8, (255, 255, 255), 2, aa)
    return img


def compose_frame(
    snapshot: Snapshot,
    score: dict[str, int] | None = None,
    views: Sequence[tuple[int, np.ndarray]] = (),
    agents: Sequence[str] | None = None,
) -> np.ndarray:
    """The field view with each robot's camera view (after noise) in a strip below it."""
    field_img = draw_field(snapshot, score)
    if not views:
        return field_img
    width = field_img.shape[1]
    per_row = max(1, width // INSET_WIDTH)
    tiles = []
    for robot, image in views:
        h, w = image.shape[:2]
        tile = cv2.resize(
            image, (INSET_WIDTH, max(1, round(h * INSET_WIDTH / w))), interpolation=cv2.INTER_NEAREST
        )
        if tile.ndim == 2:
            tile = np.repeat(tile[:, :, None], 3, axis=2)
        label = agents[robot] if agents else str(robot)
        cv2.putText(tile, label, (4, 14), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 255), 1, cv2.LINE_AA)
        tiles.append(tile)
    tile_h = max(t.shape[0] for t in tiles)
    rows = []
    for start in range(0, len(tiles), per_row):
        row = np.zeros((tile_h, width, 3), dtype=np.uint8)
        for k, tile in enumerate(tiles[start : start + per_row]):
            row[: tile.shape[0], k * INSET_WIDTH : (k + 1) * INSET_WIDTH] = tile
        rows.append(row)
    return np.concatenate([field_img, *rows], axis=0)


def show(frame: np.ndarray, viewer: Any = None) -> Any:
    """Show a frame in a matplotlib window (``render_mode="human"``); returns the viewer."""
    try:
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - matplotlib is a dependency
        raise RuntimeError('render_mode="human" needs matplotlib: pip install matplotlib') from exc
    if viewer is None:
        figure, axes = plt.subplots(figsize=(frame.shape[1] / 100, frame.shape[0] / 100))
        axes.set_axis_off()
        viewer = (figure, axes.imshow(frame))
    else:
        viewer[1].set_data(frame)
    if plt.get_backend().lower() != "agg":
        plt.pause(0.001)
    return viewer


def close_viewer(viewer: Any) -> None:
    import matplotlib.pyplot as plt

    plt.close(viewer[0])
