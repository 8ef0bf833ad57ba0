"""The sliding-mode kernels: the compiled ones and their Python twins give the same bits.

Over robots drawn across the paper's box (both legs alike and every link on its own), both
chains of the tick, and states well beyond a walk's; and each kernel against the numpy
arithmetic it replaced (the same bits where the order of operations is the same, else
rounding).
"""

from __future__ import annotations

import numpy as np
import pytest
from bits import same_bits
from drawn_robots import drawn_robot
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.control import ModelErrorBound, smc_kernel
from biped9.control.gains import inverse_mass_matrix
from biped9.model import PhaseModel

native = pytest.importorskip("biped9.control._smc_kernel", reason="not built (no C compiler)")
PHASES = ("kick", "foot_flat")


def _model(seed: int, symmetric: bool, support: str, phase: str) -> PhaseModel:
    return drawn_robot(seed, symmetric).model(support, phase)


@st.composite
def ticks(draw: st.DrawFn) -> tuple[PhaseModel, ModelErrorBound, list[np.ndarray]]:
    """A drawn robot's chain, its bound and six (n,) vectors: q, v, q_r', q_r'', s, eta."""
    model = _model(
        draw(st.integers(0, 10_000)),
        draw(st.booleans()),
        draw(st.sampled_from(("left", "right"))),
        draw(st.sampled_from(PHASES)),
    )
    n = model.nv
    scales = (3.0, 20.0, 20.0, 500.0, 50.0, 10.0)
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    vectors = [scale * rng.standard_normal(n) for scale in scales]
    vectors[5] = np.abs(vectors[5])
    return model, ModelErrorBound(model.model), vectors


@settings(max_examples=40, deadline=None)
@given(ticks())
def test_the_twins_give_the_same_bits(tick: tuple) -> None:
    model, bound, (q, v, w, a, s, eta) = tick
    n, floats, ints = model.nv, *bound.tables
    for kernel, twin in ((native.bound_terms, smc_kernel.bound_terms_py),):
        out = [np.empty(n * n + n) for _ in range(4)]
        kernel(floats, ints, q, out[0], out[1])
        twin(floats, ints, q, out[2], out[3])
        assert same_bits(out[0], out[2]) and same_bits(out[1], out[3])
    K, K_py = np.empty(n), np.empty(n)
    native.torque_error(floats, ints, q, v, w, a, eta, K)
    smc_kernel.torque_error_py(floats, ints, q, v, w, a, eta, K_py)
    assert same_bits(K, K_py)
    motion, motion_py = [np.empty(n) for _ in range(3)], [np.empty(n) for _ in range(3)]
    native.reference_motion(q, v, w, a, s, eta, *motion)
    smc_kernel.reference_motion_py(q, v, w, a, s, eta, *motion_py)
    assert all(map(np.array_equal, motion, motion_py))
    rnea, C = model.inverse_dynamics(q, v, a), model.coriolis_matrix(q, v)
    hat, hat_py = np.empty(n), np.empty(n)
    native.reference_torque(rnea, C, v, w, hat)
    smc_kernel.reference_torque_py(rnea, C, v, w, hat_py)
    assert same_bits(hat, hat_py)
    Minv = inverse_mass_matrix(model, q)
    tau, tau_py = np.empty(n), np.empty(n)
    native.balanced_law(w, K, s, Minv, eta, 3 * eta, 1e-2, tau)
    smc_kernel.balanced_law_py(w, K, s, Minv, eta, 3 * eta, 1e-2, tau_py)
    assert same_bits(tau, tau_py)


@settings(max_examples=25, deadline=None)
@given(ticks())
def test_the_bound_is_the_sum_of_its_terms(tick: tuple) -> None:
    """dD, dD', dG against the dense formula: |Re|, |Im| of c exp(i phase . q) times the weights."""
    model, bound, (q, v, w, a, _, eta) = tick
    n, (floats, ints) = model.nv, bound.tables
    terms, nnz = int(ints[1]), int(ints[2])
    sign, c = floats[:n], floats[n : n + terms] + 1j * floats[n + terms : n + 2 * terms]
    first, second = ints[3 : 3 + terms], ints[3 + terms : 3 + 2 * terms]
    starts, columns = ints[3 + 2 * terms : 4 + 3 * terms], ints[4 + 3 * terms :]
    weights = np.zeros((terms, n * n + n))
    rows = np.repeat(np.arange(terms), np.diff(starts))
    weights[rows, columns] = floats[n + 2 * terms :]
    assert len(columns) == nnz
    theta = np.concatenate([[0.0], np.cumsum(sign * q)])
    p = c * np.exp(1j * (theta[second] - theta[first]))
    dense = np.abs(np.stack([p.real, p.imag])) @ weights  # the upper triangles
    dD, dDp, dG = (bound.mass_matrix(q), bound.mass_matrix_derivative(q), bound.gravity(q))
    upper = np.triu_indices(n)
    scale = np.abs(p) @ np.abs(weights)
    for got, want, sc in (
        (dD[upper], dense[0, : n * n].reshape(n, n)[upper], scale[: n * n].reshape(n, n)[upper]),
        (dDp[upper], dense[1, : n * n].reshape(n, n)[upper], scale[: n * n].reshape(n, n)[upper]),
        (dG, dense[0, n * n :], scale[n * n :]),
    ):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-14 * sc.max() + 1e-300)
    assert same_bits(dD, dD.T) and same_bits(dDp, dDp.T)
    # the bound of eq. (18) from the matrices, as `ModelErrorBound` documents it
    dC = bound.coriolis_matrix(q, v)
    want = dD @ np.abs(a) + dC @ np.abs(w) + dG + eta
    K = np.empty(n)
    smc_kernel.torque_error(floats, ints, q, v, w, a, eta, K)
    np.testing.assert_allclose(K, want, rtol=1e-12)


@settings(max_examples=25, deadline=None)
@given(ticks())
def test_the_law_is_numpys_to_the_bit(tick: tuple) -> None:
    """reference_motion and balanced_law do numpy's element-wise operations in numpy's order."""
    model, _, (q, v, q_d, qd_d, qdd_d, lam) = tick
    n = model.nv
    qd_r, qdd_r, s = np.empty(n), np.empty(n), np.empty(n)
    smc_kernel.reference_motion(q, v, q_d, qd_d, qdd_d, lam, qd_r, qdd_r, s)
    q_err, v_err = q - q_d, v - qd_d
    assert same_bits(qd_r, qd_d - lam * q_err)
    assert same_bits(qdd_r, qdd_d - lam * v_err)
    assert same_bits(s, v_err + lam * q_err)
    Minv = inverse_mass_matrix(model, q)
    K = np.abs(qdd_d)
    K[0] = 0.0  # eta = 0 and no uncertainty: the layer is closed
    s[1] = np.nan  # a NaN goes through, as numpy's maximum and minimum let it
    tau = np.empty(n)
    smc_kernel.balanced_law(qd_r, K, s, Minv, lam, 3 * lam, 1e-2, tau)
    inertia = 1.0 / Minv.diagonal()
    bandwidth = np.where(inertia < 1e-2, 3 * lam, lam)
    want = qd_r - np.minimum(np.maximum(bandwidth * inertia * s, -K), K)
    assert same_bits(tau, want) and np.isnan(tau[1])


@settings(max_examples=25, deadline=None)
@given(ticks())
def test_the_nominal_torque_is_the_dynamics_at_the_reference(tick: tuple) -> None:
    """reference_torque is D q_r'' + C q_r' + G (eq. 17) from the CRBA and the Coriolis matrix,
    to rounding (its product sums in a fixed order, numpy's BLAS in another)."""
    model, _, (q, v, w, a, _, _) = tick
    n = model.nv
    tau = np.empty(n)
    smc_kernel.reference_torque(
        model.inverse_dynamics(q, v, a), model.coriolis_matrix(q, v), v, w, tau
    )
    want = model.mass_matrix(q) @ a + model.coriolis_matrix(q, v) @ w + model.gravity(q)
    scale = np.abs(model.mass_matrix(q)) @ np.abs(a) + np.abs(model.coriolis_matrix(q, v)) @ np.abs(
        w
    )
    np.testing.assert_allclose(tau, want, rtol=0, atol=1e-13 * (scale.max() + np.abs(want).max()))


def test_bad_input_is_refused_not_read(robot_bound: tuple) -> None:
    """Wrong sizes, a broken table or a wrong dtype raise; nothing reads outside a buffer."""
    bound, n = robot_bound
    floats, ints = bound.tables
    q, out, re = np.zeros(n), np.empty(n), np.empty(n * n + n)
    for kernel in (native.torque_error, smc_kernel.torque_error_py):
        with pytest.raises(ValueError):
            kernel(floats, ints, np.zeros(n + 1), q, q, q, q, out)
    broken = ints.copy()
    broken[3] = n + 1  # a term's first index beyond the bodies
    for kernel in (native.bound_terms, smc_kernel.bound_terms_py):
        with pytest.raises(ValueError, match="outside"):
            kernel(floats, broken, q, re, re.copy())
    with pytest.raises(ValueError, match="do not fit"):
        native.bound_terms(floats[:-1], ints, q, re, re.copy())
    with pytest.raises(ValueError, match="float64"):
        native.bound_terms(floats, ints, q.astype(np.float32), re, re.copy())
    with pytest.raises(ValueError, match="C-contiguous"):
        native.reference_motion(*[np.zeros(2 * n)[::2]] * 6, out, out.copy(), out.copy())
    with pytest.raises(TypeError, match="takes 5 arguments"):
        native.bound_terms(floats, ints, q, re)
    for kernel in (native.reference_torque, smc_kernel.reference_torque_py):
        with pytest.raises(ValueError):
            kernel(q, np.zeros((n, n + 1)), q, q, out)
        with pytest.raises(ValueError):
            kernel(q, np.zeros((n, n)), q, np.zeros(n - 1), out)


@pytest.fixture(scope="module")
def robot_bound() -> tuple[ModelErrorBound, int]:
    model = _model(0, True, "left", "kick")
    return ModelErrorBound(model.model), model.nv


@pytest.mark.parametrize("bad", [np.inf, -np.inf, np.nan, 1e308])
def test_the_twins_agree_beyond_finite_angles(robot_bound: tuple, bad: float) -> None:
    """An infinite or overflowing angle gives NaN bounds in both (C's cos of inf is NaN)."""
    bound, n = robot_bound
    q = np.zeros(n)
    q[:2] = bad
    outs = [np.empty(n * n + n) for _ in range(4)]
    native.bound_terms(*bound.tables, q, outs[0], outs[1])
    smc_kernel.bound_terms_py(*bound.tables, q, outs[2], outs[3])
    assert same_bits(outs[0], outs[2]) and same_bits(outs[1], outs[3])
    assert np.isnan(outs[0]).any()


def test_signed_zeros_and_nans_are_numpys() -> None:
    """The clip of eq. (21) at K = 0 keeps numpy's sign of zero; a NaN goes through."""
    values = np.array([0.0, -0.0, 1.0, -1.0, np.nan, np.inf])
    s, K = np.meshgrid(values, np.abs(values))
    s, K = s.ravel(), K.ravel()
    n = len(s)
    tau_hat, lam, Minv = np.zeros(n), np.ones(n), np.eye(n)
    want = tau_hat - np.minimum(np.maximum(lam * 1.0 * s, -K), K)
    for law in (native.balanced_law, smc_kernel.balanced_law_py):
        tau = np.empty(n)
        law(tau_hat, K, s, Minv, lam, lam, 0.0, tau)
        assert same_bits(tau, want)


def test_outputs_may_be_inputs() -> None:
    """reference_motion and reference_torque read every input before they write: in-place
    calls agree."""
    rng = np.random.default_rng(2)
    for kernel in (native.reference_motion, smc_kernel.reference_motion_py):
        arrays = [rng.standard_normal(8) for _ in range(6)]
        want = [np.empty(8) for _ in range(3)]
        kernel(*arrays, *want)
        kernel(*arrays, arrays[5], arrays[4], arrays[0])  # qd_r into lambda, s into q
        assert same_bits(arrays[5], want[0]) and same_bits(arrays[4], want[1])
        assert same_bits(arrays[0], want[2])
    for kernel in (native.reference_torque, smc_kernel.reference_torque_py):
        rnea, C, v, w = (
            rng.standard_normal(8),
            rng.standard_normal((8, 8)),
            *rng.standard_normal((2, 8)),
        )
        want = np.empty(8)
        kernel(rnea, C, v, w, want)
        for inout in (rnea, v, w):
            before = inout.copy()
            kernel(rnea, C, v, w, inout)
            assert same_bits(inout, want)
            inout[:] = before
