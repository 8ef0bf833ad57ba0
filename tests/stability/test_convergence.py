from __future__ import annotations

import numpy as np
import pytest

from biped9.errors import ShapeError
from biped9.stability import ReturnMapFailedError, StabilityError, steps_to_converge


def halving(x: np.ndarray) -> np.ndarray:
    return 0.5 * x + 1.0  # x* = 2, distance halves every step


def test_the_steps_of_a_contraction_are_counted() -> None:
    # |x_k - x*| = 2^-k: the first below 1e-6 is k = 20 (2^-20 = 9.5e-7)
    result = steps_to_converge(halving, np.array([3.0]), np.array([2.0]), tol=1e-6)
    assert result.converged and result.steps == 20 and result.reason == ""
    np.testing.assert_allclose(result.distances, 0.5 ** np.arange(21), rtol=1e-12)


def test_a_start_at_the_fixed_point_takes_no_step() -> None:
    result = steps_to_converge(halving, np.array([2.0]), np.array([2.0]))
    assert result.converged and result.steps == 0
    np.testing.assert_array_equal(result.distances, [0.0])


def test_a_start_that_does_not_arrive_is_reported() -> None:
    result = steps_to_converge(lambda x: 2.0 * x, np.array([1e-3]), np.zeros(1), max_steps=5)
    assert not result.converged and result.steps is None
    assert result.reason == "still 0.032 from the fixed point after 5 steps"
    assert result.distances.size == 6


def test_a_fall_on_the_way_is_reported() -> None:
    def falls_above_ten(x: np.ndarray) -> np.ndarray:
        if x[0] > 10.0:
            raise ReturnMapFailedError("fell")
        return 2.0 * x

    result = steps_to_converge(falls_above_ten, np.array([3.0]), np.zeros(1))
    assert not result.converged and result.steps is None
    assert result.reason == "the map failed at step 3: fell"  # 3 -> 6 -> 12 -> fall
    np.testing.assert_array_equal(result.distances, [3.0, 6.0, 12.0])


def test_bad_input_is_rejected_before_the_map_runs() -> None:
    with pytest.raises(ShapeError, match=r"expected x_star of shape \(2,\), got \(3,\)"):
        steps_to_converge(halving, np.zeros(2), np.zeros(3))
    with pytest.raises(StabilityError, match="tol must be finite and > 0"):
        steps_to_converge(halving, np.zeros(1), np.zeros(1), tol=-1.0)
    with pytest.raises(StabilityError, match="max_steps must be an integer >= 1"):
        steps_to_converge(halving, np.zeros(1), np.zeros(1), max_steps=0)
