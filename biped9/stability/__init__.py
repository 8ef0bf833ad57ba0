"""Is a gait a stable limit cycle? The step-to-step (Poincare) map and its fixed point.

A return map P (`biped9.stability.return_map`) takes a state on the Poincare section (for a
walker: just after a touchdown) to the next one, and raises `ReturnMapFailedError` where the
system falls.
"""

from biped9.stability.analysis import analyze_stability
from biped9.stability.basin import BasinEstimate, estimate_basin, sample_directions
from biped9.stability.convergence import Convergence, steps_to_converge
from biped9.stability.errors import ReturnMapFailedError, StabilityError
from biped9.stability.fixed_point import FixedPointResult, NewtonIterate, find_fixed_point
from biped9.stability.hybrid_system import GuardHit, HybridSystem, flow_to_guard, step_map
from biped9.stability.jacobian import central_difference_jacobian
from biped9.stability.multipliers import Multipliers, compute_multipliers
from biped9.stability.result import StabilityResult
from biped9.stability.return_map import ReturnMap, apply_map
from biped9.stability.rimless_wheel import RimlessWheel
from biped9.stability.settings import StabilitySettings

__all__ = [
    "BasinEstimate",
    "Convergence",
    "FixedPointResult",
    "GuardHit",
    "HybridSystem",
    "Multipliers",
    "NewtonIterate",
    "ReturnMap",
    "ReturnMapFailedError",
    "RimlessWheel",
    "StabilityError",
    "StabilityResult",
    "StabilitySettings",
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
]
