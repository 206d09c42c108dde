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
