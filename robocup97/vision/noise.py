"""What spoils a robot's picture: the UHF video link (bursty dropouts) and uneven hall lighting.

The Trackies lost goals to "noise on image transmission and uneven lighting condition on
the field. Especially there were a plenty of noise sources around the field and the image
became black and white so often" (paper, section 7). Two effects, named in profiles:

* **The link** (remote-brain robots only; on-board cameras have no radio link): a
  Gilbert-Elliott channel per robot, a two-state Markov chain (good / bad) stepped once
  per frame. A frame sent while the channel is bad is corrupted in one of three ways:
  *black and white* (the colour carrier is lost: every pixel becomes its luma, so the
  tracker finds no coloured region; black robots stay black), *snow* (a fraction of the
  pixels are replaced by bright noise), or *repeat* (the frame is lost and the receiver
  shows the last one again). The long-run fraction of bad frames is
  ``p_bad / (p_bad + p_good)`` and a burst lasts ``1 / p_good`` frames on average.
* **Lighting** (everyone): the light falls off towards the walls, down to ``1 - depth``
  in the corners (:func:`robocup97.vision.renderer.lighting_gain`); colour thresholds can
  fail near the edges.

The same corruption sequence drives both vision paths: the pixel path corrupts the
image, the geometric path applies the equivalent effect to the blobs (no colour blob in
a black-and-white frame; snow thins every blob by the snow density; a repeat returns
the last frame's blobs).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit

from robocup97 import jitcache
from robocup97.vision import geometry as g

# The link kernels read the geometry's blob layout.
jitcache.guard(__file__)

CLEAN_FRAME, BLACK_AND_WHITE, SNOW, REPEAT = range(4)
FRAME_KINDS: tuple[str, ...] = ("clean", "black_and_white", "snow", "repeat")


@dataclass(frozen=True)
class LinkNoise:
    """A Gilbert-Elliott video link: per-frame transition probabilities and what bad frames do."""

    #: P(good -> bad) per frame.
    p_bad: float = 0.0
    #: P(bad -> good) per frame.
    p_good: float = 1.0
    #: How a bad frame is spoilt: probabilities of black-and-white, snow and repeat (sum 1).
    black_and_white: float = 1.0
    snow: float = 0.0
    repeat: float = 0.0
    #: Fraction of pixels replaced in a snow frame.
    snow_density: float = 0.15

    def __post_init__(self) -> None:
        for name in ("p_bad", "p_good", "black_and_white", "snow", "repeat", "snow_density"):
            v = getattr(self, name)
            if not 0.0 <= v <= 1.0:
                raise ValueError(f"LinkNoise.{name} must be a probability in [0, 1], got {v!r}")
        if self.p_good == 0.0 and self.p_bad > 0.0:
            raise ValueError("LinkNoise.p_good must be > 0 when p_bad > 0 (the link would stay bad forever)")
        total = self.black_and_white + self.snow + self.repeat
        if abs(total - 1.0) > 1e-9:
            raise ValueError(f"LinkNoise: black_and_white + snow + repeat must be 1, got {total!r}")

    @property
    def bad_fraction(self) -> float:
        """Long-run fraction of frames sent while the channel is bad (all of them corrupted)."""
        return 0.0 if self.p_bad == 0.0 else self.p_bad / (self.p_bad + self.p_good)

    @property
    def mean_burst_frames(self) -> float:
        return 1.0 / self.p_good if self.p_good > 0 else float("inf")


@dataclass(frozen=True)
class Lighting:
    """Uneven hall lighting: brightness ``1 - depth`` in the corners, 1 on the centre spot."""

    depth: float = 0.0

    def __post_init__(self) -> None:
        if not 0.0 <= self.depth < 1.0:
            raise ValueError(f"Lighting.depth must be in [0, 1), got {self.depth!r}")


@dataclass(frozen=True)
class NoiseProfile:
    """A named combination of link noise and lighting (pass its name as the env's ``noise``)."""

    name: str
    link: LinkNoise = field(default_factory=LinkNoise)
    lighting: Lighting = field(default_factory=Lighting)
    description: str = ""


def robocup97_profile(settings: dict[str, float] | None = None) -> NoiseProfile:
    """The ``robocup97`` profile (all L): its link's share of bad frames and spell length are
    knobs of the calibration (:mod:`robocup97.calibration`: the shipped calibrated values,
    with ``settings`` on top). Their priors read "so often" as a bad spell every few
    seconds: p_bad = 0.01 per frame (a mean good run of 100 frames, 3.3 s), bursts of
    1 / 0.1 = 10 frames (0.33 s), so 1/11 = 9.1 % of the frames are bad. "Became black and
    white" is the commonest failure (60 %), snow 30 %, lost frames 10 %. The hall's
    1000-2000 lux (FACTS 4) is a 2:1 spread: depth 0.5.
    """
    from robocup97 import calibration

    link = calibration.noise_settings(settings or {})
    share = link["p_bad"] / (link["p_bad"] + link["p_good"])
    return NoiseProfile(
        "robocup97",
        LinkNoise(black_and_white=0.6, snow=0.3, repeat=0.1, snow_density=0.15, **link),
        Lighting(depth=0.5),
        description=f"RoboCup-97 hall: bursty UHF link ({100 * share:.1f} % bad frames, mostly black "
        "and white), uneven light",
    )


#: The shipped profiles by name: ``clean`` and ``robocup97`` (:func:`robocup97_profile`).
PROFILES: dict[str, NoiseProfile] = {
    "clean": NoiseProfile("clean", description="perfect link, even lighting"),
    "robocup97": robocup97_profile(),
}


def register(p: NoiseProfile) -> str:
    """Make profile ``p`` known by its name in this process (for example a calibration
    trial's variant of ``robocup97``); the shipped names cannot be replaced."""
    if not isinstance(p, NoiseProfile):
        raise ValueError(f"register: expected a NoiseProfile, got {p!r}")
    if p.name in ("clean", "robocup97") and PROFILES[p.name] != p:
        raise ValueError(f"register: the shipped profile {p.name!r} cannot be replaced")
    PROFILES[p.name] = p
    return p.name


def profile(name: str | NoiseProfile) -> NoiseProfile:
    """The profile called ``name`` (or ``name`` itself if it is a :class:`NoiseProfile`)."""
    if isinstance(name, NoiseProfile):
        return name
    try:
        return PROFILES[name]
    except (KeyError, TypeError):
        raise ValueError(f"unknown noise profile {name!r}; expected one of: {', '.join(PROFILES)}") from None


class LinkChannel:
    """The video links of a group of robots, stepped once per frame, from one generator.

    ``remote[k]`` says robot ``k`` sends its picture over the radio; on-board robots are
    never corrupted. Every step draws the same two uniforms per robot whatever the
    outcome, so the sequence depends only on the seed.
    """

    def __init__(
        self,
        link: LinkNoise,
        remote: np.ndarray,
        rng: np.random.Generator,
        store: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> None:
        self.link = link
        self.remote = np.asarray(remote, dtype=bool)
        self.rng = rng
        n = len(self.remote)
        #: Each link's state (bad or not) and its corrupted frames so far: in ``store``, a
        #: bool and an int64 array of ``n`` (views of a caller's buffers), when given.
        self.bad, self.corrupted_frames = (
            store if store is not None else (np.empty(n, bool), np.empty(n, np.int64))
        )
        # Start in the stationary distribution so a match's first seconds are typical.
        self.bad[:] = (rng.random(n) < link.bad_fraction) & self.remote
        self.corrupted_frames[:] = 0
        c = np.cumsum([link.black_and_white, link.snow, link.repeat])
        #: Cumulative shares of the bad-frame kinds (black and white, snow, repeat).
        self.cuts = c / c[-1]
        self._block = np.empty((0, n, 2))
        self._next = 0

    #: Frames of uniforms drawn at once (the stream is the same as drawing frame by frame).
    BLOCK = 512

    def next_uniforms(self) -> np.ndarray:
        """The next frame's two uniforms per robot, for :func:`step_links` (advances the stream)."""
        if self._next >= len(self._block):
            self._block = self.rng.random((self.BLOCK, len(self.remote), 2))
            self._next = 0
        self._next += 1
        return self._block[self._next - 1]

    def step(self) -> np.ndarray:
        """This frame's kind per robot (:data:`FRAME_KINDS` indices) as int64 ``(n,)``."""
        kinds = np.empty(len(self.remote), np.int64)
        step_links(
            self.next_uniforms(), self.bad, self.remote, self.link.p_bad, self.link.p_good, self.cuts, kinds,
            self.corrupted_frames,
        )  # fmt: skip
        return kinds


@njit(cache=True)
def step_links(u, bad, remote, p_bad, p_good, cuts, kinds, corrupted):
    """One frame of every Gilbert-Elliott link (in place): state flips, then the frame's kind."""
    for k in range(bad.shape[0]):
        flip = u[k, 0] < p_good if bad[k] else u[k, 0] < p_bad
        bad[k] = (bad[k] != flip) and remote[k]
        if not bad[k]:
            kinds[k] = CLEAN_FRAME
            continue
        kind = BLACK_AND_WHITE
        while kind < REPEAT and u[k, 1] >= cuts[kind - 1]:
            kind += 1
        kinds[k] = kind
        corrupted[k] += 1


@njit(cache=True)
def corrupt_stack(stack, prev, row0, rows, cols, kinds, snow, density):
    """Apply each robot's frame kind to its band of the RGB ``stack`` in place.

    ``prev`` is the last delivered stack (for repeats); ``snow`` holds uniforms, one per
    pixel of the stack, read only in snow frames.
    """
    for k in range(row0.shape[0]):
        kind = kinds[k]
        if kind == CLEAN_FRAME:
            continue
        for r in range(row0[k], row0[k] + rows[k]):
            for c in range(cols[k]):
                if kind == REPEAT:
                    for ch in range(3):
                        stack[r, c, ch] = prev[r, c, ch]
                elif kind == BLACK_AND_WHITE:
                    y = 0.299 * stack[r, c, 0] + 0.587 * stack[r, c, 1] + 0.114 * stack[r, c, 2]
                    v = np.uint8(min(y + 0.5, 255.0))
                    for ch in range(3):
                        stack[r, c, ch] = v
                else:
                    u = snow[r, c]
                    if u < density:
                        v = np.uint8(160.0 + 95.0 * u / density)
                        for ch in range(3):
                            stack[r, c, ch] = v


@njit(cache=True)
def corrupt_blobs(blobs, prev, kinds, density):
    """The geometric path's equivalent of :func:`corrupt_stack`, on blobs ``(n, 6, 13)`` in place."""
    for k in range(blobs.shape[0]):
        kind = kinds[k]
        if kind == REPEAT:
            # Element by element: a slice copy compiles a shape-error path (seconds of a cold start).
            for s in range(blobs.shape[1]):
                for f in range(blobs.shape[2]):
                    blobs[k, s, f] = prev[k, s, f]
        elif kind == BLACK_AND_WHITE:
            for s in range(g.SLOT_ROBOTS):
                blobs[k, s, :] = 0.0
        elif kind == SNOW:
            for s in range(g.N_SLOTS):
                blobs[k, s, g.AREA] *= 1.0 - density
                if blobs[k, s, g.AREA] < g.MIN_AREA:
                    blobs[k, s, :] = 0.0
