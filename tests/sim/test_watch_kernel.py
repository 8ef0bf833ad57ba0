"""The walk's compiled divergence check: the same answer as its Python twin for every state."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from biped9.sim.simulator import JOINT_LIMIT_RAD, RATE_LIMIT, divergence_py

kernel = pytest.importorskip("biped9.sim._watch_kernel", reason="not built (no C compiler)")
floats = st.floats(allow_nan=True, allow_infinity=True, width=64)
# around the limits, where a comparison could tip: the limits themselves and their neighbours
edges = st.sampled_from(
    [
        s * x
        for s in (1.0, -1.0)
        for limit in (RATE_LIMIT, JOINT_LIMIT_RAD)
        for x in (limit, np.nextafter(limit, 0.0), np.nextafter(limit, np.inf))
    ]
)
vectors = st.integers(0, 12).flatmap(
    lambda n: st.lists(hnp.arrays(np.float64, n, elements=floats | edges), min_size=3, max_size=3)
)


@settings(max_examples=300, deadline=None)
@given(vectors, st.sampled_from([RATE_LIMIT, 0.0, np.inf, np.nan]), floats | edges)
def test_the_twins_give_the_same_answer(
    arrays: list[np.ndarray], rate_limit: float, joint_limit: float
) -> None:
    v, q, j = arrays
    assert kernel.divergence(v, q, j, rate_limit, joint_limit) == divergence_py(
        v, q, j, rate_limit, joint_limit
    )


@pytest.mark.parametrize(
    ("v", "q", "j", "expected"),
    [
        ([0.0, -RATE_LIMIT], [0.0, 1.0], [JOINT_LIMIT_RAD, -JOINT_LIMIT_RAD], 0),
        ([np.nextafter(RATE_LIMIT, np.inf)], [0.0], [0.0], 1),
        ([np.nan], [0.0], [0.0], 1),  # a nan rate is runaway
        ([0.0], [np.inf], [0.0], 1),
        ([0.0], [0.0], [0.0, -4.0], 2),
        ([0.0], [0.0], [np.nan, 0.0], 0),  # a nan angle passes (the state's q is checked)
        ([np.nan], [0.0], [4.0], 1),  # runaway first
    ],
)
def test_what_diverged(v: list[float], q: list[float], j: list[float], expected: int) -> None:
    arrays = [np.array(x, dtype=float) for x in (v, q, j)]
    assert kernel.divergence(*arrays, RATE_LIMIT, JOINT_LIMIT_RAD) == expected
    assert divergence_py(*arrays, RATE_LIMIT, JOINT_LIMIT_RAD) == expected


def test_the_kernel_refuses_what_is_not_a_float_vector() -> None:
    with pytest.raises(ValueError, match="v: expected an array of float64"):
        kernel.divergence(np.zeros(3, dtype=np.int32), np.zeros(3), np.zeros(3), 1.0, 1.0)
    with pytest.raises(ValueError, match="contiguous"):
        kernel.divergence(np.zeros(3), np.zeros(3), np.zeros(6)[::2], 1.0, 1.0)
    with pytest.raises(TypeError, match=r"divergence\(\) takes 5 arguments"):
        kernel.divergence(np.zeros(3), np.zeros(3), np.zeros(3), 1.0)
    with pytest.raises(TypeError, match="must be real number"):
        kernel.divergence(np.zeros(3), np.zeros(3), np.zeros(3), "500", 1.0)


def test_only_vectors_are_read() -> None:
    with pytest.raises(ValueError, match="1-D"):
        kernel.divergence(np.zeros((2, 3)), np.zeros(3), np.zeros(3), 1.0, 1.0)
