"""The contact filter's kernels: the compiled ones and their Python twins give the same bits.

Over robots drawn across the paper's box (both legs alike and every link on its own), both
supports and both phases the filter acts in, states well beyond a walk's, and the strided views
the filter passes (the CRBA's rows, a block of the QP's matrix); and each kernel against the
numpy products it replaced (rounding).
"""

from __future__ import annotations

import numpy as np
import pytest
from bits import same_bits
from drawn_robots import drawn_robot
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.control import filter_kernel
from biped9.control.contact_filter import ContactFilter
from biped9.control.gains import inverse_mass_matrix
from biped9.hybrid.ground_reaction import GroundReactionModel
from biped9.sim.control_tick import phase_slice

native = pytest.importorskip("biped9.control._filter_kernel", reason="not built (no C compiler)")


@st.composite
def ticks(draw: st.DrawFn) -> dict[str, np.ndarray]:
    """A drawn robot's wrench map inputs at a random state, and the conditions' G and h."""
    robot = drawn_robot(draw(st.integers(0, 10_000)), draw(st.booleans()))
    support = draw(st.sampled_from(("left", "right")))
    phase = draw(st.sampled_from(("foot_flat", "kick")))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    j, jd = rng.uniform(-1.0, 1.0, 8), rng.uniform(-5.0, 5.0, 8)
    cut = phase_slice(phase)
    model, ground = robot.model(support, phase), GroundReactionModel(robot, support)
    G, h = ContactFilter(robot)._bounds[support, phase]
    return {
        "W": ground.wrench_rows(j, rows=4)[:, cut],  # strided
        "Dinv": inverse_mass_matrix(model, j[cut]),
        "w0": ground.wrench(j, jd, rng.uniform(-50.0, 50.0, 8), rows=4),
        "h": model.nonlinear_effects(j[cut], jd[cut]),
        "tau": rng.uniform(-200.0, 200.0, model.nv),  # x of the conditions
        "G": G,
        "g": h,
        "bias": rng.uniform(-100.0, 100.0, 3),
    }


def _wrench_map(kernel, t: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    m, n = t["W"].shape
    S, c = np.empty((m, n)), np.empty(m)
    kernel(t["W"], t["Dinv"], t["w0"], t["h"], S, c)
    return S, c


def _conditions(kernel, t: dict[str, np.ndarray], S: np.ndarray, c: np.ndarray) -> tuple:
    n = S.shape[1]
    A = np.full((7, n + 1), np.nan)  # the foot flat's layout: the wrench's rows are a block
    slack = np.empty(5)
    kernel(t["G"], t["g"], S[:3], c[:3] + t["bias"], t["tau"], A[:5, :n], slack)
    return A, slack


@settings(max_examples=40, deadline=None)
@given(ticks())
def test_the_twins_give_the_same_bits(t: dict[str, np.ndarray]) -> None:
    S, c = _wrench_map(native.wrench_map, t)
    S_py, c_py = _wrench_map(filter_kernel.wrench_map_py, t)
    assert same_bits(S, S_py) and same_bits(c, c_py)
    A, slack = _conditions(native.conditions, t, S, c)
    A_py, slack_py = _conditions(filter_kernel.conditions_py, t, S, c)
    assert same_bits(A, A_py) and same_bits(slack, slack_py)
    assert np.isnan(A[:, -1]).all() and np.isnan(A[5:]).all()  # only the block is written
    out, out_py = np.empty(5), np.empty(5)
    native.affine(A[:5, :-1], t["tau"], slack, out)
    filter_kernel.affine_py(A[:5, :-1], t["tau"], slack, out_py)
    assert same_bits(out, out_py)


@settings(max_examples=25, deadline=None)
@given(ticks())
def test_the_kernels_are_the_products_they_replaced(t: dict[str, np.ndarray]) -> None:
    """S = W D^-1 (D^-1 mirrored from its upper triangle), c = w0 - S h, A = G S, b - A tau
    with b = h - G c, M x + c: numpy's products to rounding."""
    S, c = _wrench_map(filter_kernel.wrench_map, t)
    D_inv = np.triu(t["Dinv"]) + np.triu(t["Dinv"], 1).T
    np.testing.assert_allclose(D_inv, t["Dinv"], rtol=1e-10, atol=1e-12)  # near symmetric
    want = t["W"] @ D_inv
    scale = np.abs(t["W"]) @ np.abs(D_inv)
    np.testing.assert_allclose(S, want, rtol=0, atol=1e-13 * scale.max())
    np.testing.assert_allclose(c, t["w0"] - S @ t["h"], rtol=1e-12, atol=1e-9)
    predicted = np.empty(4)
    filter_kernel.affine(S, t["tau"], c, predicted)
    np.testing.assert_allclose(predicted, S @ t["tau"] + c, rtol=1e-12, atol=1e-9)
    A, slack = _conditions(filter_kernel.conditions, t, S, c)
    n = S.shape[1]
    c_seen = c[:3] + t["bias"]
    np.testing.assert_allclose(A[:5, :n], t["G"] @ S[:3], rtol=1e-12, atol=1e-9)
    want_slack = t["g"] - t["G"] @ c_seen - t["G"] @ S[:3] @ t["tau"]
    np.testing.assert_allclose(slack, want_slack, rtol=1e-12, atol=1e-8)


def test_bad_input_is_refused_not_read() -> None:
    """Wrong sizes, a wrong dtype, a strided vector or a read-only output raise, in both."""
    W, D, v4, v7 = np.ones((4, 7)), np.eye(7), np.zeros(4), np.zeros(7)
    S, c = np.empty((4, 7)), np.empty(4)
    for kernel in (native.wrench_map, filter_kernel.wrench_map_py):
        with pytest.raises(ValueError, match="Dinv"):
            kernel(W, np.eye(6), v4, v7, S, c)
        with pytest.raises(ValueError, match="h"):
            kernel(W, D, v4, np.zeros(8), S, c)
        with pytest.raises(ValueError, match="S"):
            kernel(W, D, v4, v7, np.empty((3, 7)), c)
    for kernel in (native.affine, filter_kernel.affine_py):
        with pytest.raises(ValueError, match="x"):
            kernel(W, v4, v4, c)
    for kernel in (native.conditions, filter_kernel.conditions_py):
        with pytest.raises(ValueError, match="S"):
            kernel(np.ones((5, 3)), np.zeros(5), W, v4, v7, np.empty((5, 7)), np.empty(5))
    with pytest.raises(ValueError, match="float64"):
        native.affine(W, v7.astype(np.float32), v4, c)
    with pytest.raises(ValueError, match="C-contiguous"):
        native.affine(W, np.zeros(14)[::2], v4, c)
    read_only = np.empty(4)
    read_only.flags.writeable = False
    with pytest.raises(ValueError, match="read-only"):
        native.affine(W, v7, v4, read_only)
    with pytest.raises(ValueError, match="at most 64"):
        native.affine(np.ones((65, 1)), np.zeros(1), np.zeros(65), np.empty(65))
    with pytest.raises(TypeError, match="takes 4 arguments"):
        native.affine(W, v7, v4)


def test_outputs_may_be_inputs() -> None:
    """The results are written after every input is read: in-place calls agree."""
    rng = np.random.default_rng(3)
    for affine, wrench_map in (
        (native.affine, native.wrench_map),
        (filter_kernel.affine_py, filter_kernel.wrench_map_py),
    ):
        M, x, c = rng.standard_normal((4, 4)), rng.standard_normal(4), rng.standard_normal(4)
        want = np.empty(4)
        affine(M, x, c, want)
        affine(M, x, c, x)
        assert same_bits(x, want)
        W, D, w0, h = (rng.standard_normal(s) for s in ((4, 4), (4, 4), 4, 4))
        S, c_out = np.empty((4, 4)), np.empty(4)
        wrench_map(W, D, w0, h, S, c_out)
        wrench_map(W, D, w0, h, W, h)
        assert same_bits(W, S) and same_bits(h, c_out)
