"""The link noise: clean never corrupts, robocup97 corrupts what its parameters imply, seeded."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robocup97.field import ATTACKER, VisionLink
from robocup97.vision import geometry as g
from robocup97.vision import noise as nz
from robocup97.vision.sight import Sight
from tests.vision.test_camera import SPECS, snapshot


def kinds(profile, frames, seed=0, remote=None):
    remote = np.ones(10, bool) if remote is None else remote
    link = nz.LinkChannel(nz.profile(profile).link, remote, np.random.default_rng(seed))
    return np.array([link.step() for _ in range(frames)])


def test_clean_never_corrupts():
    assert not kinds("clean", 5000).any()


def test_robocup97_corrupts_the_fraction_its_parameters_imply():
    link = nz.PROFILES["robocup97"].link
    frames = 30000
    k = kinds("robocup97", frames)
    bad = (k != nz.CLEAN_FRAME).mean()
    # Bursty frames are correlated: the standard error grows by sqrt((1 + rho) / (1 - rho)),
    # rho = 1 - p_bad - p_good the chain's lag-1 correlation.
    p = link.bad_fraction
    rho = 1.0 - link.p_bad - link.p_good
    se = math.sqrt(p * (1 - p) / k.size * (1 + rho) / (1 - rho))
    assert abs(bad - p) < 4 * se
    # Kinds of bad frames in their stated proportions.
    spoilt = k[k != nz.CLEAN_FRAME]
    for kind, share in (
        (nz.BLACK_AND_WHITE, link.black_and_white),
        (nz.SNOW, link.snow),
        (nz.REPEAT, link.repeat),
    ):
        assert abs((spoilt == kind).mean() - share) < 0.03
    # Bursts last 1 / p_good frames on average.
    runs = np.diff(np.flatnonzero(np.diff(np.r_[0, (k[:, 0] != 0).astype(int), 0])))[::2]
    assert abs(runs.mean() - link.mean_burst_frames) < 0.2 * link.mean_burst_frames


def test_same_seed_same_sequence_and_onboard_robots_are_never_corrupted():
    assert np.array_equal(kinds("robocup97", 2000, seed=5), kinds("robocup97", 2000, seed=5))
    assert not np.array_equal(kinds("robocup97", 2000, seed=5), kinds("robocup97", 2000, seed=6))
    remote = np.array([True] * 5 + [False] * 5)
    k = kinds("robocup97", 3000, remote=remote)
    assert k[:, :5].any() and not k[:, 5:].any()


@pytest.mark.parametrize("path", ["geometric", "pixels"])
def test_black_and_white_frame_gives_no_colour_blobs_on_either_path(path):
    snap = snapshot({1: (2.0, 0.0, 0.0)}, (2.6, -0.2))
    always_bw = nz.NoiseProfile("bw", nz.LinkNoise(p_bad=1.0, p_good=0.5, black_and_white=1.0))
    sight = Sight(SPECS, [1], snap.world, always_bw, path)
    sight.reset(np.random.default_rng(0))
    for _ in range(20):
        sight.step(snap)
        if sight.kinds[0] == nz.BLACK_AND_WHITE:
            break
    assert sight.kinds[0] == nz.BLACK_AND_WHITE
    assert not sight.blobs[0, : g.SLOT_ROBOTS, g.SEEN].any()
    clean = Sight(SPECS, [1], snap.world, "clean", path)
    clean.reset(np.random.default_rng(0))
    clean.step(snap)
    assert clean.blobs[0, g.SLOT_BALL, g.SEEN] and clean.blobs[0, g.SLOT_TARGET, g.SEEN]


def test_onboard_robot_sees_clean_frames_in_a_noisy_hall():
    specs = list(SPECS)
    specs[1] = ATTACKER.__class__(vision=VisionLink.ONBOARD)
    snap = snapshot({1: (2.0, 0.0, 0.0), 2: (0.0, 0.0, 0.0)}, (2.6, -0.2))
    sight = Sight(tuple(specs), [1, 2], snap.world, "robocup97")
    sight.reset(np.random.default_rng(1))
    counts = np.zeros(2, int)
    for _ in range(1500):
        sight.step(snap)
        counts += sight.kinds != nz.CLEAN_FRAME
    assert counts[0] == 0 and counts[1] > 0
    assert np.array_equal(sight.corrupted_frames, counts)


def test_profiles_and_bad_settings_are_named():
    assert set(nz.PROFILES) >= {"clean", "robocup97"}
    with pytest.raises(ValueError, match="unknown noise profile 'loud'"):
        nz.profile("loud")
    with pytest.raises(ValueError, match="p_bad"):
        nz.LinkNoise(p_bad=1.5)
    with pytest.raises(ValueError, match="must be 1"):
        nz.LinkNoise(black_and_white=0.5)
    with pytest.raises(ValueError, match="depth"):
        nz.Lighting(depth=1.0)


def test_a_repeated_frame_shows_the_last_delivered_image():
    snap = snapshot({1: (2.0, 0.0, 0.0)}, (2.6, -0.2))
    moved = snapshot({1: (2.0, 0.0, 0.3)}, (2.6, -0.2))
    repeats = nz.NoiseProfile("rep", nz.LinkNoise(p_bad=0.5, p_good=0.5, black_and_white=0.0, repeat=1.0))
    sight = Sight(SPECS, [1], snap.world, repeats, "pixels")
    sight.reset(np.random.default_rng(2))
    seen = 0
    last = None
    for k in range(60):
        sight.step(snap if k % 2 else moved)
        image = sight.images()[0]
        if sight.kinds[0] == nz.REPEAT:
            assert np.array_equal(image, last)
            seen += 1
        last = image
    assert seen > 5


def test_a_new_channel_starts_in_the_stationary_share_of_bad_links():
    # The chain's stationary share of bad links is p_bad / (p_bad + p_good): 0.05 / 0.2 = 1/4
    # here. Catches a channel that starts every link good (a match's first seconds clean)
    # or bad, or draws the start the wrong way round (3/4); on-board links never start bad.
    n = 40_000
    link = nz.LinkNoise(p_bad=0.05, p_good=0.15)
    remote = np.arange(n) % 4 != 0  # every fourth robot on-board
    channel = nz.LinkChannel(link, remote, np.random.default_rng(1))
    share = channel.bad[remote].mean()
    assert abs(share - 0.25) < 4 * math.sqrt(0.25 * 0.75 / remote.sum())
    assert not channel.bad[~remote].any()


def test_the_first_frame_of_every_spell_is_spoilt_in_the_stated_shares():
    # A link that turns bad on its first frame (p_bad = 1 from a good start) spoils that
    # frame as black-and-white, snow or a repeat with the probabilities given, and counts it.
    # Catches the kind drawn from the wrong cut (shares shifted by one kind) or a spell's
    # first frame delivered clean.
    n = 30_000
    link = nz.LinkNoise(p_bad=1.0, p_good=0.5, black_and_white=0.5, snow=0.2, repeat=0.3)
    channel = nz.LinkChannel(link, np.ones(n, bool), np.random.default_rng(2))
    channel.bad[:] = False
    first = channel.step()
    tol = 4 * math.sqrt(0.25 / n)
    for kind, share in ((nz.BLACK_AND_WHITE, 0.5), (nz.SNOW, 0.2), (nz.REPEAT, 0.3)):
        assert abs((first == kind).mean() - share) < tol, nz.FRAME_KINDS[kind]
    assert channel.corrupted_frames.sum() == n
    # Next frame: half the links recover (p_good = 1/2) and a clean frame is not counted.
    second = channel.step()
    assert abs((second == nz.CLEAN_FRAME).mean() - 0.5) < tol
    assert channel.corrupted_frames.sum() == n + np.count_nonzero(second)


#: Golden run: the first 40 frames of a fixed-seed channel of four links (robot 3 on-board),
#: one row of frame kinds a link (0 clean, 1 black and white, 2 snow, 3 repeat). It pins the
#: whole stream (the start draw, the block of uniforms, the flips, the kind cuts), so a change
#: here changes every match's corruption and every result with the 1997 link: it must be
#: deliberate. Regenerate by printing `_golden_frames()` and say why in the commit.
GOLDEN_FRAMES = (
    "0000001111211120000000112110000100000031",
    "0200000000000220000000000000000000000000",
    "1110111100000000000000000000000000000002",
    "0000000000000000000000000000000000000000",
)


def _golden_frames() -> tuple[str, ...]:
    link = nz.LinkNoise(p_bad=0.1, p_good=0.25, black_and_white=0.6, snow=0.3, repeat=0.1)
    channel = nz.LinkChannel(link, np.array([True, True, True, False]), np.random.default_rng(1997))
    frames = np.array([channel.step() for _ in range(40)])
    return tuple("".join(map(str, row)) for row in frames.T)


def test_a_fixed_seed_channel_gives_the_golden_first_frames():
    assert _golden_frames() == GOLDEN_FRAMES


def test_a_channel_given_a_store_keeps_its_state_there_with_the_golden_frames():
    # The store (views of a caller's buffers, as Sight packs them for its compiled frame)
    # holds the links' state and counts: the same golden stream, each link's count the
    # number of its spoilt frames in that stream, and nothing written outside the views.
    # Catches a channel that keeps its own arrays beside the store (the compiled frame
    # would read stale links) or does not clear the counts it is handed.
    link = nz.LinkNoise(p_bad=0.1, p_good=0.25, black_and_white=0.6, snow=0.3, repeat=0.1)
    flags, counts = np.ones(6, bool), np.full(6, 99, np.int64)
    store = (flags[1:5], counts[1:5])
    channel = nz.LinkChannel(
        link, np.array([True, True, True, False]), np.random.default_rng(1997), store=store
    )
    assert channel.bad is store[0] and channel.corrupted_frames is store[1]
    frames = np.array([channel.step() for _ in range(40)])
    assert tuple("".join(map(str, row)) for row in frames.T) == GOLDEN_FRAMES
    assert counts[1:5].tolist() == [sum(c != "0" for c in row) for row in GOLDEN_FRAMES]
    assert counts[0] == counts[5] == 99 and flags[0] and flags[5]
