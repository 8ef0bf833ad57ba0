from __future__ import annotations

import numpy as np
import pytest

from biped9.stability import LINEAR_CASES, LinearMap, StabilityError
from biped9.stability.multipliers import match_eigenvalues


@pytest.mark.parametrize("case", sorted(LINEAR_CASES))
def test_the_matrix_has_the_eigenvalues_asked_for(case: str) -> None:
    linear = LinearMap(LINEAR_CASES[case], seed=3)
    eigenvalues = np.linalg.eigvals(linear.A)
    np.testing.assert_allclose(
        match_eigenvalues(linear.eigenvalues, eigenvalues), linear.eigenvalues, atol=1e-12
    )
    assert np.isrealobj(linear.A)
    np.testing.assert_allclose(linear(linear.x_star), linear.x_star, atol=1e-12)


def test_the_seed_changes_the_basis_not_the_eigenvalues() -> None:
    first, second = LinearMap([0.5, -0.3], seed=0), LinearMap([0.5, -0.3], seed=1)
    assert not np.allclose(first.A, second.A)
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(second.A).real), [-0.3, 0.5])


def test_bad_eigenvalues_are_rejected() -> None:
    with pytest.raises(StabilityError, match="conjugate pairs"):
        LinearMap([0.5 + 0.1j, 0.2])
    with pytest.raises(StabilityError, match="eigenvalue 1"):
        LinearMap([1.0, 0.2])
