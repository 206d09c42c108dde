"""The renderer: what a robot's camera sees, drawn from a snapshot, a vertical plane at a time.

The cameras describe their pixels as ray tables (:class:`robocup97.vision.camera.RayTable`);
the renderer casts one 2-D ray per bearing against walls, goal mouths, robots and the
ball, then shades each pixel along its slope (:func:`render_rays`): the hall, wall and
carpet runs of the plane are found by bisection, and only the pixels whose slope can
meet a robot or the ball are shaded one by one (with the same arithmetic, so the images
are those of shading every pixel). Scene conventions: :mod:`robocup97.vision.camera`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.field import WORLD, FieldSpec, World
from robocup97.vision.camera import (
    BALL_ID,
    BLUE_GOAL_ID,
    CARPET_ID,
    FAR,
    HALL_ID,
    HOUSING_ID,
    ROBOT_ID,
    VIEW_MARGIN,
    WALL_ID,
    YELLOW_GOAL_ID,
)
from robocup97.world.physics import wall_segments

# Its kernels read the camera's colour ids and the field's numbers.
jitcache.guard(__file__)


# --- the scene ------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Scene:
    """The static scene of a field as renderer tables: wall faces and goal mouths.

    ``walls`` is ``(K, 5)``: ax, ay, bx, by, colour id; the two goal mouths are faces
    coloured by their goal (drawn only up to ``goal_height`` and only from the field side).
    """

    walls: np.ndarray
    wall_height: float
    goal_height: float
    half_length: float
    half_width: float

    @classmethod
    def of(cls, world: World = WORLD) -> Scene:
        field: FieldSpec = world.field
        rows = [(ax, ay, bx, by, WALL_ID) for (ax, ay), (bx, by) in wall_segments(field)]
        gw = field.goal_width / 2.0
        hl = field.half_length
        rows.append((-hl, -gw, -hl, gw, BLUE_GOAL_ID))
        rows.append((hl, -gw, hl, gw, YELLOW_GOAL_ID))
        return cls(
            np.array(rows, dtype=np.float64), field.wall_height, field.goal_height, hl, field.half_width
        )

    def kernel_args(self) -> tuple:
        """The scene as the tuple :func:`render_stack` takes."""
        return (self.walls, self.wall_height, self.goal_height, self.half_length, self.half_width)


# --- the renderer ---------------------------------------------------------------------------


@njit(cache=True)
def _ray_segment(ox, oy, dx, dy, ax, ay, bx, by):
    """Distance along the unit ray (o, d) to the segment a-b, or a huge value."""
    ex, ey = bx - ax, by - ay
    den = dx * ey - dy * ex
    if abs(den) < 1e-12:
        return FAR
    wx, wy = ax - ox, ay - oy
    t = (wx * ey - wy * ex) / den
    s = (wx * dy - wy * dx) / den
    if t > 1e-9 and -1e-9 <= s <= 1.0 + 1e-9:
        return t
    return FAR


@njit(cache=True)
def _angle_span(cam_x, cam_y, heading, xs, ys, n):
    """Bearing interval [lo, hi] (relative to the heading, may pass +-pi) covered by points.

    The interval is padded by 1e-6 rad; the renderer tests every plane inside it, and a
    plane outside misses the object by far more than any rounding of these angles (so
    the angle of each point from the first is taken with one atan2 of its cross and dot
    products, not as a difference of angles wrapped with sin and cos).
    """
    ux, uy = xs[0] - cam_x, ys[0] - cam_y
    ref = math.atan2(uy, ux) - heading
    while ref > math.pi:
        ref -= 2.0 * math.pi
    while ref < -math.pi:
        ref += 2.0 * math.pi
    lo, hi = 0.0, 0.0
    for i in range(1, n):
        vx, vy = xs[i] - cam_x, ys[i] - cam_y
        a = math.atan2(ux * vy - uy * vx, ux * vx + uy * vy)
        lo, hi = min(lo, a), max(hi, a)
    return ref + lo - 1e-6, ref + hi + 1e-6


@njit(cache=True)
def _bearing_slice(sorted_bearing, lo, hi, part):
    """Index range of ``sorted_bearing`` inside [lo, hi]; ``part`` 1 is the wrapped remainder."""
    two_pi = 2.0 * math.pi
    if part == 0:
        a, b = max(lo, -math.pi), min(hi, math.pi)
    elif lo < -math.pi:
        a, b = lo + two_pi, math.pi
    elif hi > math.pi:
        a, b = -math.pi, hi - two_pi
    else:
        return 0, 0
    if b < a:
        return 0, 0
    return np.searchsorted(sorted_bearing, a), np.searchsorted(sorted_bearing, b, side="right")


@njit(cache=True)
def _ray_box(ox, oy, dx, dy, cx, cy, c, s, half_l, half_w):
    """Entry and exit distances of the ray through a rectangle turned by (cos, sin) (entry > exit: miss)."""
    # The ray in the box frame.
    px, py = (ox - cx) * c + (oy - cy) * s, -(ox - cx) * s + (oy - cy) * c
    qx, qy = dx * c + dy * s, -dx * s + dy * c
    t0, t1 = -FAR, FAR
    for p, q, h in ((px, qx, half_l), (py, qy, half_w)):
        if abs(q) < 1e-12:
            if p < -h or p > h:
                return FAR, -FAR
        else:
            a, b = (-h - p) / q, (h - p) / q
            if a > b:
                a, b = b, a
            t0, t1 = max(t0, a), min(t1, b)
    return t0, t1


@njit(cache=True)
def lighting_gain(x, y, depth, half_length, half_width):
    """Brightness factor of the hall lights at field point (x, y): 1 at the centre spot.

    Uneven lighting (paper, section 7): the light falls off quadratically towards the
    walls and is ``1 - depth`` in the corners. Multiplying RGB keeps hue and saturation
    and lowers the HSV value, so a colour threshold can fail near the edges.
    """
    r2 = 0.5 * ((x / half_length) ** 2 + (y / half_width) ** 2)
    return 1.0 - depth * min(r2, 1.0)


@njit(cache=True)
def _beside_view(cam_x, cam_y, lx, ly, rx, ry, xs, ys, n):
    """True if all ``n`` points lie beyond the view's left edge (unit direction l) or all beyond its
    right edge (r), by more than a micrometre: then no ray of the view can meet their hull."""
    left, right = True, True
    for i in range(n):
        dx, dy = xs[i] - cam_x, ys[i] - cam_y
        left = left and lx * dy - ly * dx > 1e-6
        right = right and rx * dy - ry * dx < -1e-6
    return left or right


@njit(cache=True)
def _ends_run(s, floor_t, cam_z, tw, limit, strict):
    """Whether a pixel of slope ``s`` (and ``floor_t``) along a plane whose wall is ``tw``
    away no longer sees over the wall: the floor is nearer than the wall, or the wall is
    at height <= ``limit`` (< if ``strict``). The arithmetic of :func:`render_rays`' shading."""
    t_floor = cam_z * floor_t if s < 0.0 else FAR
    z = cam_z + s * tw
    return not tw < t_floor or (z < limit if strict else z <= limit)


@njit(cache=True)
def _land_gain(cam_x, cam_y, t, dx, dy, light_depth, inv_l2, inv_w2):
    """:func:`lighting_gain` where the ray (direction (dx, dy)) lands ``t`` from the lens."""
    hx, hy = cam_x + t * dx, cam_y + t * dy
    return 1.0 - light_depth * min(hx * hx * inv_l2 + hy * hy * inv_w2, 1.0)


@njit(cache=True)
def render_rays(out, row_offset, tab, cam_x, cam_y, cam_z, heading, scene, robots, self_index, ball_x,
                ball_y, ball_r, palette, const, rob_rgb, light_depth, lit, work):  # fmt: skip
    """Draw one camera frame into rows ``row_offset`` on of ``out`` (uint8 RGB ``(R, C, 3)``).

    ``tab`` is the camera's :meth:`RayTable.kernel_args`, ``scene`` the
    :meth:`Scene.kernel_args`; ``robots`` is ``(N, 6)``: x, y, heading, length, width,
    height (robot ``self_index`` is the camera's own body and is not drawn); ``const``
    the frame's RGB of each colour id and ``rob_rgb`` of each robot (lit at their
    centres, see :func:`render_stack`); ``lit``: light carpet and walls per pixel.
    ``work`` holds scratch arrays (:func:`render_stack`). Occlusion is exact: each pixel
    takes the nearest surface along its ray. Lighting (:func:`lighting_gain`) is
    evaluated where the ray meets the floor or a wall, and at the centre of the ball, a
    robot or a goal.
    """
    (bearing, order, sorted_bearing, cos_b, sin_b, start, slope, floor_t, pix_row, pix_col, house_row,
     house_col, narrow, view_lo, view_hi) = tab  # fmt: skip
    walls, wall_height, goal_height, half_length, half_width = scene
    wall_t, wall_c, hit_n, hit_j, hit_in, hit_out, ball_tc, ball_dp, dir_x, dir_y = work
    nb = bearing.shape[0]
    nr = robots.shape[0]

    # Per bearing: the wall hit, the robots the ray passes through (nearest first) and
    # the ball's horizontal geometry.
    field_side = abs(cam_x) < half_length
    ch, sh = math.cos(heading), math.sin(heading)
    wx, wy = ball_x - cam_x, ball_y - cam_y
    for k in range(nb):
        # The plane's direction: its relative bearing turned by the heading.
        dx, dy = ch * cos_b[k] - sh * sin_b[k], sh * cos_b[k] + ch * sin_b[k]
        dir_x[k], dir_y[k] = dx, dy
        wall_t[k], wall_c[k] = FAR, HALL_ID
        hit_n[k] = 0
        ball_tc[k] = wx * dx + wy * dy
        ball_dp[k] = abs(-wx * dy + wy * dx)
    # The edges of a narrow view, widened a little: an object wholly beyond one has
    # an empty bearing span, so its (costly) span is not worked out at all.
    a, b = heading + view_hi + VIEW_MARGIN, heading + view_lo - VIEW_MARGIN
    lx, ly, rx, ry = math.cos(a), math.sin(a), math.cos(b), math.sin(b)
    # Each wall face and robot is only tested along the bearings it subtends.
    px = np.empty(4)
    py = np.empty(4)
    for w in range(walls.shape[0]):
        cid = int(walls[w, 4])
        if cid != WALL_ID and not field_side:
            continue
        px[0], py[0], px[1], py[1] = walls[w, 0], walls[w, 1], walls[w, 2], walls[w, 3]
        if narrow and _beside_view(cam_x, cam_y, lx, ly, rx, ry, px, py, 2):
            continue
        lo, hi = _angle_span(cam_x, cam_y, heading, px, py, 2)
        for part in range(2):
            i0, i1 = _bearing_slice(sorted_bearing, lo, hi, part)
            for i in range(i0, i1):
                k = order[i]
                t = _ray_segment(cam_x, cam_y, dir_x[k], dir_y[k], px[0], py[0], px[1], py[1])
                if t < wall_t[k]:
                    wall_t[k], wall_c[k] = t, cid
    for j in range(nr):
        if j == self_index:
            continue
        co, so = math.cos(robots[j, 2]), math.sin(robots[j, 2])
        hl_, hw_ = 0.5 * robots[j, 3], 0.5 * robots[j, 4]
        for q in range(4):
            a = 1.0 if q == 0 or q == 3 else -1.0
            b = 1.0 if q < 2 else -1.0
            px[q] = robots[j, 0] + a * hl_ * co - b * hw_ * so
            py[q] = robots[j, 1] + a * hl_ * so + b * hw_ * co
        if narrow and _beside_view(cam_x, cam_y, lx, ly, rx, ry, px, py, 4):
            continue
        lo, hi = _angle_span(cam_x, cam_y, heading, px, py, 4)
        for part in range(2):
            i0, i1 = _bearing_slice(sorted_bearing, lo, hi, part)
            for i in range(i0, i1):
                k = order[i]
                a, b = _ray_box(
                    cam_x, cam_y, dir_x[k], dir_y[k], robots[j, 0], robots[j, 1], co, so, hl_, hw_
                )
                if b < 0.0 or a > b or a > wall_t[k]:
                    continue
                a = max(a, 0.0)
                # Insertion sort by entry distance.
                m = hit_n[k]
                while m > 0 and hit_in[k, m - 1] > a:
                    hit_in[k, m], hit_out[k, m], hit_j[k, m] = (
                        hit_in[k, m - 1],
                        hit_out[k, m - 1],
                        hit_j[k, m - 1],
                    )
                    m -= 1
                hit_in[k, m], hit_out[k, m], hit_j[k, m] = a, b, j
                hit_n[k] += 1
    zr = cam_z - ball_r  # camera height above the ball centre
    inv_l2 = 0.5 / (half_length * half_length)
    inv_w2 = 0.5 / (half_width * half_width)
    # Loops over pixels index with unsigned integers: numba then skips the
    # negative-index wraparound test on every access, which halves the cost of a fill.
    ro = np.uint64(row_offset)
    for i in range(np.uint64(house_row.shape[0])):
        r, c = ro + house_row[i], house_col[i]
        out[r, c, 0], out[r, c, 1], out[r, c, 2] = (
            const[HOUSING_ID, 0],
            const[HOUSING_ID, 1],
            const[HOUSING_ID, 2],
        )
    # One ray plane at a time, its pixels from looking highest to looking lowest. (The
    # pixel work is written out here, not in helpers taking arrays: such a call costs
    # more than the pixel itself.)
    ended = np.zeros(2, np.int64)  # where the last plane's hall and wall runs ended
    run_end = np.zeros(2, np.int64)
    for k in range(nb):
        i0, i1 = start[k], start[k + 1]
        tw = wall_t[k]
        g0, g1 = i0, i1  # the pixels shaded in full below
        if tw < FAR and cam_z > 0.0:
            # The background first: with only the wall and the floor in the plane, every
            # test of the full shading below is monotone down the plane, so the pixels
            # are three runs, the hall over the wall, the wall, the carpet. The hall ends
            # at the first pixel whose floor is nearer than the wall or whose wall is no
            # higher than its top (run 0), the wall where the floor is nearer or the wall
            # below the floor (run 1); the tests (_ends_run) are exactly the arithmetic of
            # the full shading. Neighbouring planes end their runs at about the same
            # place, so the search steps from there.
            wc = wall_c[k]
            limit = wall_height if wc == WALL_ID else goal_height
            ends = i0
            for run in range(2):
                e = min(max(i0 + ended[run], ends), i1)
                lim = limit if run == 0 else 0.0
                # (Past the plane's last pixel counts as ended.)
                if e == i1 or _ends_run(slope[e], floor_t[e], cam_z, tw, lim, run == 1):
                    while e > ends and _ends_run(slope[e - 1], floor_t[e - 1], cam_z, tw, lim, run == 1):
                        e -= 1
                else:
                    while e < i1 and not _ends_run(slope[e], floor_t[e], cam_z, tw, lim, run == 1):
                        e += 1
                ended[run] = e - i0
                run_end[run] = e
                ends = e
            r1, r2 = run_end[0], run_end[1]
            c0, c1, c2 = const[HALL_ID, 0], const[HALL_ID, 1], const[HALL_ID, 2]
            for i in range(np.uint64(i0), np.uint64(r1)):
                r, c = ro + pix_row[i], pix_col[i]
                out[r, c, 0], out[r, c, 1], out[r, c, 2] = c0, c1, c2
            c0, c1, c2 = const[wc, 0], const[wc, 1], const[wc, 2]
            if lit and wc == WALL_ID:
                gain = _land_gain(cam_x, cam_y, tw, dir_x[k], dir_y[k], light_depth, inv_l2, inv_w2)
                c0, c1, c2 = (np.uint8(palette[wc, 0] * gain), np.uint8(palette[wc, 1] * gain),
                              np.uint8(palette[wc, 2] * gain))  # fmt: skip
            for i in range(np.uint64(r1), np.uint64(r2)):
                r, c = ro + pix_row[i], pix_col[i]
                out[r, c, 0], out[r, c, 1], out[r, c, 2] = c0, c1, c2
            if lit:
                for i in range(np.uint64(r2), np.uint64(i1)):
                    r, c = ro + pix_row[i], pix_col[i]
                    gain = _land_gain(
                        cam_x, cam_y, cam_z * floor_t[i], dir_x[k], dir_y[k], light_depth, inv_l2, inv_w2
                    )
                    for ch in range(3):
                        out[r, c, ch] = np.uint8(palette[CARPET_ID, ch] * gain)
            else:
                c0, c1, c2 = const[CARPET_ID, 0], const[CARPET_ID, 1], const[CARPET_ID, 2]
                for i in range(np.uint64(r2), np.uint64(i1)):
                    r, c = ro + pix_row[i], pix_col[i]
                    out[r, c, 0], out[r, c, 1], out[r, c, 2] = c0, c1, c2
            # Robots and the ball can only show at the slopes where the ray passes
            # through them (widened by far more than any rounding): shade those in full.
            s_lo, s_hi = math.inf, -math.inf
            for q in range(hit_n[k]):
                a, b, hgt = hit_in[k, q], hit_out[k, q], robots[hit_j[k, q], 5]
                if a < 1e-6:
                    s_lo, s_hi = -math.inf, math.inf
                    break
                # Front face: 0 <= cam_z + s a <= hgt; top face (below the lens): the ray
                # comes down through it before it leaves, s <= (hgt - cam_z) / b.
                s_lo = min(s_lo, -cam_z / a)
                s_hi = max(s_hi, (hgt - cam_z) / (b if hgt < cam_z else a))
            dp = ball_dp[k]
            if dp < ball_r:
                # The ball's section by the plane, seen from the lens: a disc of radius
                # rho at distance dist, direction centre (horizontal tc, height -zr).
                rho = math.sqrt(ball_r * ball_r - dp * dp)
                dist = math.hypot(ball_tc[k], zr)
                if dist <= rho + 1e-6:
                    s_lo, s_hi = -math.inf, math.inf
                else:
                    mid, half = math.atan2(-zr, ball_tc[k]), math.asin(rho / dist) + 1e-6
                    if mid - half > -0.5 * math.pi and mid + half < 0.5 * math.pi:
                        s_lo, s_hi = min(s_lo, math.tan(mid - half)), max(s_hi, math.tan(mid + half))
                    elif mid + half > -0.5 * math.pi and mid - half < 0.5 * math.pi:
                        s_lo, s_hi = -math.inf, math.inf
            g0, g1 = i1, i1
            if s_lo <= s_hi:
                s_lo, s_hi = s_lo - 1e-9 * (1.0 + abs(s_lo)), s_hi + 1e-9 * (1.0 + abs(s_hi))
                g0 = i0
                while g0 < i1 and slope[g0] > s_hi:
                    g0 += 1
                g1 = g0
                while g1 < i1 and slope[g1] >= s_lo:
                    g1 += 1
        # The full shading, pixel by pixel.
        for i in range(np.uint64(g0), np.uint64(g1)):
            s = slope[i]
            # Nearest opaque hit: start with the floor (if looking down), then the wall.
            t_best = FAR
            colour = HALL_ID
            robot = -1
            if s < 0.0:
                t_best = cam_z * floor_t[i]
                colour = CARPET_ID
            if tw < t_best:
                z = cam_z + s * tw
                limit = wall_height if wall_c[k] == WALL_ID else goal_height
                if 0.0 <= z <= limit:
                    t_best, colour = tw, wall_c[k]
                elif z > limit:
                    # Over the wall (or the crossbar): the hall beyond.
                    t_best, colour = tw, HALL_ID
            for q in range(hit_n[k]):
                a = hit_in[k, q]
                if a >= t_best:
                    break
                hgt = robots[hit_j[k, q], 5]
                za = cam_z + s * a
                if 0.0 <= za <= hgt:
                    t_best, colour, robot = a, ROBOT_ID, hit_j[k, q]
                    break
                if za > hgt and s < 0.0:
                    t_top = (hgt - cam_z) / s  # where the ray comes down through the top face
                    if t_top <= hit_out[k, q] and t_top < t_best:
                        t_best, colour, robot = t_top, ROBOT_ID, hit_j[k, q]
                        break
            dp = ball_dp[k]
            if dp < ball_r:
                # Ray-sphere along the 3-D ray (horizontal distance t, height cam_z + s t).
                tc = ball_tc[k]
                qa = 1.0 + s * s
                qb = -2.0 * tc + 2.0 * s * zr
                qc = tc * tc + dp * dp + zr * zr - ball_r * ball_r
                disc = qb * qb - 4.0 * qa * qc
                if disc >= 0.0:
                    t = (-qb - math.sqrt(disc)) / (2.0 * qa)
                    if 0.0 < t < t_best:
                        t_best, colour, robot = t, BALL_ID, -1
            r, c = ro + pix_row[i], pix_col[i]
            if robot >= 0:
                out[r, c, 0], out[r, c, 1], out[r, c, 2] = (
                    rob_rgb[robot, 0],
                    rob_rgb[robot, 1],
                    rob_rgb[robot, 2],
                )
            elif lit and colour <= WALL_ID:  # carpet or wall: lit where the ray lands
                gain = _land_gain(cam_x, cam_y, t_best, dir_x[k], dir_y[k], light_depth, inv_l2, inv_w2)
                for ch in range(3):
                    out[r, c, ch] = np.uint8(palette[colour, ch] * gain)
            else:
                out[r, c, 0], out[r, c, 1], out[r, c, 2] = (
                    const[colour, 0],
                    const[colour, 1],
                    const[colour, 2],
                )


@njit(cache=True)
def render_stack(
    stack, row0, omni, p_tab, o_tab, cams, robots, scene, ball_x, ball_y, ball_r, palette, light_depth,
    light_background=True,
):  # fmt: skip
    """Render every robot's camera into its band of ``stack`` (rows ``row0[k]`` on).

    ``p_tab``/``o_tab`` are the perspective and mirror :meth:`RayTable.kernel_args`,
    ``scene`` is :meth:`Scene.kernel_args`; ``cams`` is ``(n, 4)``: lens x, y, height and
    the robot index (whose body is not drawn); ``omni[k]`` picks the mirror table.
    """
    half_length, half_width = scene[3], scene[4]
    nr = robots.shape[0]
    # Colours whose light is the same all over them this frame, ready as bytes.
    const = np.empty((8, 3), np.uint8)
    gains = np.ones(8)
    gains[BALL_ID] = lighting_gain(ball_x, ball_y, light_depth, half_length, half_width)
    gains[BLUE_GOAL_ID] = gains[YELLOW_GOAL_ID] = lighting_gain(
        half_length, 0.0, light_depth, half_length, half_width
    )
    for i in range(8):
        for c in range(3):
            const[i, c] = np.uint8(min(palette[i, c] * gains[i], 255.0))
    rob_rgb = np.empty((nr, 3), np.uint8)
    for j in range(nr):
        gj = lighting_gain(robots[j, 0], robots[j, 1], light_depth, half_length, half_width)
        for c in range(3):
            rob_rgb[j, c] = np.uint8(min(palette[ROBOT_ID, c] * gj, 255.0))
    # Carpet and walls are lit per pixel only when asked: they are never a tracked colour
    # at any brightness the lighting gives, so a frame drawn only for the tracker skips it.
    lit = light_depth != 0.0 and light_background
    # Scratch per bearing, shared by every camera of the stack.
    nb = max(p_tab[0].shape[0], o_tab[0].shape[0])
    work = (
        np.empty(nb), np.empty(nb, np.int64), np.zeros(nb, np.int64), np.empty((nb, nr), np.int64),
        np.empty((nb, nr)), np.empty((nb, nr)), np.empty(nb), np.empty(nb), np.empty(nb), np.empty(nb),
    )  # fmt: skip
    for k in range(cams.shape[0]):
        j = int(cams[k, 3])
        # (Two calls rather than one on a table picked first: picking between the two
        # tuples made numba copy them for every camera, a quarter of the cost.)
        if omni[k]:
            render_rays(
                stack, row0[k], o_tab, cams[k, 0], cams[k, 1], cams[k, 2], robots[j, 2], scene, robots, j,
                ball_x, ball_y, ball_r, palette, const, rob_rgb, light_depth, lit, work,
            )  # fmt: skip
        else:
            render_rays(
                stack, row0[k], p_tab, cams[k, 0], cams[k, 1], cams[k, 2], robots[j, 2], scene, robots, j,
                ball_x, ball_y, ball_r, palette, const, rob_rgb, light_depth, lit, work,
            )  # fmt: skip


def robot_table(snapshot_robots: np.ndarray, specs) -> np.ndarray:
    """``(N, 6)`` x, y, heading, length, width, height of every robot body, for the kernels."""
    table = np.empty((len(specs), 6))
    table[:, :3] = snapshot_robots[:, :3]
    table[:, 3] = [s.length for s in specs]
    table[:, 4] = [s.width for s in specs]
    table[:, 5] = [s.camera_height for s in specs]
    return table
