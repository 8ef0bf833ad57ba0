from __future__ import annotations

import json
from collections.abc import Callable

import numpy as np
import pytest

from biped9.stability import (
    ReturnMapFailedError,
    StabilityError,
    StabilitySettings,
    analyze_stability,
)
from biped9.stability.linear_map import LinearMap
from biped9.stability.multipliers import match_eigenvalues


def test_a_linear_map_is_analysed_completely(linear_map: LinearMap) -> None:
    n = linear_map.b.size
    settings = StabilitySettings(max_steps=200)  # 0.8^k takes ~70 steps to 1e-6
    result = analyze_stability(linear_map, np.zeros(n), settings)
    assert result.fixed_point_found and result.newton_iterations == 1
    np.testing.assert_allclose(result.fixed_point, linear_map.x_star, atol=1e-8)
    assert result.fixed_point_residual <= 1e-9
    matched = match_eigenvalues(result.multipliers, linear_map.eigenvalues)
    np.testing.assert_allclose(result.multipliers, matched, atol=1e-8)
    assert result.multiplier_agreement <= 1e-8
    expected_max = float(np.max(np.abs(linear_map.eigenvalues)))
    assert result.max_abs_multiplier == pytest.approx(expected_max, abs=1e-8)
    assert result.stable is (expected_max < 1.0)
    # Newton: 1 + 2 n (Jacobian) + 1 (step) + 1 (check); multipliers: 2 n per step size
    convergence = result.steps_to_converge if result.stable else 0
    assert isinstance(convergence, int)
    assert result.map_evaluations == (2 + 2 * n) + 4 * n + convergence
    if result.stable:
        assert result.reason == ""
    else:  # an unstable x* is not iterated towards
        assert result.steps_to_converge is None
        assert result.reason == "steps to converge not counted: x* is unstable"


def test_a_slow_start_is_reported() -> None:
    result = analyze_stability(lambda x: 0.9 * x + 0.1, np.array([0.0]))  # 0.9^50 = 5e-3
    assert result.stable and result.steps_to_converge is None
    assert result.reason == "from x0: still 0.00515 from the fixed point after 50 steps"


def test_the_steps_to_converge_count_from_the_start() -> None:
    result = analyze_stability(lambda x: 0.5 * x + 1.0, np.array([3.0]))
    assert result.steps_to_converge == 20  # 2^-20 < 1e-6 (the default converge_tol)
    settings = StabilitySettings(converge_tol=1e-3)
    assert (
        analyze_stability(lambda x: 0.5 * x + 1.0, np.array([3.0]), settings).steps_to_converge
        == 10
    )


def test_a_map_that_always_falls_is_reported_without_a_crash(
    always_falls: Callable[[np.ndarray], np.ndarray],
) -> None:
    result = analyze_stability(always_falls, np.zeros(3))
    assert not result.fixed_point_found and not result.stable
    assert result.reason.startswith("the map failed at the start: fell")
    assert result.multipliers.size == 0 and result.steps_to_converge is None
    assert result.map_evaluations == 1
    data = json.loads(json.dumps(result.to_dict(), allow_nan=False))
    assert data["fixed_point_residual"] is None and data["max_abs_multiplier"] is None
    assert data["multipliers"] == [] and data["stable"] is False


def test_a_map_without_a_fixed_point_is_reported() -> None:
    result = analyze_stability(lambda x: x + 1.0 + 0.5 * np.sin(x), np.array([0.3]))
    assert not result.fixed_point_found and not result.stable
    assert result.reason.startswith("no damped Newton step lowers the residual")
    assert result.fixed_point_residual >= 0.5


def test_a_fixed_point_on_the_edge_of_falling_is_found_but_not_called_stable() -> None:
    def falls_below_zero(x: np.ndarray) -> np.ndarray:
        if x[0] < 0.0:
            raise ReturnMapFailedError("fell backwards")
        return 0.5 * x

    result = analyze_stability(falls_below_zero, np.array([1.0]))
    assert result.fixed_point_found and abs(result.fixed_point[0]) <= 1e-9
    assert not result.stable and result.multipliers.size == 0
    assert result.reason == ("the map failed while differencing at the fixed point: fell backwards")


def test_a_tangent_basis_decides_stability_in_the_kept_directions() -> None:
    # x2 is neutral (a ring of fixed points x1 = 2, any x2); the section keeps x1 only
    A, b = np.array([[0.5, 0.0], [0.3, 1.0]]), np.array([1.0, -0.6])
    linear = lambda x: A @ x + b  # noqa: E731
    full = analyze_stability(linear, np.array([0.0, 0.0]))
    kept = analyze_stability(linear, np.array([0.0, 0.0]), tangent_basis=np.array([[1.0], [0.0]]))
    assert full.fixed_point_found and not full.stable
    assert kept.fixed_point_found and kept.stable
    assert kept.fixed_point[0] == pytest.approx(2.0, abs=1e-9)
    np.testing.assert_allclose(kept.multipliers, [0.5], atol=1e-9)


def test_the_json_fields_of_issue_13() -> None:
    linear = LinearMap([0.6 + 0.5j, 0.6 - 0.5j, 0.2])
    result = analyze_stability(linear, np.zeros(3), StabilitySettings(max_steps=200))
    data = json.loads(json.dumps(result.to_dict(), allow_nan=False))
    for key in (
        "fixed_point_residual",
        "multipliers",
        "max_abs_multiplier",
        "stable",
        "steps_to_converge",
        "fixed_point",
        "multiplier_agreement",
        "multiplier_steps",
    ):
        assert key in data
    np.testing.assert_allclose(
        sorted(data["multipliers"]), [[0.2, 0], [0.6, -0.5], [0.6, 0.5]], atol=1e-8
    )
    assert data["stable"] is True and isinstance(data["steps_to_converge"], int)


def test_bad_input_is_rejected_before_the_map_runs() -> None:
    def must_not_run(x: np.ndarray) -> np.ndarray:
        raise AssertionError("the map ran")

    with pytest.raises(StabilityError, match="scale must be"):
        analyze_stability(must_not_run, np.zeros(2), scale=np.ones(3))
    with pytest.raises(StabilityError, match="tangent_basis"):
        analyze_stability(must_not_run, np.zeros(2), tangent_basis=np.ones((2, 1)))
    with pytest.raises(StabilityError, match="x0"):
        analyze_stability(must_not_run, np.zeros((2, 2)))


def test_progress_is_told_every_evaluation_and_changes_nothing() -> None:
    told: list[int] = []
    quiet = analyze_stability(lambda x: 0.5 * x + 1.0, np.array([3.0]))
    result = analyze_stability(lambda x: 0.5 * x + 1.0, np.array([3.0]), progress=told.append)
    assert told == list(range(1, result.map_evaluations + 1))
    assert result.to_dict() == quiet.to_dict()
