"""The controller contract, its settings, and the registry that builds a controller by name."""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, fields, replace
from typing import Any, Generic, TypeVar

import numpy as np

from biped9.control.reference import Reference
from biped9.errors import ParameterError, ShapeError, UnknownNameError, check_shape
from biped9.model import PAPER_ERRORS, ParameterErrors, RigidBodyDynamics

#: A scalar gain, or one value per joint.
Gain = float | tuple[float, ...]

T = TypeVar("T")


class Controller(ABC):
    """Maps (time, state, reference) to joint torques; all of biped9's controllers are one.

    The nominal model is passed in on every call because the biped's model changes with the
    support and the phase; a controller caches what it derives from a model per model object.
    """

    @abstractmethod
    def torque(
        self, t: float, model: RigidBodyDynamics, q: np.ndarray, v: np.ndarray, ref: Reference
    ) -> np.ndarray:
        """Joint torques tau for the current state.

        Args:
            t: time [s].
            model: the controller's nominal model of the current phase (D^, C^, G^).
            q: (nq,) measured joint angles [rad].
            v: (nv,) measured joint velocities [rad/s].
            ref: the desired motion at t, for the model's nv joints.

        Returns:
            (nv,) joint torques [N m].

        Raises:
            ShapeError: "expected q of shape (8,), got (7,)" for a state or reference that does
                not fit the model.
        """

    def reset(self) -> None:  # noqa: B027 -- optional hook, a no-op for stateless controllers
        """Forget what earlier calls left behind (last state, gains fixed at a first call)."""


def check_state(
    model: RigidBodyDynamics, q: np.ndarray, v: np.ndarray, ref: Reference
) -> tuple[np.ndarray, np.ndarray]:
    """Check a controller's inputs against ``model``; return q and v as float arrays.

    Raises:
        ShapeError: naming the array and giving the expected and actual shapes.
    """
    q = np.asarray(q, dtype=float)
    v = np.asarray(v, dtype=float)
    nv = model.nv
    check_shape("q", q, (model.nq,))
    check_shape("v", v, (nv,))
    if ref.q.shape != (nv,):
        raise ShapeError(f"expected reference of shape ({nv},), got {ref.q.shape}")
    return q, v


def check_gain(name: str, value: object, *, strictly_positive: bool = True) -> Gain:
    """Validate a gain (a scalar or one value per joint) and return it hashable.

    Args:
        name: the gain's name for the message ("lambda_", "phi", "eta").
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


#: The boundary-layer choice Kbar_i / Phi_i = lambda_i m_i (see `SlidingModeController`).
BALANCED = "balanced"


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


class PerModel(Generic[T]):
    """What a controller derives from each nominal model, built on the model's first use.

    Keyed by the identity of the model's ``pin.Model`` (the cache holds a reference to it, so the
    identity is never reused); a model must not be modified after it is first used.
    """

    def __init__(self) -> None:
        self._entries: dict[int, tuple[object, T]] = {}

    def get(self, model: RigidBodyDynamics, build: Callable[[RigidBodyDynamics], T]) -> T:
        """The value for ``model``; ``build(model)`` makes it on the first call for the model."""
        entry = self._entries.get(id(model.model))
        if entry is not None and entry[0] is model.model:
            return entry[1]
        value = build(model)
        self._entries[id(model.model)] = (model.model, value)
        return value

    def clear(self) -> None:
        """Forget every model."""
        self._entries.clear()


@dataclass(frozen=True)
class ControllerSettings:
    """Everything that configures one of the registered controllers (the CLI fills it).

    Attributes:
        lambda_: control bandwidth lambda [rad/s] (eq. 10), a scalar or one per joint; the paper
            keeps it <= 100 rad/s for 2 ms sampling. Kp = lambda^2, Kd = 2 lambda for the
            computed-torque and PD baselines.
        phi: boundary-layer thickness Phi [rad/s] (eq. 21), scalar or one per joint, or
            "balanced" (default): Kbar_i / Phi_i = lambda_i m_i at every tick (the paper's rule
            of Section 4, normalized by each joint's effective inertia m_i).
        eta: sliding margin eta [N m] (eq. 18), scalar or one per joint; 0 allowed.
        bounds: the relative parameter bounds the sliding-mode gain K is computed from
            (default: the paper's box, `biped9.model.PAPER_ERRORS`).

    Raises:
        ParameterError: for a negative, zero (lambda_, phi) or non-finite gain.
    """

    lambda_: Gain = 100.0
    phi: Gain | str = BALANCED
    eta: Gain = 0.1
    bounds: ParameterErrors = PAPER_ERRORS

    def __post_init__(self) -> None:
        object.__setattr__(self, "lambda_", check_gain("lambda_", self.lambda_))
        object.__setattr__(self, "phi", check_phi(self.phi))
        object.__setattr__(self, "eta", check_gain("eta", self.eta, strictly_positive=False))
        if not isinstance(self.bounds, ParameterErrors):
            raise ParameterError(f"bounds must be ParameterErrors, got {self.bounds!r}")


def _smc(settings: ControllerSettings) -> Controller:
    from biped9.control.sliding_mode import SlidingModeController

    return SlidingModeController(
        settings.lambda_, settings.phi, settings.eta, settings.bounds, switching="sat"
    )


def _smc_sign(settings: ControllerSettings) -> Controller:
    from biped9.control.sliding_mode import SlidingModeController

    return SlidingModeController(
        settings.lambda_, settings.phi, settings.eta, settings.bounds, switching="sign"
    )


def _computed_torque(settings: ControllerSettings) -> Controller:
    from biped9.control.computed_torque import ComputedTorqueController

    return ComputedTorqueController(settings.lambda_)


def _pd(settings: ControllerSettings) -> Controller:
    from biped9.control.pd import PDController

    return PDController(settings.lambda_)


_REGISTRY: dict[str, Callable[[ControllerSettings], Controller]] = {
    "smc": _smc,
    "smc-sign": _smc_sign,
    "computed-torque": _computed_torque,
    "pd": _pd,
}
#: The names `make_controller` knows.
CONTROLLER_NAMES: tuple[str, ...] = tuple(_REGISTRY)


def make_controller(
    name: str, settings: ControllerSettings | None = None, **overrides: Any
) -> Controller:
    """A new controller by name, from settings (defaults: `ControllerSettings()`).

    Args:
        name: "smc" (eq. 21, boundary layer), "smc-sign" (eq. 16), "computed-torque" or "pd".
        settings: the settings; each controller uses the fields it needs.
        **overrides: fields of `ControllerSettings` to replace (``lambda_=50.0``).

    Returns:
        a fresh controller (no state carried over from another run).

    Raises:
        UnknownNameError: for an unknown controller name or setting, listing the valid ones.
        ParameterError: for an invalid setting.

    Example:
        >>> make_controller("smc", lambda_=50.0, phi=0.05)  # doctest: +ELLIPSIS
        SlidingModeController(...)
    """
    if name not in _REGISTRY:
        raise UnknownNameError("controller", name, CONTROLLER_NAMES)
    settings = settings if settings is not None else ControllerSettings()
    valid = tuple(f.name for f in fields(ControllerSettings))
    for key in overrides:
        if key not in valid:
            raise UnknownNameError("controller setting", key, valid)
    if overrides:
        settings = replace(settings, **overrides)
    return _REGISTRY[name](settings)
