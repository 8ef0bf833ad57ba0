"""The biped's basin: how large a change of the joint rates just after touchdown the gait absorbs.

A perturbation changes only the velocities of the section's state: the positions stay those of
the fixed point. It stays on the section, so every resting point's rows keep zero velocity, and
the perturbed state is one that the plastic impact could have left (eqs. 3-6). The support toe
rests on M and B, so the air model's root (at that toe's M) keeps zero rates, and the change is
in the joint rates only. Its size is their Euclidean norm, in rad/s. `estimate_basin` bisects
along seeded random directions of that subspace for the largest size from which the walk still
returns to the fixed point.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from biped9.stability.basin import BasinEstimate, estimate_basin
from biped9.stability.biped_map import BipedReturnMap
from biped9.stability.biped_section import BipedSection
from biped9.stability.errors import StabilityError, check_count, check_positive

#: Where the air model's rates start in the section's state z = (q_air[1:], v_air): after the
#: 10 positions (x of the root is left out).
RATES = slice(10, 21)


@dataclass(frozen=True)
class BasinSettings:
    """How `biped_basin` samples and bisects.

    Attributes:
        directions: random directions of the joint rates, seeded.
        seed: their seed.
        max_radius: the largest change tried [rad/s].
        radius_tol: the bisection stops when the bracket is this narrow [rad/s].
        converge_tol: a start converges when a step lands within this of the fixed point
            (the section's units).
        max_steps: steps a start may take to converge.

    Raises:
        StabilityError: a count < 1, a non-positive radius or tolerance, radius_tol >= max_radius.
    """

    directions: int = 8
    seed: int = 0
    max_radius: float = 1.0
    radius_tol: float = 0.02
    converge_tol: float = 1e-6
    max_steps: int = 15

    def __post_init__(self) -> None:
        for name in ("directions", "max_steps"):
            object.__setattr__(self, name, check_count(name, getattr(self, name)))
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise StabilityError(f"seed must be an integer >= 0, got {self.seed!r}")
        for name in ("max_radius", "radius_tol", "converge_tol"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        if self.radius_tol >= self.max_radius:
            raise StabilityError(
                f"radius_tol ({self.radius_tol}) must be below max_radius ({self.max_radius})"
            )


def rate_directions(section: BipedSection, count: int, seed: int) -> np.ndarray:
    """(count, m) unit directions of the chart that change only the section's rates.

    The chart's tangent vectors B c whose positions are zero: c in the null space of the
    positions' rows of B. Since B is orthonormal, a chart step of length r is a change of the
    rates of norm r.
    """
    positions = section.basis[: RATES.start]
    rates_only = scipy.linalg.null_space(positions)  # (m, k)
    if rates_only.shape[1] == 0:
        raise StabilityError("the section has no direction that changes the rates only")
    weights = np.random.default_rng(seed).standard_normal((count, rates_only.shape[1]))
    directions = weights @ rates_only.T
    return np.asarray(directions / np.linalg.norm(directions, axis=1, keepdims=True))


def biped_basin(
    return_map: BipedReturnMap, fixed_point: np.ndarray, settings: BasinSettings | None = None
) -> BasinEstimate:
    """The basin of the gait's fixed point along random changes of the joint rates [rad/s].

    Args:
        return_map: the step-to-step map (`biped_return_map`).
        fixed_point: (m,) its fixed point in chart coordinates (a stable one).
        settings: directions, radii and tolerances (None: `BasinSettings()`).

    Returns:
        The `BasinEstimate`, in rad/s; ``minimum`` is the basin estimate. A start from which the
        robot falls counts as not converging. Costs about log2(max_radius / radius_tol) starts
        per direction, each up to ``max_steps`` steps.
    """
    settings = BasinSettings() if settings is None else settings
    directions = rate_directions(return_map.section, settings.directions, settings.seed)
    return estimate_basin(
        return_map,
        fixed_point,
        directions,
        max_radius=settings.max_radius,
        radius_tol=settings.radius_tol,
        converge_tol=settings.converge_tol,
        max_steps=settings.max_steps,
    )
