from __future__ import annotations

import numpy as np
import pytest

from biped9.stability import ReturnMapFailedError, StabilityError, central_difference_jacobian
from biped9.stability.jacobian import central_differences, check_scale, direction_steps


def nonlinear(x: np.ndarray) -> np.ndarray:
    return np.array([np.sin(x[0]) * x[1], np.exp(x[0]) + x[1] ** 2, x[0] * x[1] * x[2]])


def nonlinear_jacobian(x: np.ndarray) -> np.ndarray:
    return np.array(
        [
            [np.cos(x[0]) * x[1], np.sin(x[0]), 0.0],
            [np.exp(x[0]), 2.0 * x[1], 0.0],
            [x[1] * x[2], x[0] * x[2], x[0] * x[1]],
        ]
    )


def test_central_differences_match_the_analytic_jacobian() -> None:
    x = np.array([0.3, -1.2, 0.7])
    jacobian = central_difference_jacobian(nonlinear, x, 1e-5)
    np.testing.assert_allclose(jacobian, nonlinear_jacobian(x), rtol=0, atol=1e-9)


def test_the_error_is_second_order_in_the_step() -> None:
    # x^3 differenced at 0 with step h gives exactly h^2: the error of a central difference
    cubic = lambda x: x**3  # noqa: E731
    for h in (1e-2, 1e-3):
        jacobian = central_difference_jacobian(cubic, np.zeros(2), h)
        np.testing.assert_allclose(jacobian, h**2 * np.eye(2), rtol=1e-9)


def test_scale_sets_the_step_of_each_coordinate() -> None:
    scale = np.array([1.0, 10.0])
    np.testing.assert_allclose(direction_steps(np.eye(2), 1e-3, scale), [1e-3, 1e-2])
    jacobian = central_difference_jacobian(lambda x: x**3, np.zeros(2), 1e-3, scale)
    np.testing.assert_allclose(np.diag(jacobian), [1e-6, 1e-4], rtol=1e-9)


def test_differences_along_directions_give_the_jacobian_times_them() -> None:
    x = np.array([0.3, -1.2, 0.7])
    directions = np.linalg.qr(np.random.default_rng(3).standard_normal((3, 2)))[0]
    steps = direction_steps(directions, 1e-5, np.ones(3))
    product = central_differences(nonlinear, x, directions, steps)
    np.testing.assert_allclose(product, nonlinear_jacobian(x) @ directions, atol=1e-9)


def test_a_failure_at_a_perturbed_state_propagates() -> None:
    def fails_left_of_zero(x: np.ndarray) -> np.ndarray:
        if x[0] < 0.0:
            raise ReturnMapFailedError("fell")
        return x

    with pytest.raises(ReturnMapFailedError, match="fell"):
        central_difference_jacobian(fails_left_of_zero, np.zeros(1), 1e-6)


@pytest.mark.parametrize("scale", [[1.0], [1.0, 0.0], [1.0, np.nan], [[1.0, 1.0]]])
def test_bad_scales_are_rejected(scale: list) -> None:
    with pytest.raises(StabilityError, match="scale must be"):
        check_scale(np.array(scale), 2)


@pytest.mark.parametrize("step", [0.0, -1e-5, np.inf])
def test_bad_steps_are_rejected(step: float) -> None:
    with pytest.raises(StabilityError, match="difference step must be finite and > 0"):
        central_difference_jacobian(lambda x: x, np.zeros(2), step)
