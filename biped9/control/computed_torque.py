"""Computed torque with the nominal model: the non-robust baseline of Section 4."""

from __future__ import annotations

import numpy as np

from biped9.control.base import Controller
from biped9.control.gains import Gain, gain_vector
from biped9.control.per_model import PerModel
from biped9.control.reference import Reference, check_state
from biped9.control.settings import ControllerSettings
from biped9.model import RigidBodyDynamics


class ComputedTorqueController(Controller):
    """tau = D^ (q_d'' - Kd q~' - Kp q~) + C^ q' + G^, with Kp = lambda^2, Kd = 2 lambda.

    The computed-torque law the paper starts Section 4 from: feedback linearization with the
    nominal model (D^, C^, G^), which decouples the joints into critically damped
    q~'' + 2 lambda q~' + lambda^2 q~ = 0 when the model is exact, and has no robust term for
    when it is not (the closed loop is then eq. 7). Evaluated by one RNEA call.

    Args:
        settings: the settings (default `ControllerSettings()`); computed torque uses lambda_.
    """

    def __init__(self, settings: ControllerSettings | None = None) -> None:
        self.settings = settings if settings is not None else ControllerSettings()
        self._per_model: PerModel[tuple[np.ndarray, np.ndarray]] = PerModel()

    @property
    def lambda_(self) -> Gain:
        """The bandwidth lambda [rad/s]."""
        return self.settings.lambda_

    def __repr__(self) -> str:
        return f"ComputedTorqueController(lambda_={self.lambda_})"

    def _gains(self, model: RigidBodyDynamics) -> tuple[np.ndarray, np.ndarray]:
        lam = gain_vector("lambda", self.lambda_, model.nv)
        return lam**2, 2.0 * lam

    def torque(
        self, t: float, model: RigidBodyDynamics, q: np.ndarray, v: np.ndarray, ref: Reference
    ) -> np.ndarray:
        """Joint torques of the computed-torque law; see `Controller.torque`."""
        q, v = check_state(model, q, v, ref)
        Kp, Kd = self._per_model.get(model, self._gains)
        a = ref.qdd - Kd * (v - ref.qd) - Kp * (q - ref.q)
        return model.inverse_dynamics(q, v, a)  # D^ a + C^ v + G^
