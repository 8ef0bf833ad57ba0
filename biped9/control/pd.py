"""Decentralized PD: the simplest baseline, no model terms in the loop."""

from __future__ import annotations

import numpy as np

from biped9.control.base import Controller
from biped9.control.gains import Gain, check_gain, effective_inertia, gain_vector
from biped9.control.per_model import PerModel
from biped9.control.reference import Reference, check_state
from biped9.control.settings import ControllerSettings
from biped9.model import RigidBodyDynamics


class PDController(Controller):
    """tau = -Kp q~ - Kd q~', with constant diagonal gains (the decentralized controller).

    The "simple decentralized controller" the paper's Section 4 contrasts with global control:
    each joint on its own, no gravity or coupling compensation, so it leaves a steady error
    under gravity. Unless given, the gains are fixed once per model, at the model's first call,
    from the bandwidth lambda of the settings and the nominal inertia each joint drives there,
    m_i = 1 / (D^-1)_ii(q): Kp_i = lambda^2 m_i, Kd_i = 2 lambda m_i (critically damped for the
    joint alone). They do not change afterwards and no model term is evaluated in the loop;
    `reset` forgets them.

    Args:
        settings: the settings (default `ControllerSettings()`); PD uses lambda_.
        kp: explicit Kp [N m/rad], scalar or (nv,), >= 0 (default: from lambda, as above).
        kd: explicit Kd [N m s/rad], scalar or (nv,), >= 0 (default: from lambda, as above).

    Raises:
        ParameterError: for a kp or kd that is not finite, or negative.
    """

    def __init__(
        self,
        settings: ControllerSettings | None = None,
        kp: Gain | None = None,
        kd: Gain | None = None,
    ) -> None:
        self.settings = settings if settings is not None else ControllerSettings()
        self.kp = None if kp is None else check_gain("kp", kp, strictly_positive=False)
        self.kd = None if kd is None else check_gain("kd", kd, strictly_positive=False)
        self._per_model: PerModel[tuple[np.ndarray, np.ndarray]] = PerModel()

    @property
    def lambda_(self) -> Gain:
        """The bandwidth lambda [rad/s] of the default gains."""
        return self.settings.lambda_

    def __repr__(self) -> str:
        return f"PDController(lambda_={self.lambda_}, kp={self.kp}, kd={self.kd})"

    def gains(
        self, model: RigidBodyDynamics, q: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """(Kp, Kd), (nv,) each, for ``model``; fixed at ``q`` on the model's first use.

        Args:
            model: the nominal model.
            q: (nq,) joint angles where D^_ii is read if the gains are not fixed yet (default:
                the model's neutral configuration); ignored once they are.

        Raises:
            ShapeError: for a per-joint gain of another length than the model's nv.
        """

        def build(model: RigidBodyDynamics) -> tuple[np.ndarray, np.ndarray]:
            nv = model.nv
            at = np.zeros(model.nq) if q is None else np.asarray(q, dtype=float)
            lam = gain_vector("lambda", self.lambda_, nv)
            inertia = effective_inertia(model, at)
            kp = lam**2 * inertia if self.kp is None else gain_vector("kp", self.kp, nv)
            kd = 2.0 * lam * inertia if self.kd is None else gain_vector("kd", self.kd, nv)
            return kp, kd

        return self._per_model.get(model, build)

    def torque(
        self, t: float, model: RigidBodyDynamics, q: np.ndarray, v: np.ndarray, ref: Reference
    ) -> np.ndarray:
        """Joint torques -Kp q~ - Kd q~'; see `Controller.torque`."""
        q, v = check_state(model, q, v, ref)
        kp, kd = self.gains(model, q)
        return -kp * (q - ref.q) - kd * (v - ref.qd)

    def reset(self) -> None:
        """Forget the gains fixed at first calls."""
        self._per_model.clear()
