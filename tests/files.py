"""Test helper: the ways a file gets damaged on disk or on its way (truncated anywhere, bytes flipped)."""

from __future__ import annotations


def _flipped(data: bytes, start: int, count: int = 64) -> bytes:
    out = bytearray(data)
    for k in range(start, min(start + count, len(out))):
        out[k] ^= 0x5A
    return bytes(out)


def damaged(data: bytes) -> dict[str, bytes]:
    """The ways a log file gets damaged on disk or on the way: truncated anywhere, bytes flipped."""
    n = len(data)
    cases = {f"truncated to {k} bytes": data[:k] for k in (0, 10, n // 4, n // 2, n - 22, n - 1)}
    cases |= {f"bytes flipped at {k}": _flipped(data, k) for k in (0, 40, n // 3, n // 2, n - 40)}
    return cases
