"""Controller gains: a scalar or one value per joint, validated once and kept hashable."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from biped9.errors import ParameterError, ShapeError
from biped9.model import RigidBodyDynamics

#: A scalar gain, or one value per joint.
Gain = float | tuple[float, ...]

#: The boundary-layer choice Kbar_i / Phi_i = lambda_i m_i (see `SlidingModeController`).
BALANCED = "balanced"


def check_gain(name: str, value: object, *, strictly_positive: bool = True) -> Gain:
    """Validate a gain (a scalar or one value per joint) and return it hashable.

    Args:
        name: the gain's name for the message, as the paper writes it ("lambda", "phi", "eta").
        value: a number or a 1-D sequence of numbers.
        strictly_positive: whether 0 is refused too.

    Returns:
        a float, or a tuple of floats.

    Raises:
        ParameterError: for a value that is not finite, negative (or zero when strictly
            positive), or not a scalar or 1-D sequence.
    """
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number or a 1-D array, got {value!r}") from None
    if array.ndim > 1 or array.size == 0:
        raise ParameterError(f"{name} must be a number or a 1-D array, got shape {array.shape}")
    low_ok = array > 0 if strictly_positive else array >= 0
    if not (np.all(np.isfinite(array)) and np.all(low_ok)):
        need = "> 0" if strictly_positive else ">= 0"
        raise ParameterError(f"{name} must be finite and {need}, got {value!r}")
    if array.ndim == 0:
        return float(array)
    return tuple(float(x) for x in array)


def check_phi(value: object) -> Gain | str:
    """Validate a boundary-layer thickness: a gain (`check_gain`) or "balanced".

    Raises:
        ParameterError: for a non-positive or non-finite Phi, or another string.
    """
    if isinstance(value, str):
        if value != BALANCED:
            raise ParameterError(f"phi must be a number > 0 or {BALANCED!r}, got {value!r}")
        return value
    return check_gain("phi", value)


def gain_vector(name: str, gain: Gain, nv: int) -> np.ndarray:
    """A gain as a read-only (nv,) array.

    Raises:
        ShapeError: for a per-joint gain of another length.
    """
    if isinstance(gain, tuple):
        if len(gain) != nv:
            raise ShapeError(f"expected {name} of shape ({nv},), got ({len(gain)},)")
        array = np.array(gain)
    else:
        array = np.full(nv, float(gain))
    array.flags.writeable = False
    return array


def inverse_mass_matrix(model: RigidBodyDynamics, q: np.ndarray) -> np.ndarray:
    """D^-1(q): (nv, nv) by Pinocchio's computeMinverse; read its upper triangle and diagonal.

    Pinocchio documents only those as computed: read the lower triangle through the upper one.
    """
    return pin.computeMinverse(model.model, model.data, q)


def effective_inertia(model: RigidBodyDynamics, q: np.ndarray) -> np.ndarray:
    """(nv,) the inertia each joint drives with the others free, m_i = 1 / (D^-1)_ii [kg m^2].

    D_ii would overstate a distal joint's (the light foot's) by up to ~170x: gains set from it
    make the loop unstable at 2 ms. The diagonal of `inverse_mass_matrix`.
    """
    return 1.0 / inverse_mass_matrix(model, q).diagonal()
