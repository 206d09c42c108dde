"""Small kernels both cameras share."""

from __future__ import annotations

from robocup97.vision.geometry.common import _row_col


def test_row_col_is_divmod_for_every_pixel_and_at_large_multiples_of_the_width():
    # Python's divmod is the reference. Width 49 is one where the plain product
    # int(p * (1 / 49)) falls just short of a whole row at p = 49 (as it does at one in
    # twenty multiples of the widths below 2000), so dropping the half-pixel fails here;
    # 96 is the mirror's width.
    for size in (1, 49, 96, 97):
        inv = 1.0 / size
        for p in range(size * size):
            assert _row_col(p, size, inv) == divmod(p, size), (p, size)
        for k in (10**6, 10**9, 2**40 // size):
            for p in (k * size - 1, k * size, k * size + 1):
                assert _row_col(p, size, inv) == divmod(p, size), (p, size)
