from __future__ import annotations

import numpy as np
import pytest

from biped9.errors import ShapeError
from biped9.stability import ReturnMapFailedError, StabilityError, apply_map
from biped9.stability.return_map import as_state


def test_apply_map_returns_a_float_copy_and_protects_the_input() -> None:
    x = np.array([1.0, 2.0])

    def mutating(y: np.ndarray) -> np.ndarray:
        y += 10.0  # a careless map must not change the caller's state
        return y

    out = apply_map(mutating, x)
    np.testing.assert_array_equal(out, [11.0, 12.0])
    np.testing.assert_array_equal(x, [1.0, 2.0])
    assert apply_map(lambda y: [1, 2], x).dtype == float


def test_a_non_finite_state_is_a_failure_of_the_map() -> None:
    with pytest.raises(ReturnMapFailedError, match="non-finite"):
        apply_map(lambda y: np.array([np.nan, 0.0]), np.zeros(2))


def test_a_state_of_another_shape_is_a_bug_of_the_map() -> None:
    with pytest.raises(ShapeError, match=r"expected P\(x\) of shape \(2,\), got \(3,\)"):
        apply_map(lambda y: np.zeros(3), np.zeros(2))


@pytest.mark.parametrize(
    ("x", "match"),
    [(np.zeros((2, 2)), "shape"), (np.zeros(0), "shape"), ([1.0, np.inf], "finite")],
)
def test_as_state_rejects_what_is_not_a_state(x: object, match: str) -> None:
    with pytest.raises(StabilityError, match=match):
        as_state("x0", x)


def test_the_failure_carries_its_reason() -> None:
    failure = ReturnMapFailedError("fell at t = 0.4 s")
    assert failure.reason == "fell at t = 0.4 s" == str(failure)
