"""The plant's integrator: classic RK4 on (q, v) with the torque held (zero-order hold).

The joints of the phase models are revolute (q in R^n), so q and v add. The step is a fraction
of the control period; tests/sim/test_integrator.py shows the energy drift and the fourth-order
convergence with the step size.
"""

from __future__ import annotations

import numpy as np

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
    aba = model.forward_dynamics
    a1 = aba(q, v, tau)
    v2 = v + 0.5 * h * a1
    a2 = aba(q + 0.5 * h * v, v2, tau)
    v3 = v + 0.5 * h * a2
    a3 = aba(q + 0.5 * h * v2, v3, tau)
    v4 = v + h * a3
    a4 = aba(q + h * v3, v4, tau)
    q_next = q + h / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4)
    v_next = v + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
    return q_next, v_next
