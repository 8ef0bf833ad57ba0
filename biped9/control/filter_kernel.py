"""The contact filter's matrix products (`biped9.control.contact_filter`), compiled or not.

Where the filter's screen does not decide, its wrench map (w, tau_lock)(tau) = S tau + c,
S = W D^^-1, c = w_0 - S h^, and the conditions on it were numpy's products on 4 x 8 matrices:
OpenBLAS's, whose order of operations depends on the CPU it picks its kernels for, so no
compiled code could repeat their bits. Here they are plain sums in a fixed order,
``acc = 0; acc += a_k b_k`` for k ascending:

- `wrench_map`: S and c;
- `conditions`: the QP's A = G S and the slack b - A x, b = h - G c;
- `affine`: M x + c (the heel's and toe tip's loads).

Each kernel exists twice, with the same signature: in C (``_filter_kernel.c``, built when
biped9 is installed) and below in Python, operation for operation in the same order, so that
the two give the same bits (tests/control/test_filter_kernel.py). The C one is used when it was
built (`biped9.native`: ``BIPED9_PURE_PYTHON=1`` selects the Python one). `NATIVE` says which
is in use.

Outputs are written into arrays the caller passes (float64; vectors C-contiguous, matrices any
strides), after every input is read: an output may be an input of the call. The twins check
the sizes as the C kernels do, not the dtypes and strides.
"""

from __future__ import annotations

import numpy as np

from biped9 import native
from biped9.native import dot_in_order


def _shape(name: str, matrix: np.ndarray, rows: int, columns: int) -> None:
    if matrix.shape != (rows, columns):
        raise ValueError(f"{name}: expected a ({rows}, {columns}) matrix, got {matrix.shape}")


def _length(name: str, vector: np.ndarray, n: int) -> None:
    if len(vector) != n:
        raise ValueError(f"{name}: expected {n} values, got {len(vector)}")


def wrench_map_py(
    W: np.ndarray,
    Dinv: np.ndarray,
    w0: np.ndarray,
    h: np.ndarray,
    S: np.ndarray,
    c: np.ndarray,
) -> None:
    """Write S = W D^-1 and c = w0 - S h.

    Args:
        W: (m, n) the wrench's rows of the air model's mass matrix on the driven joints.
        Dinv: (n, n) D^-1 of the phase model, of which only the upper triangle and the diagonal
            are read (Pinocchio's computeMinverse computes only those).
        w0: (m,) the wrench at zero joint acceleration (the air model's RNEA).
        h: (n,) the phase model's bias C v + G.
        S: (m, n) out.
        c: (m,) out.
    """
    m, n = W.shape
    _shape("Dinv", Dinv, n, n)
    _length("w0", w0, m)
    _length("h", h, n)
    _shape("S", S, m, n)
    _length("c", c, m)
    D = Dinv.tolist()
    mirrored = [[D[j][k] if j <= k else D[k][j] for j in range(n)] for k in range(n)]  # columns
    h_ = h.tolist()
    S_, c_ = [], []
    for W_i, w0_i in zip(W.tolist(), w0.tolist(), strict=True):
        S_i = [dot_in_order(W_i, column) for column in mirrored]
        S_.append(S_i)
        c_.append(w0_i - dot_in_order(S_i, h_))
    S[:], c[:] = S_, c_


def affine_py(M: np.ndarray, x: np.ndarray, c: np.ndarray, out: np.ndarray) -> None:
    """Write out = M x + c, for M (m, n), x (n,), c (m,), out (m,)."""
    m, n = M.shape
    _length("x", x, n)
    _length("c", c, m)
    _length("out", out, m)
    x_ = x.tolist()
    out[:] = [dot_in_order(M_i, x_) + c_i for M_i, c_i in zip(M.tolist(), c.tolist(), strict=True)]


def conditions_py(
    G: np.ndarray,
    h: np.ndarray,
    S: np.ndarray,
    c: np.ndarray,
    x: np.ndarray,
    A: np.ndarray,
    slack: np.ndarray,
) -> None:
    """Write the conditions G (S x + c) <= h on x as A x <= b, and their slack at x.

    A = G S and slack = b - A x with b = h - G c; G (m, r), h (m,), S (r, n), c (r,), x (n,),
    A (m, n), slack (m,).
    """
    m, r = G.shape
    _length("h", h, m)
    _shape("S", S, r, S.shape[1])
    n = S.shape[1]
    _length("c", c, r)
    _length("x", x, n)
    _shape("A", A, m, n)
    _length("slack", slack, m)
    columns = S.T.tolist()
    c_, x_ = c.tolist(), x.tolist()
    A_, slack_ = [], []
    for G_i, h_i in zip(G.tolist(), h.tolist(), strict=True):
        A_i = [dot_in_order(G_i, column) for column in columns]
        b_i = h_i - dot_in_order(G_i, c_)
        A_.append(A_i)
        slack_.append(b_i - dot_in_order(A_i, x_))
    A[:], slack[:] = A_, slack_


_native = native.load("biped9.control._filter_kernel")
#: Whether the compiled kernels are in use (else their Python twins).
NATIVE = _native is not None
wrench_map = _native.wrench_map if _native else wrench_map_py
affine = _native.affine if _native else affine_py
conditions = _native.conditions if _native else conditions_py
