from __future__ import annotations

import math

import numpy as np
import pytest

from biped9.stability import (
    ReturnMapFailedError,
    RimlessWheel,
    StabilityError,
    StabilitySettings,
    analyze_stability,
    estimate_basin,
    steps_to_converge,
)

#: Wheels of the tests: the default (multiplier 1/2), a steep short one (0.29), a finely spoked
#: one (0.85, slow to converge).
WHEELS = {
    "default": RimlessWheel(),
    "steep": RimlessWheel(leg_length_m=0.8, half_angle_rad=0.5, slope_rad=0.3),
    "many-spokes": RimlessWheel(half_angle_rad=0.2, slope_rad=0.04),
}


@pytest.fixture(params=sorted(WHEELS))
def wheel(request: pytest.FixtureRequest) -> RimlessWheel:
    return WHEELS[request.param]


def test_the_wheels_walk(wheel: RimlessWheel) -> None:
    assert wheel.analytic_fixed_point() > wheel.stall_rate()  # a gait exists


def test_the_simulated_map_is_the_analytic_one(wheel: RimlessWheel) -> None:
    rate_map = wheel.rate_map()
    for omega in np.linspace(wheel.stall_rate() + 0.01, 3.0 * wheel.analytic_fixed_point(), 7):
        simulated = rate_map(np.array([omega]))[0]
        assert simulated == pytest.approx(wheel.analytic_rate_map(omega), abs=1e-10)


def test_the_simulated_fixed_point_and_multiplier_are_the_analytic(wheel: RimlessWheel) -> None:
    x0 = np.array([2.0 * wheel.analytic_fixed_point()])
    result = analyze_stability(wheel.rate_map(), x0, StabilitySettings(max_steps=200))
    assert result.fixed_point_found and result.reason == ""
    assert result.fixed_point_residual <= 1e-9
    assert result.fixed_point[0] == pytest.approx(wheel.analytic_fixed_point(), abs=1e-10)
    assert result.multipliers.shape == (1,) and result.multipliers[0].imag == 0.0
    assert result.max_abs_multiplier == pytest.approx(wheel.analytic_multiplier(), abs=1e-8)
    assert result.multiplier_agreement <= 1e-8
    assert result.stable


def test_the_steps_to_converge_are_those_of_the_analytic_map() -> None:
    wheel = RimlessWheel()
    omega_star, omega = wheel.analytic_fixed_point(), 2.0
    analytic_steps = 0
    while abs(omega - omega_star) >= 1e-6:
        omega, analytic_steps = wheel.analytic_rate_map(omega), analytic_steps + 1
    result = steps_to_converge(wheel.rate_map(), np.array([2.0]), np.array([omega_star]))
    assert result.steps == analytic_steps == 21


def test_below_the_stall_rate_the_wheel_rolls_back() -> None:
    wheel = RimlessWheel()
    rate_map = wheel.rate_map()
    with pytest.raises(ReturnMapFailedError, match="fell at t ="):
        rate_map(np.array([wheel.stall_rate() - 1e-4]))
    assert rate_map(np.array([wheel.stall_rate() + 1e-4]))[0] > wheel.stall_rate()


def test_on_the_full_state_the_section_keeps_only_the_rate() -> None:
    # (theta, omega) -> (gamma - alpha, omega+): DP has the multiplier and the 0 of theta
    wheel = RimlessWheel()
    x0 = np.array([wheel.theta_post, 1.5])
    full = analyze_stability(wheel.state_map(), x0)
    kept = analyze_stability(wheel.state_map(), x0, tangent_basis=np.array([[0.0], [1.0]]))
    assert full.fixed_point[1] == pytest.approx(wheel.analytic_fixed_point(), abs=1e-10)
    np.testing.assert_allclose(full.multipliers, [wheel.analytic_multiplier(), 0.0], atol=1e-8)
    np.testing.assert_allclose(kept.multipliers, [wheel.analytic_multiplier()], atol=1e-8)


def test_on_flat_ground_there_is_no_gait_and_no_crash() -> None:
    # no slope, no energy in: every step is slower, until the wheel stalls
    flat = RimlessWheel(slope_rad=0.0)
    result = analyze_stability(flat.rate_map(), np.array([3.0]))
    assert not result.fixed_point_found and not result.stable
    # Newton walks down to the stall rate, where every further step falls
    assert flat.stall_rate() < result.fixed_point[0] < flat.stall_rate() + 0.01
    assert result.reason.startswith("no damped Newton step lowers the residual")


@pytest.mark.slow
def test_the_basin_on_the_section_is_bounded_by_the_stall_rate() -> None:
    wheel = RimlessWheel()
    omega_star = wheel.analytic_fixed_point()
    basin = estimate_basin(
        wheel.rate_map(),
        np.array([omega_star]),
        np.array([[-1.0], [1.0]]),
        max_radius=2.0,
        radius_tol=1e-6,
        max_steps=100,
    )
    expected = omega_star - wheel.stall_rate()
    assert basin.radii[0] == pytest.approx(expected, abs=1e-6)
    assert basin.radii[0] <= expected <= basin.upper[0]
    assert basin.capped.tolist() == [False, True] and basin.radii[1] == 2.0
    assert basin.minimum == basin.radii[0]


def test_the_analytic_map_has_its_fixed_point_and_slope() -> None:
    wheel = RimlessWheel(half_angle_rad=0.3, slope_rad=0.1)
    omega_star = wheel.analytic_fixed_point()
    assert wheel.analytic_rate_map(omega_star) == pytest.approx(omega_star, rel=1e-14)
    h = 1e-6
    slope = (wheel.analytic_rate_map(omega_star + h) - wheel.analytic_rate_map(omega_star - h)) / (
        2 * h
    )
    assert slope == pytest.approx(math.cos(0.6) ** 2, abs=1e-8)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"leg_length_m": 0.0}, "leg_length_m and gravity_m_s2 must be > 0"),
        ({"gravity_m_s2": -9.81}, "leg_length_m and gravity_m_s2 must be > 0"),
        ({"half_angle_rad": 0.8}, r"half_angle_rad must be in \(0, pi/4\)"),
        ({"slope_rad": 0.5}, r"slope_rad must be in \[0, half_angle_rad\)"),
        ({"slope_rad": -0.1}, r"slope_rad must be in \[0, half_angle_rad\)"),
    ],
)
def test_bad_wheels_are_rejected(kwargs: dict, match: str) -> None:
    with pytest.raises(StabilityError, match=match):
        RimlessWheel(**kwargs)
