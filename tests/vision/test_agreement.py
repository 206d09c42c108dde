"""The geometric fast path and the pixel path agree on the discrete state (issue: >= 97 %),
and on the blobs themselves: their area, size and place, which no state reads."""

from __future__ import annotations

import numpy as np
import pytest

from robocup97.vision.agreement import BLOB_OBJECTS, compare_paths


@pytest.fixture(scope="module")
def clean():
    return compare_paths(400, seed=2024)


def test_paths_agree_on_thousands_of_random_poses(clean, capsys):
    with capsys.disabled():
        print("\n" + clean.summary())
    assert clean.compared == 4000
    assert clean.rate >= 0.97, clean.summary()


def test_paths_agree_with_robocup97_noise():
    result = compare_paths(150, seed=11, noise="robocup97")
    assert result.rate >= 0.97, result.summary()


#: The largest robot on the mirror is worked out analytically, and counted on the pixel
#: grid only near a state boundary: its blob is close, not equal (measured on these poses:
#: area median 1.02, tenth to ninetieth percentile 0.98-1.20; centre within 1.8 px).
APPROXIMATE = {("mirror", "largest robot")}


@pytest.mark.parametrize("camera", ["wide lens", "mirror"])
@pytest.mark.parametrize("obj", list(BLOB_OBJECTS))
def test_paths_agree_on_the_blob_values(clean, camera, obj):
    fast_area, pixel_area = clean.blob_field(camera, obj, "area")
    both = len(fast_area)
    assert both >= 300 and clean.seen_by_one[(camera, obj)] <= 0.01 * both  # seen on both paths
    area, span = fast_area / pixel_area, np.divide(*clean.blob_field(camera, obj, "span"))
    close = 0.05 if (camera, obj) in APPROXIMATE else 0.01
    assert abs(np.median(area) - 1.0) <= close and abs(np.median(span) - 1.0) <= close, (camera, obj)
    assert np.percentile(area, 10) >= 0.9 and np.percentile(area, 90) <= (1.25 if close > 0.01 else 1.05)
    for name, pixels in (("cx", 0.5), ("cy", 0.5), ("x0", 1.0), ("y1", 1.0)):
        fast, tracked = clean.blob_field(camera, obj, name)
        assert np.median(np.abs(fast - tracked)) <= (pixels if close == 0.01 else 2.0), (camera, obj, name)
    bearing = np.subtract(*clean.blob_field(camera, obj, "bearing"))
    assert np.percentile(np.abs(bearing), 90) <= (0.01 if close == 0.01 else 0.1)
