"""The multipliers of a fixed point: the eigenvalues of DP(x*), at two or more difference steps.

For a periodic orbit, these are its nontrivial Floquet multipliers; the orbit is (locally,
orbitally) stable when all lie inside the unit circle. DP is differenced at each step size; the
eigenvalues of each are matched one-to-one to the first step's (least total distance), and the
largest distance is the agreement: it bounds how many digits of the multipliers the differences
can be trusted for.

When the section's coordinates hold more numbers than the section has dimensions (the full state
just after touchdown, with the touchdown condition fixing one combination), pass an orthonormal
``tangent_basis`` B of the directions the section keeps: the multipliers are then those of
B^T DP B, from differences along B. If P's image lies in span(B), these are the eigenvalues of DP
without the zeros of the directions P collapses; if the left-out directions are neutral and do
not feed back into the kept ones, they are the eigenvalues of the kept dynamics.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from biped9.stability.errors import StabilityError, check_positive
from biped9.stability.jacobian import central_differences, check_scale, direction_steps
from biped9.stability.return_map import ReturnMap, as_state

#: How far from orthonormal a tangent basis may be: |B^T B - I| (max entry).
BASIS_TOLERANCE = 1e-10


@dataclass(frozen=True, eq=False)
class Multipliers:
    """The eigenvalues of DP at a fixed point, from central differences at several steps.

    Attributes:
        values: (m,) complex multipliers at the first step, largest modulus first.
        jacobian: (m, m) DP at the first step (B^T DP B with a tangent basis).
        steps: the relative difference steps, the reported one first.
        values_per_step: each step's (m,) multipliers, matched in order to ``values``.
        agreement: largest |lambda(step_0) - lambda(step_k)| over matched pairs and k >= 1.
    """

    values: np.ndarray
    jacobian: np.ndarray
    steps: tuple[float, ...]
    values_per_step: tuple[np.ndarray, ...]
    agreement: float

    @property
    def max_abs(self) -> float:
        """The largest modulus |lambda|."""
        return float(np.max(np.abs(self.values)))

    @property
    def stable(self) -> bool:
        """Whether every multiplier lies strictly inside the unit circle."""
        return self.max_abs < 1.0


def check_tangent_basis(tangent_basis: np.ndarray | None, n: int) -> np.ndarray:
    """The tangent basis, checked (None: the identity, every coordinate kept).

    Args:
        tangent_basis: (n, m) orthonormal columns, m <= n.
        n: the section's dimension.

    Returns:
        (n, m) the basis as a float array.

    Raises:
        StabilityError: unless it has n rows, 1 <= m <= n columns and is orthonormal.
    """
    if tangent_basis is None:
        return np.eye(n)
    basis = np.array(tangent_basis, dtype=float)
    if basis.ndim != 2 or basis.shape[0] != n or not 1 <= basis.shape[1] <= n:
        shape = basis.shape
        raise StabilityError(f"expected tangent_basis of shape ({n}, m), m <= {n}, got {shape}")
    error = np.max(np.abs(basis.T @ basis - np.eye(basis.shape[1])))
    if not error <= BASIS_TOLERANCE:
        raise StabilityError(f"tangent_basis must be orthonormal, |B^T B - I| = {error:.3g}")
    return basis


def match_eigenvalues(reference: np.ndarray, other: np.ndarray) -> np.ndarray:
    """Reorder ``other`` to pair each of ``reference`` with its nearest (least total distance).

    Args:
        reference: (m,) complex eigenvalues.
        other: (m,) complex eigenvalues of a nearby matrix.

    Returns:
        (m,) ``other``, reordered so that ``other[i]`` pairs with ``reference[i]``.
    """
    cost = np.abs(reference[:, None] - other[None, :])
    rows, columns = linear_sum_assignment(cost)
    return np.asarray(other[columns[np.argsort(rows)]])


def compute_multipliers(
    return_map: ReturnMap,
    x_star: np.ndarray,
    *,
    steps: tuple[float, ...] = (1e-5, 1e-4),
    scale: np.ndarray | None = None,
    tangent_basis: np.ndarray | None = None,
) -> Multipliers:
    """The multipliers of the fixed point ``x_star``, with their agreement across steps.

    Args:
        return_map: the map P on the section.
        x_star: (n,) the fixed point.
        steps: two or more distinct relative difference steps; the first is reported.
        scale: (n,) per-coordinate scale of the difference step (None: all ones).
        tangent_basis: (n, m) orthonormal directions the section keeps (None: all n).

    Returns:
        The multipliers; costs 2 m len(steps) evaluations of P.

    Raises:
        ReturnMapFailedError: P failed at a perturbed state (the fixed point sits on the edge of
            where the system works; smaller steps may help).
        StabilityError: fewer than two steps, repeated or non-positive steps, a bad scale or
            basis.
    """
    x = as_state("x_star", x_star)
    steps = tuple(check_positive("difference step", h) for h in steps)
    if len(steps) < 2 or len(set(steps)) != len(steps):
        raise StabilityError(f"need two or more distinct difference steps, got {steps}")
    scale_array = check_scale(scale, x.size)
    basis = check_tangent_basis(tangent_basis, x.size)
    jacobians = [
        basis.T @ central_differences(return_map, x, basis, direction_steps(basis, h, scale_array))
        for h in steps
    ]
    first = np.linalg.eigvals(jacobians[0]).astype(complex)
    first = first[np.lexsort((np.angle(first), -np.abs(first)))]
    others = [np.linalg.eigvals(j).astype(complex) for j in jacobians[1:]]
    per_step = (first, *(match_eigenvalues(first, values) for values in others))
    agreement = max(float(np.max(np.abs(first - values))) for values in per_step[1:])
    return Multipliers(first, jacobians[0], steps, per_step, agreement)
