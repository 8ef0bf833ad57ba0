"""Controllers by name: the registry the CLI, the walk and the sweeps build controllers from."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import fields, replace
from typing import Any

from biped9.control.base import Controller
from biped9.control.computed_torque import ComputedTorqueController
from biped9.control.pd import PDController
from biped9.control.settings import ControllerSettings
from biped9.control.sliding_mode import SlidingModeController
from biped9.errors import UnknownNameError

_REGISTRY: dict[str, Callable[[ControllerSettings], Controller]] = {
    "smc": lambda settings: SlidingModeController(settings, switching="sat"),
    "smc-sign": lambda settings: SlidingModeController(settings, switching="sign"),
    "computed-torque": ComputedTorqueController,
    "pd": PDController,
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
