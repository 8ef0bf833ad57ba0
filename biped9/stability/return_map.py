"""The return-map contract: P maps a state on the section to the next state on the section.

A return map is any callable ``P(x) -> x_next`` on the section's coordinates (a 1-D float
array of n numbers in, the same shape out). For a walking robot, x is the state just after a
touchdown in support-relabelled coordinates and P walks one step. When the step cannot be
completed (the robot fell), P raises `ReturnMapFailedError`; a non-finite result is read as the
same failure. Any other exception is a bug in P and is not caught.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from biped9.errors import check_shape
from biped9.stability.errors import ReturnMapFailedError, StabilityError

#: P(x: (n,) state on the section) -> (n,) the next state on the section.
ReturnMap = Callable[[np.ndarray], np.ndarray]


def as_state(name: str, x: object) -> np.ndarray:
    """Copy ``x`` to a 1-D float array of finite numbers.

    Args:
        name: what the state is, for the message ("x0", "x_star").
        x: (n,) the state (anything array-like).

    Returns:
        (n,) a new float array.

    Raises:
        StabilityError: unless ``x`` is 1-D, non-empty and finite.
    """
    array = np.array(x, dtype=float)
    if array.ndim != 1 or array.size == 0:
        raise StabilityError(f"expected {name} of shape (n,) with n >= 1, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise StabilityError(f"{name} must be finite, got {array}")
    return array


def apply_map(return_map: ReturnMap, x: np.ndarray) -> np.ndarray:
    """Apply ``return_map`` to ``x`` and check what comes back.

    Args:
        return_map: the map P.
        x: (n,) state on the section.

    Returns:
        (n,) P(x), as a new float array.

    Raises:
        ReturnMapFailedError: P raised it, or returned a non-finite state.
        ShapeError: P returned a state of another shape (a bug in P).
    """
    x_next = np.array(return_map(x.copy()), dtype=float)
    check_shape("P(x)", x_next, x.shape)
    if not np.all(np.isfinite(x_next)):
        raise ReturnMapFailedError(f"the map returned a non-finite state {x_next}")
    return x_next
