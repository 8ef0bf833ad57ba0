"""Central differences of a return map: its Jacobian DP, or DP times a set of directions.

The difference along direction d with step delta is (P(x + delta d) - P(x - delta d)) / (2 delta),
whose error is O(delta^2) from the map's curvature plus O(noise / delta) from the map's own
round-off or integration error; two step sizes that agree show which of the two dominates.
"""

from __future__ import annotations

import numpy as np

from biped9.stability.errors import StabilityError, check_positive
from biped9.stability.return_map import ReturnMap, apply_map


def check_scale(scale: np.ndarray | None, n: int) -> np.ndarray:
    """The per-coordinate scale of the difference step, checked (None: all ones).

    Args:
        scale: (n,) positive factors, e.g. 1 on angles [rad] and 10 on rates [rad/s], so that a
            step perturbs each coordinate by a comparable fraction of its natural range.
        n: the section's dimension.

    Returns:
        (n,) the scale as a float array.

    Raises:
        StabilityError: unless ``scale`` has shape (n,) and is finite and positive.
    """
    if scale is None:
        return np.ones(n)
    array = np.array(scale, dtype=float)
    if array.shape != (n,) or not np.all(np.isfinite(array)) or not np.all(array > 0.0):
        raise StabilityError(f"scale must be ({n},) finite and > 0, got {array}")
    return array


def direction_steps(directions: np.ndarray, step: float, scale: np.ndarray) -> np.ndarray:
    """The difference step along each direction: ``step`` times the scaled length of it.

    Args:
        directions: (n, m) the directions, one per column.
        step: the relative step (> 0).
        scale: (n,) per-coordinate scale.

    Returns:
        (m,) steps; along the coordinate axis i it is ``step * scale[i]``.

    Raises:
        StabilityError: unless ``step`` is finite and > 0.
    """
    step = check_positive("difference step", step)
    return np.asarray(step * np.linalg.norm(scale[:, None] * directions, axis=0))


def central_differences(
    return_map: ReturnMap, x: np.ndarray, directions: np.ndarray, steps: np.ndarray
) -> np.ndarray:
    """DP(x) times each direction, by central differences (2 m evaluations of P).

    Args:
        return_map: the map P.
        x: (n,) state on the section.
        directions: (n, m) directions, one per column.
        steps: (m,) the difference step along each direction.

    Returns:
        (n, m) the estimate of DP(x) @ directions.

    Raises:
        ReturnMapFailedError: P failed at one of the perturbed states.
    """
    columns = []
    for d, delta in zip(directions.T, steps, strict=True):
        forward = apply_map(return_map, x + delta * d)
        backward = apply_map(return_map, x - delta * d)
        columns.append((forward - backward) / (2.0 * delta))
    return np.stack(columns, axis=1)


def central_difference_jacobian(
    return_map: ReturnMap, x: np.ndarray, step: float, scale: np.ndarray | None = None
) -> np.ndarray:
    """DP(x) by central differences along the coordinate axes (2 n evaluations of P).

    Args:
        return_map: the map P.
        x: (n,) state on the section.
        step: relative difference step; coordinate i moves by ``step * scale[i]``.
        scale: (n,) per-coordinate scale (None: all ones).

    Returns:
        (n, n) the estimate of DP(x).

    Raises:
        ReturnMapFailedError: P failed at one of the perturbed states.
        StabilityError: a bad step or scale.
    """
    axes = np.eye(x.size)
    steps = direction_steps(axes, step, check_scale(scale, x.size))
    return central_differences(return_map, x, axes, steps)
