"""A basin estimate: how far from the fixed point, along sampled directions, P still converges.

Along each unit direction d, bisection on the radius r finds where the start x* + r d stops
converging to x* (`steps_to_converge`). The estimate brackets the basin's boundary along d, and
is exact to the bisection's tolerance when the basin contains the whole segment from x* to its
boundary along d (a star-shaped basin, as that of a limit cycle usually is near x*). The radii
are in the section's units: perturb only the rates and they are in rad/s.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from biped9.errors import check_shape
from biped9.stability.convergence import steps_to_converge
from biped9.stability.errors import StabilityError, check_count, check_positive
from biped9.stability.return_map import ReturnMap, as_state


@dataclass(frozen=True, eq=False)
class BasinEstimate:
    """The basin's radius along each sampled direction.

    Attributes:
        directions: (k, n) unit directions of the perturbation.
        radii: (k,) the largest radius found to converge along each direction [section units].
        upper: (k,) the smallest radius found not to converge (inf where even ``max_radius``
            converged): the boundary lies in [radii, upper).
        max_radius: the largest radius tried [section units].
    """

    directions: np.ndarray
    radii: np.ndarray
    upper: np.ndarray
    max_radius: float

    @property
    def minimum(self) -> float:
        """The smallest radius over the directions: the basin estimate [section units]."""
        return float(np.min(self.radii))

    @property
    def capped(self) -> np.ndarray:
        """(k,) whether the direction converged even at ``max_radius`` (radius is a bound)."""
        return np.asarray(np.isinf(self.upper))

    def to_dict(self) -> dict[str, Any]:
        """The estimate as plain numbers (JSON-ready; an infinite bound is None)."""
        return {
            "basin_minimum": self.minimum,
            "basin_radii": self.radii.tolist(),
            "basin_upper": [None if np.isinf(u) else float(u) for u in self.upper],
            "basin_directions": self.directions.tolist(),
            "basin_max_radius": self.max_radius,
        }


def sample_directions(
    count: int, dimension: int, seed: int, coordinates: Sequence[int] | None = None
) -> np.ndarray:
    """Unit directions drawn uniformly on the sphere of the chosen coordinates, seeded.

    Args:
        count: how many directions.
        dimension: n, the section's dimension.
        seed: seed of `numpy.random.default_rng` (the same seed gives the same directions).
        coordinates: the indices the directions may move (None: all), e.g. the rates only.

    Returns:
        (count, dimension) unit rows, zero outside ``coordinates``.

    Raises:
        StabilityError: a bad count or dimension, or an index outside 0..dimension-1.
    """
    check_count("count", count)
    check_count("dimension", dimension)
    chosen = list(range(dimension)) if coordinates is None else list(coordinates)
    if not chosen or any(not 0 <= i < dimension for i in chosen) or len(set(chosen)) < len(chosen):
        raise StabilityError(
            f"coordinates must be distinct indices in 0..{dimension - 1}, got {coordinates}"
        )
    gaussian = np.random.default_rng(seed).standard_normal((count, len(chosen)))
    directions = np.zeros((count, dimension))
    directions[:, chosen] = gaussian / np.linalg.norm(gaussian, axis=1, keepdims=True)
    return directions


def estimate_basin(
    return_map: ReturnMap,
    x_star: np.ndarray,
    directions: np.ndarray,
    *,
    max_radius: float,
    radius_tol: float,
    converge_tol: float = 1e-6,
    max_steps: int = 50,
) -> BasinEstimate:
    """Bisect, along each direction, for the largest perturbation of x* that still converges.

    Args:
        return_map: the map P on the section.
        x_star: (n,) the fixed point (a stable one; an unstable one gives radii near 0).
        directions: (k, n) directions (normalised here), e.g. from `sample_directions`.
        max_radius: the largest perturbation tried [section units].
        radius_tol: bisection stops when the bracket is this narrow [section units].
        converge_tol: a start converges when some |P^j(x) - x*| < converge_tol.
        max_steps: steps allowed to converge (P's evaluations per trial at most).

    Returns:
        The estimate; a trial where P fails (the system fell) counts as not converging. Costs
        about log2(max_radius / radius_tol) trials per direction.

    Raises:
        StabilityError: bad radii, tolerances or directions (a zero or non-finite row).
        ShapeError: directions not of shape (k, n).
    """
    x = as_state("x_star", x_star)
    max_radius = check_positive("max_radius", max_radius)
    radius_tol = check_positive("radius_tol", radius_tol)
    rows = np.array(directions, dtype=float)
    check_shape("directions", rows, (rows.shape[0] if rows.ndim == 2 else -1, x.size))
    lengths = np.linalg.norm(rows, axis=1)
    if rows.shape[0] == 0 or not np.all(np.isfinite(lengths) & (lengths > 0.0)):
        raise StabilityError("directions must be one or more finite, non-zero rows")
    rows = rows / lengths[:, None]

    def converges(start: np.ndarray) -> bool:
        result = steps_to_converge(return_map, start, x, tol=converge_tol, max_steps=max_steps)
        return result.converged

    radii, upper = [], []
    for d in rows:
        if converges(x + max_radius * d):
            radii.append(max_radius)
            upper.append(float("inf"))
            continue
        low, high = 0.0, max_radius
        while high - low > radius_tol:
            middle = 0.5 * (low + high)
            low, high = (middle, high) if converges(x + middle * d) else (low, middle)
        radii.append(low)
        upper.append(high)
    return BasinEstimate(rows, np.array(radii), np.array(upper), max_radius)
