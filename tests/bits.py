"""Bitwise comparison of float arrays, for the tests of the compiled kernels and their twins."""

from __future__ import annotations

import numpy as np


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether a and b hold the same doubles bit for bit, signed zeros included.

    NaNs count as equal to NaNs whatever their sign and payload: which NaN an operation on two
    NaNs keeps is the CPU's and the compiler's operand order, and every NaN fails the same
    checks.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape or not np.array_equal(np.isnan(a), np.isnan(b)):
        return False
    return bool(
        np.array_equal(np.where(np.isnan(a), 0.0, a).view(np.int64),
                       np.where(np.isnan(b), 0.0, b).view(np.int64))
    )  # fmt: skip
