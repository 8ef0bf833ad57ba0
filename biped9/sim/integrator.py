"""The plant's integrator: classic RK4 on (q, v) with the torque held (zero-order hold).

The joints of the phase models are revolute (q in R^n), so q and v add. The step is a fraction
of the control period; tests/sim/test_integrator.py shows the energy drift and the fourth-order
convergence with the step size.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from biped9.model.phase_model import RigidBodyDynamics


def rk4_step(
    model: RigidBodyDynamics, q: np.ndarray, v: np.ndarray, tau: np.ndarray, h: float
) -> tuple[np.ndarray, np.ndarray]:
    """One RK4 step of q'' = ABA(q, v, tau) over h [s] with tau held.

    Args:
        model: the plant (its ABA).
        q: (n,) positions [rad].
        v: (n,) velocities [rad/s].
        tau: (n,) joint torques [N m], constant over the step.
        h: step [s].

    Returns:
        (q, v) after the step.
    """
    pin_model, data = model.model, model.data  # the hot path: Pinocchio's ABA directly
    half = 0.5 * h
    a1 = pin.aba(pin_model, data, q, v, tau)  # a new array per call
    v2 = v + half * a1
    a2 = pin.aba(pin_model, data, q + half * v, v2, tau)
    v3 = v + half * a2
    a3 = pin.aba(pin_model, data, q + half * v2, v3, tau)
    v4 = v + h * a3
    a4 = pin.aba(pin_model, data, q + h * v3, v4, tau)
    sixth = h / 6.0
    q_next = q + sixth * (v + 2.0 * (v2 + v3) + v4)
    v_next = v + sixth * (a1 + 2.0 * (a2 + a3) + a4)
    return q_next, v_next
