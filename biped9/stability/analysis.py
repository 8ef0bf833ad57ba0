"""The whole analysis of a return map: fixed point, multipliers, convergence from the start."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np

from biped9.stability.convergence import steps_to_converge
from biped9.stability.errors import ReturnMapFailedError
from biped9.stability.fixed_point import find_fixed_point
from biped9.stability.jacobian import check_scale
from biped9.stability.multipliers import check_tangent_basis, compute_multipliers
from biped9.stability.result import StabilityResult
from biped9.stability.return_map import ReturnMap, as_state
from biped9.stability.settings import StabilitySettings


def analyze_stability(
    return_map: ReturnMap,
    x0: np.ndarray,
    settings: StabilitySettings | None = None,
    *,
    scale: np.ndarray | None = None,
    tangent_basis: np.ndarray | None = None,
    progress: Callable[[int], None] | None = None,
) -> StabilityResult:
    """Find the fixed point of P from ``x0``, its multipliers, and the steps from ``x0`` to it.

    A map that fails (the system fell) or has no fixed point near ``x0`` gives a result with
    ``stable`` False and the ``reason``, never an exception. The steps to converge are counted
    only for a stable fixed point (each is an evaluation of P: for a robot, a step walked).

    Args:
        return_map: the map P on the section (see `biped9.stability.return_map`).
        x0: (n,) the start of Newton and of the convergence count, e.g. the nominal
            post-touchdown state.
        settings: tolerances and steps (None: the defaults of `StabilitySettings`).
        scale: (n,) per-coordinate scale of the difference steps (None: all ones).
        tangent_basis: (n, m) orthonormal directions the section keeps (None: all).
        progress: called with the count after each evaluation of P (a progress bar); it does
            not change the analysis.

    Returns:
        The result.

    Raises:
        StabilityError: a bad start, scale or basis (before P is called).
    """
    settings = StabilitySettings() if settings is None else settings
    x0 = as_state("x0", x0)
    check_scale(scale, x0.size)
    check_tangent_basis(tangent_basis, x0.size)
    evaluations = 0

    def counted(x: np.ndarray) -> np.ndarray:
        nonlocal evaluations
        evaluations += 1
        value = return_map(x)
        if progress is not None:
            progress(evaluations)
        return value

    fixed = find_fixed_point(
        counted,
        x0,
        tol=settings.tol,
        max_iterations=settings.max_iterations,
        step=settings.newton_step,
        scale=scale,
    )
    partial = StabilityResult.without_multipliers(
        settings.multiplier_steps,
        fixed.reason,
        found=fixed.converged,
        fixed_point=fixed.x,
        residual=fixed.residual,
        newton_iterations=fixed.iterations,
        map_evaluations=evaluations,
    )
    if not fixed.converged:
        return partial
    try:
        multipliers = compute_multipliers(
            counted,
            fixed.x,
            steps=settings.multiplier_steps,
            scale=scale,
            tangent_basis=tangent_basis,
        )
    except ReturnMapFailedError as failure:
        reason = f"the map failed while differencing at the fixed point: {failure.reason}"
        return replace(partial, map_evaluations=evaluations, reason=reason)
    if not multipliers.stable:  # iterating would only walk away from x*: spare the steps
        convergence_steps, reason = None, "steps to converge not counted: x* is unstable"
    else:
        convergence = steps_to_converge(
            counted, x0, fixed.x, tol=settings.converge_tol, max_steps=settings.max_steps
        )
        convergence_steps = convergence.steps
        reason = "" if convergence.converged else f"from x0: {convergence.reason}"
    return replace(
        partial,
        multipliers=multipliers.values,
        multiplier_agreement=multipliers.agreement,
        max_abs_multiplier=multipliers.max_abs,
        stable=multipliers.stable,
        steps_to_converge=convergence_steps,
        map_evaluations=evaluations,
        reason=reason,
    )
