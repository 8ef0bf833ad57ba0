"""What a stability analysis reports: the fixed point, its multipliers, the convergence to it."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True, eq=False)
class StabilityResult:
    """The fixed point of a return map and its stability (issue 13's ``--json`` fields and more).

    Attributes:
        fixed_point_found: whether Newton converged to |P(x) - x| <= tol.
        fixed_point: (n,) the fixed point x* (the best iterate if not found).
        fixed_point_residual: |P(x*) - x*| [section units] (inf if P failed at the start).
        newton_iterations: Newton steps taken.
        multipliers: (m,) complex eigenvalues of DP(x*), largest modulus first (empty if not
            computed).
        multiplier_steps: the relative difference steps of DP, the reported one first.
        multiplier_agreement: largest difference of matched multipliers between the steps
            (nan if not computed).
        max_abs_multiplier: the largest |lambda| (nan if not computed).
        stable: whether a fixed point was found and all |lambda| < 1.
        steps_to_converge: steps from the start x0 until |P^k(x0) - x*| < converge_tol (None:
            not within the allowed steps, no fixed point, or an unstable one).
        map_evaluations: evaluations of P the analysis took (for a robot: steps walked).
        reason: what kept the analysis from a full answer ("" when there was none).
    """

    fixed_point_found: bool
    fixed_point: np.ndarray
    fixed_point_residual: float
    newton_iterations: int
    multipliers: np.ndarray
    multiplier_steps: tuple[float, ...]
    multiplier_agreement: float
    max_abs_multiplier: float
    stable: bool
    steps_to_converge: int | None
    map_evaluations: int
    reason: str

    @classmethod
    def without_multipliers(
        cls,
        multiplier_steps: tuple[float, ...],
        reason: str,
        *,
        found: bool = False,
        fixed_point: np.ndarray | None = None,
        residual: float = float("inf"),
        newton_iterations: int = 0,
        map_evaluations: int = 0,
    ) -> StabilityResult:
        """A result with no multipliers computed: a failed search, or one not yet differenced."""
        return cls(
            fixed_point_found=found,
            fixed_point=fixed_point if fixed_point is not None else np.zeros(0),
            fixed_point_residual=residual,
            newton_iterations=newton_iterations,
            multipliers=np.zeros(0, dtype=complex),
            multiplier_steps=multiplier_steps,
            multiplier_agreement=float("nan"),
            max_abs_multiplier=float("nan"),
            stable=False,
            steps_to_converge=None,
            map_evaluations=map_evaluations,
            reason=reason,
        )

    def to_dict(self) -> dict[str, Any]:
        """The result as plain numbers, ready for `json.dumps` (nan and inf become None).

        Returns:
            A dict with the fields above; ``multipliers`` is a list of ``[re, im]``.
        """
        return {
            "fixed_point_found": self.fixed_point_found,
            "fixed_point": self.fixed_point.tolist(),
            "fixed_point_residual": _finite_or_none(self.fixed_point_residual),
            "newton_iterations": self.newton_iterations,
            "multipliers": [[float(z.real), float(z.imag)] for z in self.multipliers],
            "multiplier_steps": list(self.multiplier_steps),
            "multiplier_agreement": _finite_or_none(self.multiplier_agreement),
            "max_abs_multiplier": _finite_or_none(self.max_abs_multiplier),
            "stable": self.stable,
            "steps_to_converge": self.steps_to_converge,
            "map_evaluations": self.map_evaluations,
            "reason": self.reason,
        }


def _finite_or_none(value: float) -> float | None:
    """JSON has no nan or inf: they mean "not computed" or "failed" here, so they become None."""
    return float(value) if math.isfinite(value) else None
