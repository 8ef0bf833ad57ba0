"""Controllers on one interface: sliding mode (paper Section 4), computed torque, PD."""

from biped9.control.base import (
    CONTROLLER_NAMES,
    Controller,
    ControllerSettings,
    Gain,
    PerModel,
    check_gain,
    make_controller,
)
from biped9.control.bounds import ModelErrorBound, UnsupportedModelError
from biped9.control.computed_torque import ComputedTorqueController
from biped9.control.pd import PDController
from biped9.control.reference import Reference
from biped9.control.sliding_mode import (
    SWITCHINGS,
    SlidingModeController,
    SlidingModeState,
    model_error,
    premise_violations,
)

__all__ = [
    "CONTROLLER_NAMES",
    "SWITCHINGS",
    "ComputedTorqueController",
    "Controller",
    "ControllerSettings",
    "Gain",
    "ModelErrorBound",
    "PDController",
    "PerModel",
    "Reference",
    "SlidingModeController",
    "SlidingModeState",
    "UnsupportedModelError",
    "check_gain",
    "make_controller",
    "model_error",
    "premise_violations",
]
