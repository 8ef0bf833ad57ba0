from __future__ import annotations

import itertools
from collections.abc import Callable

import numpy as np
import pytest

from biped9.stability import ReturnMapFailedError, StabilityError, find_fixed_point
from biped9.stability.linear_map import LinearMap


def test_a_linear_map_is_solved_in_one_newton_step(linear_map: LinearMap) -> None:
    result = find_fixed_point(linear_map, np.zeros(linear_map.b.size), tol=1e-10)
    assert result.converged and result.reason == "" and not result.map_failed
    assert result.iterations == 1
    np.testing.assert_allclose(result.x, linear_map.x_star, rtol=0, atol=1e-9)
    assert result.residual == pytest.approx(np.linalg.norm(linear_map(result.x) - result.x))
    assert result.residual <= 1e-10


def test_newton_converges_quadratically_on_a_smooth_map() -> None:
    # P(x) = x - (x - 1) e^x / 2: fixed point 1, DP(1) = 1 - e / 2
    result = find_fixed_point(lambda x: x - 0.5 * (x - 1.0) * np.exp(x), np.array([2.0]))
    assert result.converged
    np.testing.assert_allclose(result.x, [1.0], atol=1e-12)
    residuals = [it.residual for it in result.history]
    assert all(later < earlier for earlier, later in itertools.pairwise(residuals))
    # quadratic: each residual at most ~ the square of the one before, once close
    assert residuals[-2] <= 10.0 * residuals[-3] ** 2
    assert [it.damping for it in result.history][1:] == [1.0] * result.iterations


def test_the_line_search_damps_a_newton_step_that_overshoots_into_a_fall() -> None:
    # F(x) = -atan(x - 2): undamped Newton from 12 jumps to x ~ -135 (where this map falls)
    # and then diverges; halving the step keeps the residual falling.
    def arctan_map(x: np.ndarray) -> np.ndarray:
        if abs(x[0] - 2.0) > 50.0:
            raise ReturnMapFailedError(f"fell at {x[0]}")
        return x - np.arctan(x - 2.0)

    result = find_fixed_point(arctan_map, np.array([12.0]), tol=1e-12)
    assert result.converged
    np.testing.assert_allclose(result.x, [2.0], atol=1e-12)
    assert min(it.damping for it in result.history[1:]) < 1.0


def test_a_map_that_always_falls_is_reported_not_raised(
    always_falls: Callable[[np.ndarray], np.ndarray],
) -> None:
    result = find_fixed_point(always_falls, np.array([1.0, 2.0]))
    assert not result.converged and result.map_failed
    assert result.residual == np.inf and result.iterations == 0
    assert result.reason.startswith("the map failed at the start: fell from")
    np.testing.assert_array_equal(result.x, [1.0, 2.0])


def test_a_map_that_falls_around_its_start_is_reported_at_the_jacobian() -> None:
    def falls_off_the_start(x: np.ndarray) -> np.ndarray:
        if not np.allclose(x, 1.0, rtol=0, atol=0):
            raise ReturnMapFailedError("fell")
        return 0.5 * x

    result = find_fixed_point(falls_off_the_start, np.array([1.0]))
    assert not result.converged and result.map_failed
    assert "failed while differencing at iteration 0: fell" in result.reason
    assert result.residual == pytest.approx(0.5)


def test_a_map_without_a_fixed_point_is_reported() -> None:
    # P(x) - x = 1 + sin(x) / 2 >= 1/2: never zero
    result = find_fixed_point(lambda x: x + 1.0 + 0.5 * np.sin(x), np.array([0.3]))
    assert not result.converged and not result.map_failed
    assert result.residual >= 0.5
    assert result.reason.startswith("no damped Newton step lowers the residual")


def test_a_translation_has_no_fixed_point_and_a_singular_jacobian() -> None:
    result = find_fixed_point(lambda x: x + 1.0, np.zeros(2))
    assert not result.converged
    assert result.reason.startswith("no damped Newton step lowers the residual 1.41")


def test_running_out_of_iterations_is_reported() -> None:
    result = find_fixed_point(lambda x: x - np.arctan(x - 2.0), np.array([12.0]), max_iterations=2)
    assert not result.converged and result.iterations == 2
    assert result.reason.startswith("no fixed point within 2 iterations")


def test_the_history_starts_at_the_start() -> None:
    result = find_fixed_point(lambda x: 0.5 * x + 1.0, np.array([0.0]))
    first = result.history[0]
    assert first.damping == 0.0 and first.residual == pytest.approx(1.0)
    np.testing.assert_array_equal(first.x, [0.0])


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"tol": 0.0}, "tol must be finite and > 0"),
        ({"max_iterations": 0}, "max_iterations must be an integer >= 1"),
        ({"step": -1.0}, "difference step must be finite and > 0"),
        ({"scale": np.ones(3)}, "scale must be"),
    ],
)
def test_bad_settings_are_rejected_before_the_map_runs(kwargs: dict, match: str) -> None:
    def must_not_run(x: np.ndarray) -> np.ndarray:
        raise AssertionError("the map ran")

    with pytest.raises(StabilityError, match=match):
        find_fixed_point(must_not_run, np.zeros(2), **kwargs)
