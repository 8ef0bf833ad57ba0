"""The settings of the registered controllers: one place for their defaults and their checks."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

from biped9.control.gains import BALANCED, Gain, check_gain, check_phi
from biped9.errors import ParameterError
from biped9.model.uncertainty import PAPER_ERRORS, ParameterErrors


@dataclass(frozen=True)
class ControllerSettings:
    """Everything that configures one of the registered controllers (the CLI fills it).

    Each controller is built from one (`biped9.control.make_controller`, or its class) and
    uses the fields it needs; the fields are validated here only.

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
        contact_filter: move every controller's torques to a ground reaction the support sole
            can give (`biped9.control.contact_filter`); False: the controller as the paper
            writes it, which tracks as if the support foot were bolted down.

    Raises:
        ParameterError: for a negative, zero (lambda, phi) or non-finite gain.
    """

    lambda_: Gain = 100.0
    phi: Gain | str = BALANCED
    eta: Gain = 0.1
    bounds: ParameterErrors = PAPER_ERRORS
    contact_filter: bool = True

    def __post_init__(self) -> None:
        object.__setattr__(self, "lambda_", check_gain("lambda", self.lambda_))
        object.__setattr__(self, "phi", check_phi(self.phi))
        object.__setattr__(self, "eta", check_gain("eta", self.eta, strictly_positive=False))
        if not isinstance(self.bounds, ParameterErrors):
            raise ParameterError(f"bounds must be ParameterErrors, got {self.bounds!r}")
        if not isinstance(self.contact_filter, bool):
            raise ParameterError(
                f"contact_filter must be True or False, got {self.contact_filter!r}"
            )

    def to_dict(self) -> dict[str, Any]:
        """The settings as JSON-ready data (per-joint gains as lists, the bounds as a dict)."""
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> ControllerSettings:
        """The settings of `to_dict`'s data (what a sweep's manifest records).

        Raises:
            ParameterError: for data that is not such a dict, naming what is wrong.
        """
        try:
            fields = {**data, "bounds": ParameterErrors(**data["bounds"])}
            return cls(**fields)
        except (KeyError, TypeError) as error:
            raise ParameterError(f"not controller settings: {data!r} ({error})") from None
