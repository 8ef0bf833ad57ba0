from __future__ import annotations

import numpy as np
import pytest
from stability_helpers import ProjectileToGround

from biped9.stability import HybridSystem, ReturnMapFailedError, flow_to_guard, step_map


def test_the_flow_stops_at_the_guard_in_closed_form() -> None:
    ball = ProjectileToGround()
    x0 = np.array([1.0, 2.0])
    hit = flow_to_guard(ball, x0, t_max=10.0)
    s = ball.landing_speed(x0)
    assert hit.time == pytest.approx((2.0 + s) / 9.81, abs=1e-12)
    np.testing.assert_allclose(hit.x_pre, [0.0, -s], atol=1e-11)
    assert hit.transition is None


def test_the_variational_flag_integrates_the_transition_matrix() -> None:
    hit = flow_to_guard(ProjectileToGround(), np.array([1.0, 2.0]), 10.0, variational=True)
    assert hit.transition is not None
    # constant field: Phi(t) = [[1, t], [0, 1]]
    np.testing.assert_allclose(hit.transition, [[1.0, hit.time], [0.0, 1.0]], atol=1e-12)


def test_the_step_map_is_flow_then_reset() -> None:
    ball = ProjectileToGround(restitution=0.5)
    x0 = np.array([1.0, 2.0])
    np.testing.assert_allclose(
        step_map(ball, 10.0)(x0), [0.0, 0.5 * ball.landing_speed(x0)], atol=1e-11
    )


def test_no_event_in_time_is_a_failure_of_the_map() -> None:
    with pytest.raises(ReturnMapFailedError, match=r"no event within 0\.1 s"):
        flow_to_guard(ProjectileToGround(), np.array([1.0, 2.0]), t_max=0.1)


class FallsWhenRising(ProjectileToGround):
    """The ball 'falls over' when it stops rising (v crosses zero downwards)."""

    def fall(self, x: np.ndarray) -> float:
        return float(x[1])


def test_the_fall_event_is_a_failure_of_the_map() -> None:
    with pytest.raises(ReturnMapFailedError, match=r"fell at t = 0.204 s"):
        flow_to_guard(FallsWhenRising(), np.array([1.0, 2.0]), t_max=10.0)  # apex at 2 / g


class BlowsUp(ProjectileToGround):
    """h' = h^2 leaves every bound at t = 1 / h0, before the guard h = -1 can be reached."""

    def flow(self, x: np.ndarray) -> np.ndarray:
        return np.array([x[0] ** 2, 0.0])


def test_an_integrator_failure_is_a_failure_of_the_map() -> None:
    with pytest.raises(ReturnMapFailedError, match="the integrator failed"):
        flow_to_guard(BlowsUp(), np.array([1.0, 0.0]), t_max=10.0)


def test_a_hybrid_system_has_six_abstract_parts() -> None:
    assert HybridSystem.__abstractmethods__ == {
        "flow",
        "flow_jacobian",
        "guard",
        "guard_gradient",
        "reset",
        "reset_jacobian",
    }
