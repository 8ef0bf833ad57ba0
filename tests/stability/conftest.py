"""Fixtures of the stability tests: linear maps with known eigenvalues, and failing maps."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from biped9.stability import ReturnMapFailedError
from biped9.stability.linear_map import LINEAR_CASES, LinearMap


@pytest.fixture(params=sorted(LINEAR_CASES))
def linear_map(request: pytest.FixtureRequest) -> LinearMap:
    return LinearMap(LINEAR_CASES[request.param])


@pytest.fixture
def always_falls() -> Callable[[np.ndarray], np.ndarray]:
    def fell(x: np.ndarray) -> np.ndarray:
        raise ReturnMapFailedError(f"fell from {x}")

    return fell
