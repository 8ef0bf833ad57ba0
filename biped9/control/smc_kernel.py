"""The sliding-mode controller's arithmetic per tick (eqs. 10-13, 18, 21), compiled or not.

A tick of `SlidingModeController` is a few Pinocchio calls (RNEA, Coriolis matrix, D^-1) and
arithmetic on 7- or 8-element arrays between them. Done with numpy, the arithmetic (a few dozen
small operations, most of their cost numpy's call overhead) took 48 of the tick's 56 us. Here
each equation's arithmetic is one call:

- `reference_motion`: q_r', q_r'' and s from the state and the reference (eqs. 10-13);
- `bound_terms`, `torque_error`: the bound of eq. (18) and K (`ModelErrorBound`);
- `reference_torque`: tau^ = RNEA(q, q', q_r'') - C (q' - q_r'), eq. (17), from the two
  Pinocchio terms;
- `balanced_law`: tau = tau^ - clip(lambda m s, -K, K), eq. (21) with the balanced layer.

The product C (q' - q_r') was numpy's (OpenBLAS's) before 2026-12-22: OpenBLAS picks its
kernels by CPU (AVX2, AVX-512), so its bits held on one kind of CPU only; moving it and the
round's other products to fixed-order loops moved the walks once (docs/sweeps.md, "Cost",
sixth round: box robots that walk by up to 6.9e-8 rad).

Each kernel exists twice, with the same signature: in C (``_smc_kernel.c``, built when biped9
is installed) and below in Python, operation for operation in the same order, so that the two
give the same bits (the tests draw states and compare them with ``np.array_equal``). The C
one is used when it was built (`biped9.native`: ``BIPED9_PURE_PYTHON=1`` selects the Python
one). `NATIVE` says which is in use.

Outputs are written into arrays the caller passes (float64, C-contiguous); an output may be the
same array as an input of the call, except `bound_terms`' two. Matrices may have any strides.
The bound's tables are `pack_tables`'. The twins check the sizes as the C kernels do, not the
dtypes and strides (they read any numbers).
"""

from __future__ import annotations

import math

import numpy as np

from biped9 import native
from biped9.errors import ShapeError
from biped9.native import dot_in_order

#: The most joints a chain may have (the C kernels' fixed buffers; the biped's have 7 or 8).
MAX_NV = 64


def pack_tables(
    sign: np.ndarray,
    c: np.ndarray,
    a: np.ndarray,
    b: np.ndarray,
    weights: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """The bound's tables as the kernels read them: (floats, ints).

    Args:
        sign: (n,) each joint's sign along the common axis: body k's angle is
            theta_k = sum_{j < k} sign_j q_j (k = 1..n).
        c: (T,) complex coefficients: term t is p_t = c_t conj(e_a) e_b, with e_k = exp(i
            theta_k) and e_0 = 1.
        a: (T,) the index a of each term (0..n).
        b: (T,) the index b of each term (0..n).
        weights: (T, n n + n): |Re p_t| and |Im p_t| times weights[t] add to the Re and Im
            accumulators (`bound_terms`). The first n n columns are a symmetric (n, n) block
            (row-major): only its upper triangle is read.

    Returns:
        floats = [sign, Re c, Im c, the nonzero weights row by row], ints = [n, T, nnz, a, b,
        the rows' starts (T + 1), the nonzero weights' columns].
    """
    n, terms = len(sign), len(c)
    if (
        not 1 <= n <= MAX_NV
        or len(a) != terms
        or len(b) != terms
        or weights.shape
        != (
            terms,
            n * n + n,
        )
    ):
        raise ShapeError(
            f"pack_tables: expected 1 <= n <= {MAX_NV} (got {n}), {terms} a and b, and weights "
            f"of shape ({terms}, {n * n + n}) (got {len(a)}, {len(b)}, {weights.shape})"
        )
    weights = weights.copy()
    block = weights[:, : n * n].reshape(terms, n, n)
    if not np.array_equal(block, block.transpose(0, 2, 1)):
        raise ShapeError("pack_tables: the weights' (n, n) blocks are not symmetric")
    block[:, *np.tril_indices(n, -1)] = 0.0  # mirrored from the upper triangle
    rows, columns = np.nonzero(weights)  # row-major order: row by row, columns ascending
    starts = np.searchsorted(rows, np.arange(terms + 1))
    floats = np.concatenate([sign, c.real, c.imag, weights[rows, columns]]).astype(float)
    ints = np.concatenate([[n, terms, len(rows)], a, b, starts, columns]).astype(np.int64)
    floats.flags.writeable = ints.flags.writeable = False
    return floats, ints


def _unpacked(floats: np.ndarray, ints: np.ndarray) -> tuple[int, list[float], list[int]]:
    n, terms, nnz = (int(x) for x in ints[:3])
    if len(ints) != 3 + 3 * terms + 1 + nnz or len(floats) != n + 2 * terms + nnz:
        raise ValueError("the bound's tables do not fit together")
    return n, floats.tolist(), ints.tolist()


def _bound_terms(floats: np.ndarray, ints: np.ndarray, q: np.ndarray) -> tuple[list, list]:
    """(re, im) as lists: see `bound_terms`."""
    n, fs, ix = _unpacked(floats, ints)
    terms, nnz = ix[1], ix[2]
    columns = n * n + n
    c_re, c_im, w = fs[n : n + terms], fs[n + terms : n + 2 * terms], fs[n + 2 * terms :]
    a, b = ix[3 : 3 + terms], ix[3 + terms : 3 + 2 * terms]
    row, col = ix[3 + 2 * terms : 4 + 3 * terms], ix[4 + 3 * terms :]
    if len(q) != n:
        raise ValueError(f"q: expected {n} values, got {len(q)}")
    e_re, e_im, theta = [1.0], [0.0], 0.0
    for k, q_k in enumerate(q.tolist()):
        theta += fs[k] * q_k
        finite = math.isfinite(theta)  # C's cos and sin of inf are NaN; math's raise
        e_re.append(math.cos(theta) if finite else math.nan)
        e_im.append(math.sin(theta) if finite else math.nan)
    re, im = [0.0] * columns, [0.0] * columns
    for t in range(terms):
        ka, kb, first, last = a[t], b[t], row[t], row[t + 1]
        if not (0 <= ka <= n and 0 <= kb <= n and 0 <= first <= last <= nnz):
            raise ValueError("the bound's tables index outside their arrays")
        u_re = e_re[ka] * e_re[kb] + e_im[ka] * e_im[kb]
        u_im = e_re[ka] * e_im[kb] - e_im[ka] * e_re[kb]
        p_re = abs(c_re[t] * u_re - c_im[t] * u_im)
        p_im = abs(c_re[t] * u_im + c_im[t] * u_re)
        for k in range(first, last):
            column = col[k]
            if not 0 <= column < columns:
                raise ValueError("the bound's tables index outside their arrays")
            re[column] += p_re * w[k]
            im[column] += p_im * w[k]
    for i in range(n):  # the symmetric blocks: the lower triangle mirrors
        for j in range(i + 1, n):
            re[j * n + i] = re[i * n + j]
            im[j * n + i] = im[i * n + j]
    return re, im


def bound_terms_py(
    floats: np.ndarray, ints: np.ndarray, q: np.ndarray, re: np.ndarray, im: np.ndarray
) -> None:
    """Write sum_t |Re p_t| weights[t] into re and sum_t |Im p_t| weights[t] into im.

    With `pack_tables`' terms p_t at the joint angles q (n,), summed over t in order; the two
    (n, n) blocks are made symmetric (their lower triangles copy the upper ones). For
    `ModelErrorBound`'s tables, re holds vec dD then dG, im vec dD' (then terms it does not
    use).
    """
    if np.shares_memory(re, im):
        raise ValueError("re and im overlap")
    re[:], im[:] = _bound_terms(floats, ints, q)


def torque_error_py(
    floats: np.ndarray,
    ints: np.ndarray,
    q: np.ndarray,
    v: np.ndarray,
    qd_r: np.ndarray,
    qdd_r: np.ndarray,
    margin: np.ndarray,
    out: np.ndarray,
) -> None:
    """Write the bound of eq. (18) plus a margin into out (K of eq. 18 for the margin eta).

    The bound is sum_j dD_ij |q_r''_j| + sum_j dC_ij |q_r'_j| + dG_i.

    With dC_ij = sum_l 0.5 (dD'_ij + dD'_il + dD'_jl) |v_l| (`ModelErrorBound`), summed as
    0.5 (sum|v| (dD' w)_i + (dD' |v|)_i sum w + w . dD' |v|) for w = |q_r'|.
    """
    re, im = _bound_terms(floats, ints, q)
    n = len(out)
    margins = margin.tolist()
    if not len(q) == len(v) == len(qd_r) == len(qdd_r) == len(margins) == n == ints[0]:
        raise ValueError("torque_error: the arrays do not fit the tables")
    nn = n * n
    abs_v = [abs(x) for x in v.tolist()]
    abs_w = [abs(x) for x in qd_r.tolist()]
    abs_a = [abs(x) for x in qdd_r.tolist()]
    sum_v, sum_w = 0.0, 0.0
    for j in range(n):
        sum_v += abs_v[j]
        sum_w += abs_w[j]
    w_dDp_v = 0.0
    for i in range(n):
        total = 0.0
        for j in range(n):
            total += im[i * n + j] * abs_v[j]
        w_dDp_v += abs_w[i] * total
    x = [sum_v * abs_w[j] + sum_w * abs_v[j] for j in range(n)]
    for i in range(n):
        coriolis, inertial = 0.0, 0.0
        for j in range(n):
            coriolis += im[i * n + j] * x[j]
            inertial += re[i * n + j] * abs_a[j]
        out[i] = ((inertial + 0.5 * (coriolis + w_dDp_v)) + re[nn + i]) + margins[i]


def reference_motion_py(
    q: np.ndarray,
    v: np.ndarray,
    q_d: np.ndarray,
    qd_d: np.ndarray,
    qdd_d: np.ndarray,
    lam: np.ndarray,
    qd_r: np.ndarray,
    qdd_r: np.ndarray,
    s: np.ndarray,
) -> None:
    """Write q_r' = q_d' - Lambda q~, q_r'' = q_d'' - Lambda q~', s = q~' + Lambda q~ (eqs. 10-13).

    With q~ = q - q_d and q~' = q' - q_d'; all (n,).
    """
    arrays = (q, v, q_d, qd_d, qdd_d, lam, qd_r, qdd_r, s)
    lists = zip(*(x.tolist() for x in arrays[:6]), strict=True)
    if len({len(x) for x in arrays}) != 1:
        raise ValueError("reference_motion: the arrays differ in length")
    for i, (q_i, v_i, q_di, qd_di, qdd_di, lam_i) in enumerate(lists):
        q_err, v_err = q_i - q_di, v_i - qd_di
        qd_r[i] = qd_di - lam_i * q_err
        qdd_r[i] = qdd_di - lam_i * v_err
        s[i] = v_err + lam_i * q_err


def reference_torque_py(
    rnea: np.ndarray, C: np.ndarray, v: np.ndarray, qd_r: np.ndarray, out: np.ndarray
) -> None:
    """Write rnea - C (v - q_r') into out (eq. 17's tau^ from the RNEA at q_r'', all (n,)).

    Each row's sum in the columns' order, from 0 (`sliding_mode.reference_torque`).
    """
    n = len(rnea)
    if C.shape != (n, n) or not len(v) == len(qd_r) == len(out) == n:
        raise ValueError("reference_torque: the arrays differ in size")
    if n > MAX_NV:
        raise ValueError(f"reference_torque: at most {MAX_NV} joints")
    w = [v_k - r_k for v_k, r_k in zip(v.tolist(), qd_r.tolist(), strict=True)]
    out[:] = [
        rnea_i - dot_in_order(C_i, w) for rnea_i, C_i in zip(rnea.tolist(), C.tolist(), strict=True)
    ]


def _maximum(x: float, y: float) -> float:
    """The maximum as numpy's: a NaN x wins, y wins ties (+0 and -0)."""
    return x if (x > y or math.isnan(x)) else y


def _minimum(x: float, y: float) -> float:
    """The minimum as numpy's: a NaN x wins, y wins ties (+0 and -0)."""
    return x if (x < y or math.isnan(x)) else y


def balanced_law_py(
    tau_hat: np.ndarray,
    K: np.ndarray,
    s: np.ndarray,
    Minv: np.ndarray,
    lam: np.ndarray,
    light_lam: np.ndarray,
    light_inertia: float,
    tau: np.ndarray,
) -> None:
    """Write tau^ - clip(bandwidth m s, -K, K) into tau, m_i = 1 / (D^-1)_ii (eq. 21, balanced).

    The bandwidth is light_lam_i where m_i < light_inertia, lam_i elsewhere
    (`SlidingModeController`).
    """
    n = len(tau)
    if (
        Minv.shape != (n, n)
        or not len(tau_hat) == len(K) == len(s) == len(lam) == len(light_lam) == n
    ):
        raise ValueError("balanced_law: the arrays differ in size")
    rows = zip(
        tau_hat.tolist(), K.tolist(), s.tolist(), lam.tolist(), light_lam.tolist(), strict=True
    )
    for i, (tau_i, K_i, s_i, lam_i, light_i) in enumerate(rows):
        with np.errstate(divide="ignore"):  # 1 / 0 is inf, as in C
            inertia = float(1.0 / np.float64(Minv[i, i]))
        bandwidth = light_i if inertia < light_inertia else lam_i
        layer = bandwidth * inertia * s_i
        tau[i] = tau_i - _minimum(_maximum(layer, -K_i), K_i)


_native = native.load("biped9.control._smc_kernel")
#: Whether the compiled kernels are in use (else their Python twins).
NATIVE = _native is not None
bound_terms = _native.bound_terms if _native else bound_terms_py
torque_error = _native.torque_error if _native else torque_error_py
reference_motion = _native.reference_motion if _native else reference_motion_py
reference_torque = _native.reference_torque if _native else reference_torque_py
balanced_law = _native.balanced_law if _native else balanced_law_py
