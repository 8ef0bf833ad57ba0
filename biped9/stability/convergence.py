"""How many steps the map takes from a start state to within a tolerance of its fixed point."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biped9.errors import check_shape
from biped9.stability.errors import ReturnMapFailedError, check_count, check_positive
from biped9.stability.return_map import ReturnMap, apply_map, as_state


@dataclass(frozen=True, eq=False)
class Convergence:
    """The iterates P^k(x0) measured against the fixed point.

    Attributes:
        converged: whether some |P^k(x0) - x*| < tol within the allowed steps.
        steps: the least such k (0: x0 is already within tol), None if not converged.
        distances: (K + 1,) |P^k(x0) - x*| for k = 0..K, the last iterate computed
            (Euclidean norm, section units).
        reason: why it did not converge ("" when it did).
    """

    converged: bool
    steps: int | None
    distances: np.ndarray
    reason: str


def steps_to_converge(
    return_map: ReturnMap,
    x0: np.ndarray,
    x_star: np.ndarray,
    *,
    tol: float = 1e-6,
    max_steps: int = 50,
) -> Convergence:
    """Iterate P from ``x0`` until |P^k(x0) - x*| < tol.

    Args:
        return_map: the map P on the section.
        x0: (n,) the start state.
        x_star: (n,) the fixed point.
        tol: the distance that counts as arrived (Euclidean norm, section units).
        max_steps: steps at most (evaluations of P).

    Returns:
        The convergence; not converged, with a reason, if P failed (the system fell) or the
        iterates were still farther than ``tol`` after ``max_steps``.

    Raises:
        StabilityError: bad states, tolerance or step count (before P is called).
        ShapeError: ``x0`` and ``x_star`` differ in shape.
    """
    x = as_state("x0", x0)
    target = as_state("x_star", x_star)
    check_shape("x_star", target, x.shape)
    tol = check_positive("tol", tol)
    check_count("max_steps", max_steps)
    distances = [float(np.linalg.norm(x - target))]
    for k in range(max_steps + 1):
        if distances[-1] < tol:
            return Convergence(True, k, np.array(distances), "")
        if k == max_steps:
            break
        try:
            x = apply_map(return_map, x)
        except ReturnMapFailedError as failure:
            reason = f"the map failed at step {k + 1}: {failure.reason}"
            return Convergence(False, None, np.array(distances), reason)
        distances.append(float(np.linalg.norm(x - target)))
    reason = f"still {distances[-1]:.3g} from the fixed point after {max_steps} steps"
    return Convergence(False, None, np.array(distances), reason)
