"""Is a gait a stable limit cycle? The step-to-step (Poincare) map and its fixed point.

A return map P (`biped9.stability.return_map`) takes a state on the Poincare section (for a
walker: just after a touchdown) to the next one, and raises `ReturnMapFailedError` where the
system falls. `analyze_stability` finds its fixed point by damped Newton, the multipliers
(eigenvalues of DP, by central differences at two or more steps, with their agreement) and the
steps from the start to the fixed point; `estimate_basin` bisects for how far from the fixed
point the map still converges. The rimless wheel is a worked example with a closed-form answer;
`variational_step` differentiates a hybrid step exactly (variational equations, saltation).

Example:
    >>> import numpy as np
    >>> from biped9.stability import RimlessWheel, analyze_stability
    >>> wheel = RimlessWheel()
    >>> result = analyze_stability(wheel.rate_map(), np.array([1.5]))
    >>> result.stable, round(result.max_abs_multiplier, 6)  # cos^2(2 alpha) = 0.5
    (True, 0.5)
"""

from biped9.stability.analysis import analyze_stability
from biped9.stability.basin import BasinEstimate, estimate_basin, sample_directions
from biped9.stability.convergence import Convergence, steps_to_converge
from biped9.stability.errors import ReturnMapFailedError, StabilityError
from biped9.stability.fixed_point import FixedPointResult, NewtonIterate, find_fixed_point
from biped9.stability.hybrid_system import GuardHit, HybridSystem, flow_to_guard, step_map
from biped9.stability.jacobian import central_difference_jacobian
from biped9.stability.linear_map import LINEAR_CASES, LinearMap
from biped9.stability.multipliers import Multipliers, compute_multipliers
from biped9.stability.result import StabilityResult
from biped9.stability.return_map import ReturnMap, apply_map
from biped9.stability.rimless_wheel import RimlessWheel
from biped9.stability.settings import StabilitySettings
from biped9.stability.variational import VariationalStep, variational_step

__all__ = [
    "LINEAR_CASES",
    "BasinEstimate",
    "Convergence",
    "FixedPointResult",
    "GuardHit",
    "HybridSystem",
    "LinearMap",
    "Multipliers",
    "NewtonIterate",
    "ReturnMap",
    "ReturnMapFailedError",
    "RimlessWheel",
    "StabilityError",
    "StabilityResult",
    "StabilitySettings",
    "VariationalStep",
    "analyze_stability",
    "apply_map",
    "central_difference_jacobian",
    "compute_multipliers",
    "estimate_basin",
    "find_fixed_point",
    "flow_to_guard",
    "sample_directions",
    "step_map",
    "steps_to_converge",
    "variational_step",
]
