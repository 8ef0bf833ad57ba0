"""The fixed point x* = P(x*) of a return map, by damped Newton on F(x) = P(x) - x.

Each iteration differences P (central, 2 n evaluations) for J = DP - I, solves J dx = -F by
least squares (a neutral direction makes J singular; least squares then takes the step of least
norm), and halves the step until the residual |F| falls by the Armijo fraction. A map that fails
at a trial state counts as no decrease there, so the search backs off towards the last good
state. Failure to converge is a result, never an exception.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biped9.stability.errors import ReturnMapFailedError, check_count, check_positive
from biped9.stability.jacobian import central_difference_jacobian, check_scale
from biped9.stability.return_map import ReturnMap, apply_map, as_state

#: Sufficient decrease asked of a damped step: |F(x + a dx)| <= (1 - ARMIJO a) |F(x)|.
ARMIJO = 1e-4
#: Smallest damping factor the line search tries before it gives up.
MIN_DAMPING = 2.0**-10


@dataclass(frozen=True, eq=False)
class NewtonIterate:
    """One state of the Newton iteration.

    Attributes:
        x: (n,) the iterate.
        residual: |P(x) - x|, Euclidean norm in the section's units.
        damping: the factor of the Newton step that reached it (0 for the start).
    """

    x: np.ndarray
    residual: float
    damping: float


@dataclass(frozen=True, eq=False)
class FixedPointResult:
    """What the search for a fixed point found.

    Attributes:
        converged: whether |P(x) - x| <= tol at ``x``.
        x: (n,) the fixed point if converged, else the best iterate (the start if P failed
            there).
        residual: |P(x) - x| at ``x`` (inf if P failed at the start).
        history: every accepted iterate, the start first.
        map_failed: the search stopped because P failed (at the start or while differencing).
        reason: why it stopped without converging ("" when converged).
    """

    converged: bool
    x: np.ndarray
    residual: float
    history: tuple[NewtonIterate, ...]
    map_failed: bool
    reason: str

    @property
    def iterations(self) -> int:
        """Newton steps taken."""
        return len(self.history) - 1


def find_fixed_point(
    return_map: ReturnMap,
    x0: np.ndarray,
    *,
    tol: float = 1e-9,
    max_iterations: int = 20,
    step: float = 1e-5,
    scale: np.ndarray | None = None,
) -> FixedPointResult:
    """Solve P(x) = x by damped Newton with a central-difference Jacobian.

    Args:
        return_map: the map P on the section.
        x0: (n,) the start, e.g. the nominal post-touchdown state.
        tol: converged when |P(x) - x| <= tol (Euclidean norm, section units).
        max_iterations: Newton steps at most.
        step: relative difference step of the Jacobian (see `central_difference_jacobian`).
        scale: (n,) per-coordinate scale of the difference step (None: all ones).

    Returns:
        The result; ``converged`` False with a ``reason`` when no fixed point was found or the
        map failed.

    Raises:
        StabilityError: bad start, tolerance, iteration count, step or scale (before P is
            called).
    """
    x = as_state("x0", x0)
    tol = check_positive("tol", tol)
    check_count("max_iterations", max_iterations)
    check_positive("difference step", step)
    check_scale(scale, x.size)
    try:
        residual_vector = apply_map(return_map, x) - x
    except ReturnMapFailedError as failure:
        start = NewtonIterate(x, float("inf"), 0.0)
        reason = f"the map failed at the start: {failure.reason}"
        return FixedPointResult(False, x, float("inf"), (start,), True, reason)
    history = [NewtonIterate(x, float(np.linalg.norm(residual_vector)), 0.0)]
    for iteration in range(max_iterations + 1):
        x, residual = history[-1].x, history[-1].residual
        if residual <= tol:
            return FixedPointResult(True, x, residual, tuple(history), False, "")
        if iteration == max_iterations:
            break
        try:
            jacobian = central_difference_jacobian(return_map, x, step, scale) - np.eye(x.size)
        except ReturnMapFailedError as failure:
            reason = f"the map failed while differencing at iteration {iteration}: {failure}"
            return FixedPointResult(False, x, residual, tuple(history), True, reason)
        newton_step = np.linalg.lstsq(jacobian, -residual_vector, rcond=None)[0]
        accepted = _damped_step(return_map, x, residual, newton_step)
        if accepted is None:
            reason = (
                f"no damped Newton step lowers the residual {residual:.3g} at iteration "
                f"{iteration} (no fixed point near, or P is too noisy for tol {tol:.3g})"
            )
            return FixedPointResult(False, x, residual, tuple(history), False, reason)
        iterate, residual_vector = accepted
        history.append(iterate)
    reason = f"no fixed point within {max_iterations} iterations (residual {residual:.3g})"
    return FixedPointResult(False, x, residual, tuple(history), False, reason)


def _damped_step(
    return_map: ReturnMap, x: np.ndarray, residual: float, newton_step: np.ndarray
) -> tuple[NewtonIterate, np.ndarray] | None:
    """The first of the steps 1, 1/2, 1/4, ... of ``newton_step`` that lowers the residual.

    Returns:
        The new iterate and its residual vector P(x) - x, or None if no damping down to
        `MIN_DAMPING` gives the Armijo decrease.
    """
    damping = 1.0
    while damping >= MIN_DAMPING:
        trial = x + damping * newton_step
        try:
            trial_vector = apply_map(return_map, trial) - trial
        except ReturnMapFailedError:  # the system fell there: a shorter step stays nearer x
            damping /= 2.0
            continue
        trial_residual = float(np.linalg.norm(trial_vector))
        if trial_residual <= (1.0 - ARMIJO * damping) * residual:
            return NewtonIterate(trial, trial_residual, damping), trial_vector
        damping /= 2.0
    return None
