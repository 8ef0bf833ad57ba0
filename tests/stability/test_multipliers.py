from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.stability import ReturnMapFailedError, StabilityError, compute_multipliers
from biped9.stability.linear_map import LinearMap
from biped9.stability.multipliers import check_tangent_basis, match_eigenvalues


def test_the_multipliers_of_a_linear_map_are_its_eigenvalues(linear_map: LinearMap) -> None:
    multipliers = compute_multipliers(linear_map, linear_map.x_star)
    matched = match_eigenvalues(multipliers.values, linear_map.eigenvalues)
    np.testing.assert_allclose(multipliers.values, matched, rtol=0, atol=1e-8)
    assert multipliers.agreement <= 1e-8
    expected_max = float(np.max(np.abs(linear_map.eigenvalues)))
    assert multipliers.max_abs == pytest.approx(expected_max, abs=1e-8)
    assert multipliers.stable is (expected_max < 1.0)
    np.testing.assert_allclose(multipliers.jacobian, linear_map.A, atol=1e-8)


def test_the_values_come_largest_modulus_first() -> None:
    multipliers = compute_multipliers(LinearMap([0.1, -0.9, 0.5]), np.zeros(3))
    np.testing.assert_allclose(multipliers.values, [-0.9, 0.5, 0.1], atol=1e-8)


@settings(max_examples=30, deadline=None)
@given(
    # away from the unit circle, where `stable` would hang on the differences' last digits
    moduli=st.lists(st.floats(0.05, 0.95) | st.floats(1.05, 1.6), min_size=1, max_size=3),
    angle=st.floats(0.2, 2.9),
    seed=st.integers(0, 10_000),
)
def test_any_linear_map_gives_back_its_eigenvalues(
    moduli: list[float], angle: float, seed: int
) -> None:
    pair = moduli[0] * np.exp(1j * angle)
    eigenvalues = [pair, pair.conjugate(), *moduli[1:]]
    linear = LinearMap(eigenvalues, seed)
    multipliers = compute_multipliers(linear, linear.x_star)
    matched = match_eigenvalues(multipliers.values, np.array(eigenvalues))
    np.testing.assert_allclose(multipliers.values, matched, rtol=0, atol=1e-7)
    assert multipliers.stable is (max(moduli) < 1.0)


def test_the_agreement_is_the_change_of_the_multipliers_between_the_steps() -> None:
    # P(x) = diag(a) x + c x^3 at x* = 0: the step h adds exactly c h^2 to each multiplier
    a, c = np.array([0.5, -0.2]), np.array([1.0, -3.0])
    multipliers = compute_multipliers(lambda x: a * x + c * x**3, np.zeros(2), steps=(1e-3, 1e-2))
    np.testing.assert_allclose(multipliers.values, [0.5 + 1e-6, -0.2 - 3e-6], atol=1e-12)
    np.testing.assert_allclose(multipliers.values_per_step[1], [0.5 + 1e-4, -0.2 - 3e-4])
    assert multipliers.agreement == pytest.approx(3.0 * (1e-4 - 1e-6), rel=1e-6)
    assert multipliers.steps == (1e-3, 1e-2)


def test_scale_sets_the_step_per_coordinate() -> None:
    a, c = np.array([0.5, -0.2]), np.array([1.0, 1.0])
    multipliers = compute_multipliers(
        lambda x: a * x + c * x**3, np.zeros(2), steps=(1e-3, 1e-2), scale=np.array([1.0, 10.0])
    )
    np.testing.assert_allclose(sorted(multipliers.values.real), [-0.2 + 1e-4, 0.5 + 1e-6])


def test_a_tangent_basis_drops_the_zeros_of_the_directions_the_map_collapses() -> None:
    # P's image is the plane span(B): DP has a zero eigenvalue normal to it
    basis = np.linalg.qr(np.random.default_rng(1).standard_normal((3, 2)))[0]
    inner = np.array([[0.7, 0.2], [0.0, -0.4]])
    project = lambda x: basis @ (inner @ (basis.T @ x)) + basis @ np.array([0.1, 0.3])  # noqa: E731
    x_star = basis @ np.linalg.solve(np.eye(2) - inner, np.array([0.1, 0.3]))
    full = compute_multipliers(project, x_star)
    kept = compute_multipliers(project, x_star, tangent_basis=basis)
    np.testing.assert_allclose(full.values, [0.7, -0.4, 0.0], atol=1e-8)
    np.testing.assert_allclose(kept.values, [0.7, -0.4], atol=1e-8)
    assert kept.jacobian.shape == (2, 2)


def test_a_tangent_basis_leaves_out_a_neutral_direction_that_does_not_feed_back() -> None:
    # x2 drifts with x1 but never acts on it: multiplier 1, which the section does not keep
    A = np.array([[0.5, 0.0], [0.3, 1.0]])
    full = compute_multipliers(lambda x: A @ x, np.zeros(2))
    kept = compute_multipliers(lambda x: A @ x, np.zeros(2), tangent_basis=np.array([[1.0], [0.0]]))
    assert not full.stable and full.max_abs == pytest.approx(1.0, abs=1e-9)
    assert kept.stable and kept.max_abs == pytest.approx(0.5, abs=1e-9)


def test_match_eigenvalues_pairs_each_with_its_nearest() -> None:
    reference = np.array([0.9, 0.5 + 0.1j, 0.5 - 0.1j, -0.2])
    other = np.array([-0.21, 0.5 - 0.11j, 0.91, 0.5 + 0.09j])
    np.testing.assert_array_equal(
        match_eigenvalues(reference, other), [0.91, 0.5 + 0.09j, 0.5 - 0.11j, -0.21]
    )


def test_a_map_that_fails_near_the_fixed_point_raises_the_failure() -> None:
    def fails_below_zero(x: np.ndarray) -> np.ndarray:
        if x[0] < 0.0:
            raise ReturnMapFailedError("fell")
        return 0.5 * x

    with pytest.raises(ReturnMapFailedError, match="fell"):
        compute_multipliers(fails_below_zero, np.zeros(1))


@pytest.mark.parametrize(
    ("steps", "match"),
    [
        ((1e-5,), "two or more distinct"),
        ((1e-5, 1e-5), "two or more distinct"),
        ((1e-5, 0.0), "difference step must be finite and > 0"),
    ],
)
def test_bad_steps_are_rejected(steps: tuple[float, ...], match: str) -> None:
    with pytest.raises(StabilityError, match=match):
        compute_multipliers(lambda x: x, np.zeros(2), steps=steps)


@pytest.mark.parametrize(
    ("basis", "match"),
    [
        (np.ones((3, 1)), r"shape \(2, m\)"),
        (np.ones((2, 3)), r"shape \(2, m\)"),
        (np.ones(2), r"shape \(2, m\)"),
        (np.array([[1.0], [1.0]]), "orthonormal"),
        (np.array([[1.0, 1.0], [0.0, 1.0]]), "orthonormal"),
    ],
)
def test_bad_tangent_bases_are_rejected(basis: np.ndarray, match: str) -> None:
    with pytest.raises(StabilityError, match=match):
        check_tangent_basis(basis, 2)
