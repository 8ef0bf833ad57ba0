"""The inputs of one closed-loop walk as plain data (a sweep maps the walk over a table of them)."""

from __future__ import annotations

import numbers
from dataclasses import dataclass, field

from biped9.control.registry import CONTROLLER_NAMES
from biped9.control.settings import ControllerSettings
from biped9.errors import ParameterError, UnknownNameError
from biped9.gait.pattern import GaitPattern
from biped9.hybrid.impact import IMPACT_MODES
from biped9.model.parameters import RobotParameters, nominal_parameters

CONTACT_MODES = ("report", "strict")
KICK_TRIGGERS = ("reference", "swing-ahead")


@dataclass(frozen=True)
class WalkConfig:
    """Everything a walk depends on; the walk is a pure function of it.

    Attributes:
        steps: number of steps to walk.
        controller: "smc", "smc-sign", "computed-torque" or "pd".
        settings: the controller's settings (lambda, Phi, eta, the assumed bounds).
        true_params: the plant's parameters (None: the nominal robot).
        nominal_params: the controller's parameters (None: Table I).
        pattern: the walking pattern of the references.
        dt_control: control period, zero-order hold [s] (paper: 2 ms).
        substeps: RK4 plant steps per control period.
        impact: how points that land at the same instant are stopped: "flat" (together) or
            "paper" (one after the other: toe B, heel A, then M; eqs. 4, 6). Points that land
            at different instants are stopped one by one, in the order they land.
        contact: "report" (record a contact the ground cannot hold and go on) or "strict"
            (stop).
        friction: friction coefficient mu of the ground.
        kick_trigger: "reference" (the heel rises at the reference's kick time) or
            "swing-ahead" (when the swing ankle passes in front of the support ankle).
        record: keep the trajectory (otherwise only the metrics).
    """

    steps: int = 5
    controller: str = "smc"
    settings: ControllerSettings = field(default_factory=ControllerSettings)
    true_params: RobotParameters | None = None
    nominal_params: RobotParameters | None = None
    pattern: GaitPattern = field(default_factory=GaitPattern)
    dt_control: float = 0.002
    substeps: int = 2
    impact: str = "flat"
    contact: str = "report"
    friction: float = 0.8
    kick_trigger: str = "reference"
    record: bool = True

    @property
    def controller_params(self) -> RobotParameters:
        """The controller's robot: ``nominal_params``, or Table I."""
        return self.nominal_params if self.nominal_params is not None else nominal_parameters()

    @property
    def plant_params(self) -> RobotParameters:
        """The plant's robot: ``true_params``, or the controller's."""
        return self.true_params if self.true_params is not None else self.controller_params

    def __post_init__(self) -> None:
        for name in ("steps", "substeps"):
            value = getattr(self, name)
            # numpy integers too (a sweep's table gives them); bool is not a count
            if not isinstance(value, numbers.Integral) or isinstance(value, bool) or value < 1:
                raise ParameterError(f"{name} must be a positive integer, got {value!r}")
            object.__setattr__(self, name, int(value))
        if self.controller not in CONTROLLER_NAMES:
            raise UnknownNameError("controller", self.controller, CONTROLLER_NAMES)
        if not self.dt_control > 0.0 or self.dt_control > 0.05:
            raise ParameterError(
                f"the control period must be in (0, 0.05] s, got {self.dt_control!r}"
            )
        for name, value, valid in (
            ("impact mode", self.impact, IMPACT_MODES),
            ("contact mode", self.contact, CONTACT_MODES),
            ("kick trigger", self.kick_trigger, KICK_TRIGGERS),
        ):
            if value not in valid:
                raise UnknownNameError(name, value, valid)
        if not self.friction > 0.0:
            raise ParameterError(f"friction must be > 0, got {self.friction!r}")
