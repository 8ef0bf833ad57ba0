"""Controllers on one interface: sliding mode (paper Section 4), computed torque, PD."""

from biped9.control.base import NO_DIAGNOSTICS, Controller, ControllerDiagnostics
from biped9.control.bounds import ModelErrorBound, UnsupportedModelError
from biped9.control.computed_torque import ComputedTorqueController
from biped9.control.gains import BALANCED, Gain, check_gain
from biped9.control.pd import PDController
from biped9.control.per_model import PerModel
from biped9.control.reference import Reference
from biped9.control.registry import CONTROLLER_NAMES, make_controller
from biped9.control.settings import ControllerSettings
from biped9.control.sliding_mode import (
    SWITCHINGS,
    SlidingModeController,
    SlidingModeState,
    model_error,
    premise_violations,
)

__all__ = [
    "BALANCED",
    "CONTROLLER_NAMES",
    "NO_DIAGNOSTICS",
    "SWITCHINGS",
    "ComputedTorqueController",
    "Controller",
    "ControllerDiagnostics",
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
