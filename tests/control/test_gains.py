"""Gains: a scalar or one per joint, checked and made hashable."""

from __future__ import annotations

import numpy as np
import pytest

from biped9.control.gains import check_gain, gain_vector
from biped9.errors import ParameterError, ShapeError


def test_check_gain() -> None:
    assert check_gain("eta", 0, strictly_positive=False) == 0.0
    assert check_gain("lambda", [1, 2]) == (1.0, 2.0)
    with pytest.raises(
        ParameterError, match=r"lambda must be a number or a 1-D array, got shape \(0,\)"
    ):
        check_gain("lambda", [])
    with pytest.raises(ParameterError, match="eta must be finite and > 0, got 0"):
        check_gain("eta", 0)


def test_gain_vector() -> None:
    scalar = gain_vector("lambda", 3.0, 4)
    np.testing.assert_array_equal(scalar, np.full(4, 3.0))
    assert not scalar.flags.writeable
    np.testing.assert_array_equal(gain_vector("lambda", (1.0, 2.0), 2), [1.0, 2.0])
    with pytest.raises(ShapeError, match=r"expected lambda of shape \(3,\), got \(2,\)"):
        gain_vector("lambda", (1.0, 2.0), 3)
