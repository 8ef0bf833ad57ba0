"""The numerical settings of a stability analysis, as a value (the CLI and sweeps build one)."""

from __future__ import annotations

from dataclasses import dataclass

from biped9.stability.errors import StabilityError, check_count, check_positive


@dataclass(frozen=True)
class StabilitySettings:
    """Tolerances, iteration limits and difference steps of `analyze_stability`.

    The norms are Euclidean in the section's units (for the biped: rad and rad/s together); the
    difference steps are relative, multiplied per coordinate by the analysis' ``scale``.

    Attributes:
        tol: Newton stops when |P(x) - x| <= tol (issue 13 asks for 1e-8).
        max_iterations: Newton steps at most.
        newton_step: difference step of Newton's Jacobian.
        multiplier_steps: difference steps of DP at the fixed point (two or more, distinct;
            the first is reported, the others measure the agreement).
        converge_tol: ``steps_to_converge`` counts steps until |P^k(x0) - x*| < converge_tol.
        max_steps: steps allowed to converge.

    Raises:
        StabilityError: a non-positive tolerance or step, a count < 1, fewer than two distinct
            multiplier steps.
    """

    tol: float = 1e-9
    max_iterations: int = 20
    newton_step: float = 1e-5
    multiplier_steps: tuple[float, ...] = (1e-5, 1e-4)
    converge_tol: float = 1e-6
    max_steps: int = 50

    def __post_init__(self) -> None:
        for name in ("tol", "newton_step", "converge_tol"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        for name in ("max_iterations", "max_steps"):
            object.__setattr__(self, name, check_count(name, getattr(self, name)))
        steps = tuple(check_positive("multiplier step", h) for h in self.multiplier_steps)
        if len(steps) < 2 or len(set(steps)) != len(steps):
            raise StabilityError(f"need two or more distinct multiplier steps, got {steps}")
        object.__setattr__(self, "multiplier_steps", steps)
