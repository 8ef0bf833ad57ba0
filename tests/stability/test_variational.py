from __future__ import annotations

import numpy as np
import pytest
from stability_helpers import ProjectileToGround

from biped9.stability import (
    ReturnMapFailedError,
    RimlessWheel,
    central_difference_jacobian,
    step_map,
    variational_step,
)


def test_the_jacobian_of_a_ball_is_exact() -> None:
    ball = ProjectileToGround()
    for x0 in (np.array([1.0, 2.0]), np.array([0.3, -1.0]), np.array([2.0, 0.0])):
        step = variational_step(ball, x0, 10.0)
        np.testing.assert_allclose(step.jacobian, ball.exact_jacobian(x0), atol=1e-12)
        np.testing.assert_allclose(step.x_next, step_map(ball, 10.0)(x0), atol=1e-12)


@pytest.mark.parametrize("omega", [1.0, 1.5, 3.0])
def test_the_rimless_wheels_jacobian_matches_central_differences(omega: float) -> None:
    wheel = RimlessWheel()
    x0 = np.array([wheel.theta_post + 0.05, omega])  # off the section too: DP on the full state
    exact = variational_step(wheel, x0, 100.0).jacobian
    for h in (1e-4, 1e-5):
        differenced = central_difference_jacobian(wheel.state_map(), x0, h)
        np.testing.assert_allclose(differenced, exact, rtol=0, atol=1e-7)


def test_at_the_fixed_point_the_multipliers_have_more_digits() -> None:
    wheel = RimlessWheel()
    x_star = np.array([wheel.theta_post, wheel.analytic_fixed_point()])
    step = variational_step(wheel, x_star, 100.0)
    np.testing.assert_allclose(step.x_next, x_star, atol=1e-12)
    dp = np.sort(np.linalg.eigvals(step.jacobian).real)
    np.testing.assert_allclose(dp, [0.0, wheel.analytic_multiplier()], atol=1e-11)
    # the monodromy keeps the flow's multiplier 1 where DP, on the section, has 0
    monodromy = np.sort(np.linalg.eigvals(step.monodromy).real)
    np.testing.assert_allclose(monodromy, [wheel.analytic_multiplier(), 1.0], atol=1e-11)
    # the saltation matrix maps the flow before the impact to the flow after it
    x_pre = np.array([wheel.slope_rad + wheel.half_angle_rad, x_star[1] / 0.5**0.5])
    np.testing.assert_allclose(
        step.saltation @ wheel.flow(x_pre), wheel.flow(wheel.reset(x_pre)), atol=1e-9
    )


class GrazingBall(ProjectileToGround):
    """A (wrong) guard gradient orthogonal to the flow at the event: the event time is stuck."""

    def guard_gradient(self, x: np.ndarray) -> np.ndarray:
        return np.array([self.g, x[1]])


def test_a_grazing_event_is_a_failure_of_the_map() -> None:
    with pytest.raises(ReturnMapFailedError, match="grazes the guard"):
        variational_step(GrazingBall(), np.array([1.0, 2.0]), 10.0)


def test_a_fall_is_a_failure_of_the_map() -> None:
    wheel = RimlessWheel()
    with pytest.raises(ReturnMapFailedError, match="fell"):
        variational_step(wheel, np.array([wheel.theta_post, 0.5]), 100.0)
