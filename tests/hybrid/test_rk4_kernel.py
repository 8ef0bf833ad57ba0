"""RK4's compiled arithmetic: the same bits as its Python twins and as the numpy it replaced."""

from __future__ import annotations

import numpy as np
import pytest
from bits import same_bits
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from biped9.hybrid.integrator import rk4_combine_py, rk4_stage_py, rk4_step

native = pytest.importorskip("biped9.hybrid._rk4_kernel", reason="not built (no C compiler)")
floats = st.floats(allow_nan=True, allow_infinity=True, width=64)
vectors = st.integers(1, 12).flatmap(
    lambda n: st.lists(hnp.arrays(np.float64, n, elements=floats), min_size=9, max_size=9)
)


@settings(max_examples=200, deadline=None)
@given(vectors, floats)
def test_the_twins_give_the_same_bits(arrays: list[np.ndarray], c: float) -> None:
    q, v, w, a = arrays[:4]
    outs = [np.empty_like(q) for _ in range(4)]
    with np.errstate(all="ignore"):  # inf - inf and the like: NaNs, as in C
        native.rk4_stage(q, v, w, a, c, outs[0], outs[1])
        rk4_stage_py(q, v, w, a, c, outs[2], outs[3])
        assert same_bits(outs[0], outs[2]) and same_bits(outs[1], outs[3])
        native.rk4_combine(*arrays, c, outs[0], outs[1])
        rk4_combine_py(*arrays, c, outs[2], outs[3])
        assert same_bits(outs[0], outs[2]) and same_bits(outs[1], outs[3])


def test_a_step_is_the_numpy_formula_to_the_bit() -> None:
    """`rk4_step` against classic RK4 written in numpy expressions (as it was)."""
    rng = np.random.default_rng(1)
    matrix = rng.standard_normal((7, 7))

    def acceleration(t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        return np.sin(matrix @ q) - 0.3 * v * t

    for _ in range(50):
        q, v, h = rng.standard_normal(7), rng.standard_normal(7), float(rng.uniform(1e-4, 1e-1))
        half = 0.5 * h
        a1 = acceleration(0.2, q, v)
        v2 = v + half * a1
        a2 = acceleration(0.2 + half, q + half * v, v2)
        v3 = v + half * a2
        a3 = acceleration(0.2 + half, q + half * v2, v3)
        v4 = v + h * a3
        a4 = acceleration(0.2 + h, q + h * v3, v4)
        sixth = h / 6.0
        want_q = q + sixth * (v + 2.0 * (v2 + v3) + v4)
        want_v = v + sixth * (a1 + 2.0 * (a2 + a3) + a4)
        got_q, got_v = rk4_step(acceleration, 0.2, q, v, h)
        assert same_bits(got_q, want_q) and same_bits(got_v, want_v)
        # a non-contiguous start is read as its values
        got_q, got_v = rk4_step(acceleration, 0.2, np.repeat(q, 2)[::2], v, h, a1)
        assert same_bits(got_q, want_q) and same_bits(got_v, want_v)


def test_outputs_may_be_the_inputs() -> None:
    q, v, w, a = (np.arange(4.0) + k for k in range(4))
    want_q, want_v = q + 0.5 * w, v + 0.5 * a
    native.rk4_stage(q, v, w, a, 0.5, q, v)  # in place
    assert same_bits(q, want_q) and same_bits(v, want_v)
    arrays = [np.arange(4.0) * k - 1 for k in range(9)]
    want = [np.empty(4), np.empty(4)]
    native.rk4_combine(*arrays, 0.1, *want)
    native.rk4_combine(*arrays, 0.1, arrays[0], arrays[1])  # into q and v
    assert same_bits(arrays[0], want[0]) and same_bits(arrays[1], want[1])


def test_bad_input_is_refused() -> None:
    x = np.zeros(3)
    with pytest.raises(ValueError, match="expected 3 values"):
        native.rk4_stage(x, np.zeros(4), x, x, 0.1, x.copy(), x.copy())
    with pytest.raises(ValueError, match="C-contiguous"):
        native.rk4_stage(np.zeros(6)[::2], x, x, x, 0.1, x.copy(), x.copy())
    with pytest.raises(ValueError, match="float64"):
        native.rk4_stage(x.astype(np.float32), x, x, x, 0.1, x.copy(), x.copy())
    read_only = x.copy()
    read_only.flags.writeable = False
    with pytest.raises(ValueError, match=r"read-only|writable"):
        native.rk4_stage(x, x, x, x, 0.1, read_only, x.copy())
    with pytest.raises(TypeError, match="takes 12 arguments"):
        native.rk4_combine(x, x, 0.1)
    with pytest.raises(TypeError, match="must be real number"):
        native.rk4_stage(x, x, x, x, "h", x.copy(), x.copy())
