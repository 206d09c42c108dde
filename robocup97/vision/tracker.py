"""The colour tracker: camera images -> colour regions -> blobs (the Fujitsu tracking board's job).

Pixels are classified by thresholds in HSV (OpenCV units), the colour space in which
uneven lighting mostly moves the *value* and leaves hue alone: red ball, blue goal,
yellow goal, black robots. The HSV test is evaluated by OpenCV once, at start-up, over
a 32-level-per-channel RGB cube, giving a lookup table; every frame then costs one
table look-up per pixel. Regions are found with OpenCV's connected components (8-way)
over the mask of all tracked colours (one call for every robot's image, on the rows
that hold a tracked colour); their sizes and boxes are summed from the horizontal runs
of each class that the classifying pass records, not pixel by pixel. The few regions
that join two colours (a robot in front of the goal) are flood-filled again within one
colour, so every blob is one connected region of one colour. Per robot image the
tracker keeps the largest ball region, the largest region of each goal colour and the
three largest black regions, and reports them in the blob layout of
:mod:`robocup97.vision.geometry` (the geometric fast path reports the same layout).

Several robots' images are tracked in one pass: they are stacked into one tall image,
one band per robot with a separator row between bands; the tracker treats everything
outside the bands as no colour, so no region joins two robots.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import cv2
import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.vision import geometry as g
from robocup97.vision.camera import OmniCamera, PerspectiveCamera

# The tracker's kernels inline the geometry's (the mirror's pixel features).
jitcache.guard(__file__)

NONE_CLASS, BALL_CLASS, BLUE_CLASS, YELLOW_CLASS, BLACK_CLASS = range(5)
#: Regions that re-splitting two-colour labels may create per frame (beyond: ignored).
SPLIT_ROOM = 256
N_CLASSES = 5
#: Bits per RGB channel of the lookup table (32 levels: 8-value steps; 32 KB, stays in cache).
LUT_BITS = 5


@dataclass(frozen=True)
class ColourThresholds:
    """HSV ranges of the tracked colours, in OpenCV units (H 0-179, S and V 0-255). All L.

    The ball's hue range wraps through 0 (red). ``*_min_v`` is where uneven lighting
    makes a colour fail: the ball at about 45 % of full light, the goals at about 45 %.
    """

    ball_hue: tuple[int, int] = (172, 8)
    ball_min_s: int = 110
    ball_min_v: int = 100
    blue_hue: tuple[int, int] = (100, 130)
    yellow_hue: tuple[int, int] = (18, 35)
    goal_min_s: int = 110
    goal_min_v: int = 90
    black_max_v: int = 36

    def classify_hsv(self, hsv: np.ndarray) -> np.ndarray:
        """Class id of each HSV pixel (``(..., 3)`` uint8) as uint8."""
        h, s, v = (hsv[..., i].astype(np.int32) for i in range(3))
        lo, hi = self.ball_hue
        ball_hue = (h >= lo) | (h <= hi) if lo > hi else (h >= lo) & (h <= hi)
        out = np.zeros(h.shape, np.uint8)
        out[v <= self.black_max_v] = BLACK_CLASS
        goal_ok = (s >= self.goal_min_s) & (v >= self.goal_min_v)
        out[goal_ok & (h >= self.blue_hue[0]) & (h <= self.blue_hue[1])] = BLUE_CLASS
        out[goal_ok & (h >= self.yellow_hue[0]) & (h <= self.yellow_hue[1])] = YELLOW_CLASS
        out[ball_hue & (s >= self.ball_min_s) & (v >= self.ball_min_v)] = BALL_CLASS
        return out


@njit(cache=True)
def lut_index(r, g_, b):
    shift = 8 - LUT_BITS
    return ((r >> shift) << (2 * LUT_BITS)) | ((g_ >> shift) << LUT_BITS) | (b >> shift)


@njit(cache=True)
def classify_stack(stack, lut, row0, rows, cols, cls, crow, runs):
    """Class id of every pixel of the robot bands of ``stack``, row-compacted, and its runs.

    ``cls`` receives the class image OpenCV labels (non-zero: a tracked colour), without
    the rows that cannot hold a region: stack rows go in aligned pairs, and a pair with
    no tracked colour is left out, except one such pair kept after each kept stretch so
    that no region joins another across the gap. (Pairs keep OpenCV's 2x2-block scan,
    and so its label numbering, the same as on the whole stack; labelling costs about
    the same per pixel whatever it holds, and most rows are carpet and walls.)
    ``crow[y]`` is the ``cls`` row of stack row ``y`` (-1: left out). Everything outside
    the bands (separator rows, columns past a band's width) is class 0, so no region
    joins two bands whatever the stack holds there. ``runs`` receives a row per horizontal
    run of one tracked class: band, band row, first and last-plus-one column, class,
    ``cls`` row. A run lies in one connected region, so region statistics need only the
    runs (the renders are flat colours: a few runs a row). Returns (runs, ``cls`` rows).
    """
    shift = 8 - LUT_BITS
    height = stack.shape[0]
    band = np.full(height, -1, np.int64)
    for k in range(row0.shape[0]):
        band[row0[k] : row0[k] + rows[k]] = k
    n, out_rows, gap_open = 0, 0, False
    for y0 in range(0, height, 2):
        first_run = n
        for y in range(y0, min(y0 + 2, height)):
            dst = out_rows + y - y0
            crow[y] = dst
            k = band[y]
            if k < 0:
                for x in range(cls.shape[1]):
                    cls[dst, x] = 0
                continue
            r, w = y - row0[k], cols[k]
            prev, x0 = 0, 0
            for x in range(w + 1):  # the column past the band (class 0) closes the last run
                c = 0
                if x < w:
                    q = (
                        (np.int64(stack[y, x, 0] >> shift) << (2 * LUT_BITS))
                        | (np.int64(stack[y, x, 1] >> shift) << LUT_BITS)
                        | np.int64(stack[y, x, 2] >> shift)
                    )
                    c = lut[q]
                    cls[dst, x] = c
                if c != prev:
                    if prev != 0:
                        runs[n, 0], runs[n, 1], runs[n, 2] = k, r, x0
                        runs[n, 3], runs[n, 4], runs[n, 5] = x, prev, dst
                        n += 1
                    prev, x0 = c, x
            for x in range(w, cls.shape[1]):
                cls[dst, x] = 0
        if n > first_run:  # a tracked colour in the pair: keep it
            out_rows += 2
            gap_open = True
        elif gap_open:  # the first empty pair after kept ones separates them from what follows
            out_rows += 2
            gap_open = False
        else:
            for y in range(y0, min(y0 + 2, height)):
                crow[y] = -1
    return n, min(out_rows, cls.shape[0])


@njit(cache=True)
def blob_stats(
    labels, cls, crow, n_labels, runs, n_runs, row0, omni, target_cls, own_cls, persp, mirror, polar, out
):
    """Blobs of every robot band of a labelled stack, into ``out`` (n, 6, 13).

    ``labels`` are OpenCV's connected-component labels of the tracked-colour mask
    ``cls``, ``crow`` the row of ``cls`` of each stack row and ``runs[:n_runs]`` the runs
    (:func:`classify_stack`); robot ``k`` owns stack rows ``row0[k]`` on. ``persp`` = (f, u0,
    v_horizon), ``mirror`` = (radius, elevation_min, elevation_max), ``polar`` the
    mirror's pixel bearings and radii (:func:`geometry.mirror_polar`).
    """
    f, u0, vh = persp
    radius, emin, emax = mirror
    # Keys are label * N_CLASSES + class; room is left for the regions of re-split labels.
    cap = n_labels + SPLIT_ROOM
    nk = cap * N_CLASSES
    count = np.zeros(nk, np.int64)
    minx = np.full(nk, 1 << 30, np.int64)
    maxx = np.full(nk, -1, np.int64)
    miny = np.full(nk, 1 << 30, np.int64)
    maxy = np.full(nk, -1, np.int64)
    owner = np.full(nk, -1, np.int64)
    n = row0.shape[0]
    for i in range(n_runs):
        k, r, x0, x1, c = runs[i, 0], runs[i, 1], runs[i, 2], runs[i, 3], runs[i, 4]
        key = labels[runs[i, 5], x0] * N_CLASSES + c
        count[key] += x1 - x0
        minx[key] = min(minx[key], x0)
        maxx[key] = max(maxx[key], x1 - 1)
        miny[key] = min(miny[key], r)
        maxy[key] = max(maxy[key], r)
        owner[key] = k
    # A label holding two colours (OpenCV joined regions that touch across colours, e.g.
    # a robot on either side of the goal) is flood-filled again within one colour; each
    # region gets a fresh label and its own statistics.
    next_lab = n_labels
    stack_y = np.empty(0, np.int64)
    stack_x = np.empty(0, np.int64)
    for lab in range(1, n_labels):
        present, k = 0, -1
        bx0, bx1, by0, by1 = 1 << 30, -1, 1 << 30, -1
        for c in range(1, N_CLASSES):
            key = lab * N_CLASSES + c
            if count[key] > 0:
                present += 1
                k = owner[key]
                bx0, bx1 = min(bx0, minx[key]), max(bx1, maxx[key])
                by0, by1 = min(by0, miny[key]), max(by1, maxy[key])
        if present < 2:
            continue
        for c in range(1, N_CLASSES):
            count[lab * N_CLASSES + c] = 0
        size = (bx1 - bx0 + 1) * (by1 - by0 + 1)
        if stack_y.shape[0] < size:
            stack_y = np.empty(size, np.int64)
            stack_x = np.empty(size, np.int64)
        # The label's rows are all kept and consecutive in cls (each holds some of it).
        base = crow[row0[k] + by0] - by0
        for r in range(by0, by1 + 1):
            for x in range(bx0, bx1 + 1):
                if labels[base + r, x] != lab or next_lab >= cap:
                    continue
                c = cls[base + r, x]
                new = next_lab
                next_lab += 1
                key = new * N_CLASSES + c
                owner[key] = k
                labels[base + r, x] = new
                stack_y[0], stack_x[0] = r, x
                top = 1
                while top > 0:
                    top -= 1
                    yy, xx = stack_y[top], stack_x[top]
                    count[key] += 1
                    minx[key], maxx[key] = min(minx[key], xx), max(maxx[key], xx)
                    miny[key], maxy[key] = min(miny[key], yy), max(maxy[key], yy)
                    for dy in range(-1, 2):
                        for dx in range(-1, 2):
                            ny, nx = yy + dy, xx + dx
                            if ny < by0 or ny > by1 or nx < bx0 or nx > bx1:
                                continue
                            if labels[base + ny, nx] == lab and cls[base + ny, nx] == c:
                                labels[base + ny, nx] = new
                                stack_y[top], stack_x[top] = ny, nx
                                top += 1
    nk = next_lab * N_CLASSES
    # Largest region per robot and slot.
    best = np.full((n, g.N_SLOTS), -1, np.int64)
    for key in range(N_CLASSES, nk):
        k = owner[key]
        if k < 0 or count[key] < g.MIN_AREA:
            continue
        c = key % N_CLASSES
        if c == BALL_CLASS:
            slots = (g.SLOT_BALL, g.SLOT_BALL)
        elif c == target_cls[k]:
            slots = (g.SLOT_TARGET, g.SLOT_TARGET)
        elif c == own_cls[k]:
            slots = (g.SLOT_OWN, g.SLOT_OWN)
        elif c == BLACK_CLASS:
            slots = (g.SLOT_ROBOTS, g.N_SLOTS - 1)
        else:
            continue
        # Insert into the slot range, keeping it sorted by count (largest first).
        cand = key
        for s in range(slots[0], slots[1] + 1):
            cur = best[k, s]
            if cur < 0 or count[cand] > count[cur]:
                best[k, s] = cand
                cand = cur
                if cand < 0:
                    break
    # The runs of each band (they come band by band); after the re-split every run lies
    # in one final label, so a blob's pixels are the runs with its key.
    band_runs = np.zeros(n + 1, np.int64)
    for i in range(n_runs):
        band_runs[runs[i, 0] + 1] = i + 1
    for k in range(n):
        band_runs[k + 1] = max(band_runs[k + 1], band_runs[k])
    for k in range(n):
        for s in range(g.N_SLOTS):
            o = out[k, s]
            for q in range(g.BLOB_SIZE):
                o[q] = 0.0
            key = best[k, s]
            if key < 0:
                continue
            x0, x1, y0, y1 = minx[key], maxx[key] + 1, miny[key], maxy[key] + 1
            o[g.SEEN] = 1.0
            o[g.X0], o[g.X1], o[g.Y0], o[g.Y1] = x0, x1, y0, y1
            o[g.AREA] = count[key]
            if omni[k]:
                mask = np.zeros((y1 - y0, x1 - x0), np.bool_)
                for i in range(band_runs[k], band_runs[k + 1]):
                    r, a, b = runs[i, 1], runs[i, 2], runs[i, 3]
                    if labels[runs[i, 5], a] * N_CLASSES + runs[i, 4] == key:
                        mask[r - y0, a - x0 : b - x0] = True
                g.omni_mask_features(mask, x0, y0, radius, emin, emax, polar, o)
            else:
                o[g.CX], o[g.CY] = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
                o[g.BEARING], o[g.ELEVATION] = g.persp_direction(o[g.CX], o[g.CY], f, u0, vh)
                # Mean column height over the left and right halves of the blob (columns
                # x < mid and x > mid, mid = (x0 + x1 - 1) / 2): its pixels on either side
                # over the number of columns there, counted run by run.
                m = x0 + x1 - 1  # 2 * mid
                left_end, right_start = (m - 1) // 2 + 1, m // 2 + 1
                sl, sr = 0.0, 0.0
                for i in range(band_runs[k], band_runs[k + 1]):
                    r, a, b = runs[i, 1], runs[i, 2], runs[i, 3]
                    if labels[runs[i, 5], a] * N_CLASSES + runs[i, 4] == key:
                        sl += max(min(b, left_end) - a, 0)
                        sr += max(b - max(a, right_start), 0)
                nl, nr = max(min(x1, left_end) - x0, 0), max(x1 - max(x0, right_start), 0)
                o[g.LEFT_H] = sl / nl if nl else y1 - y0
                o[g.RIGHT_H] = sr / nr if nr else y1 - y0
                o[g.SPAN] = max(y1 - y0, x1 - x0) if s == g.SLOT_BALL else y1 - y0


class ColourTracker:
    """HSV colour tracker over stacked robot images (see the module docstring)."""

    def __init__(
        self,
        thresholds: ColourThresholds | None = None,
        perspective: PerspectiveCamera | None = None,
        mirror: OmniCamera | None = None,
    ) -> None:
        from robocup97.vision.camera import ATTACKER_CAMERA, GOALIE_CAMERA

        self.thresholds = thresholds or ColourThresholds()
        self.perspective = perspective or ATTACKER_CAMERA
        self.mirror = mirror or GOALIE_CAMERA
        p, m = self.perspective, self.mirror
        self._persp = (p.focal, p.centre_u, p.horizon_v)
        self._mirror = (m.radius, m.elevation_min, m.elevation_max)
        self._polar = g.mirror_polar(m)
        #: Per-frame work arrays (class ids, labels, their rows, runs), kept while the stack keeps its shape.
        self._buffers: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None

    @cached_property
    def lut(self) -> np.ndarray:
        """Class id of every quantised RGB colour (:data:`LUT_BITS`), from OpenCV's HSV conversion."""
        levels = (np.arange(1 << LUT_BITS) << (8 - LUT_BITS)) + (1 << (7 - LUT_BITS))
        r, g_, b = np.meshgrid(levels, levels, levels, indexing="ij")
        rgb = np.stack([r, g_, b], axis=-1).reshape(-1, 1, 3).astype(np.uint8)
        hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)
        return np.ascontiguousarray(self.thresholds.classify_hsv(hsv).reshape(-1))

    def classify_rgb(self, rgb: tuple[float, float, float]) -> int:
        """Class id the tracker gives one RGB colour (used to apply lighting to the fast path)."""
        r, g_, b = (int(min(max(round(v), 0), 255)) for v in rgb)
        return int(self.lut[lut_index(r, g_, b)])

    def track_stack(
        self,
        stack: np.ndarray,
        row0: np.ndarray,
        rows: np.ndarray,
        cols: np.ndarray,
        omni: np.ndarray,
        target_cls: np.ndarray,
        own_cls: np.ndarray,
        out: np.ndarray | None = None,
    ) -> np.ndarray:
        """Blobs ``(n, 6, 13)`` of the ``n`` robot bands of an RGB ``stack`` (uint8 ``(R, C, 3)``)."""
        if self._buffers is None or self._buffers[0].shape != stack.shape[:2]:
            shape = stack.shape[:2]
            runs = np.empty((shape[0] * shape[1], 6), np.int32)  # at most one run per pixel
            self._buffers = (
                np.empty(shape, np.uint8), np.empty(shape, np.int32), np.empty(shape[0], np.int64), runs,
            )  # fmt: skip
        cls, labels, crow, runs = self._buffers
        n_runs, n_rows = classify_stack(stack, self.lut, row0, rows, cols, cls, crow, runs)
        n_labels = 1
        if n_rows:  # (OpenCV labels into the buffer, which it returns)
            n_labels, labels = cv2.connectedComponents(
                cls[:n_rows], labels[:n_rows], connectivity=8, ltype=cv2.CV_32S
            )
        if out is None:
            out = np.empty((len(row0), g.N_SLOTS, g.BLOB_SIZE))
        blob_stats(
            labels, cls, crow, n_labels, runs, n_runs, row0, omni, target_cls, own_cls, self._persp,
            self._mirror, self._polar, out,
        )  # fmt: skip
        return out

    def track(self, image: np.ndarray, omni: bool, target_cls: int, own_cls: int) -> np.ndarray:
        """Blobs ``(6, 13)`` of one RGB image (uint8 ``(H, W, 3)``)."""
        if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
            raise ValueError(f"track: image must be uint8 (H, W, 3), got {image.dtype} {image.shape}")
        h, w = image.shape[:2]
        out = self.track_stack(
            np.ascontiguousarray(image), np.array([0]), np.array([h]), np.array([w]), np.array([omni]),
            np.array([target_cls]), np.array([own_cls]),
        )  # fmt: skip
        return out[0]
