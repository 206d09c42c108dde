"""The geometric fast path and the pixel path agree on the discrete state (issue: >= 97 %)."""

from __future__ import annotations

from robocup97.vision.agreement import compare_paths


def test_paths_agree_on_thousands_of_random_poses(capsys):
    result = compare_paths(400, seed=2024)
    with capsys.disabled():
        print("\n" + result.summary())
    assert result.compared == 4000
    assert result.rate >= 0.97, result.summary()


def test_paths_agree_with_robocup97_noise():
    result = compare_paths(150, seed=11, noise="robocup97")
    assert result.rate >= 0.97, result.summary()
