"""The exact Jacobian of a hybrid step: variational equations along the flow, saltation at events.

Along the flow, a perturbation evolves by the state-transition matrix, Phi' = Df(x) Phi,
Phi(0) = I. At the event x- (guard g(x-) = 0, crossed at rate dg = grad g . f(x-)), the reset
maps perturbations taken at equal times through the saltation matrix
    Xi = DR + (f(x+) - DR f(x-)) grad g^T / dg,
so the monodromy of the step is Xi Phi. The return map P(x) = R(x-(x)) lets the event time
move with x instead; its Jacobian is
    DP = DR (I - f(x-) grad g^T / dg) Phi = Xi Phi - f(x+) grad g^T Phi / dg.
For a periodic orbit the monodromy has the multiplier 1 along the flow and DP has 0 in its place
(P stays on the section); the other eigenvalues of the two agree. Integrated to the tolerance
of `flow_to_guard`, DP carries more digits than central differences of P.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biped9.stability.errors import ReturnMapFailedError
from biped9.stability.hybrid_system import HybridSystem, flow_to_guard
from biped9.stability.return_map import as_state


@dataclass(frozen=True, eq=False)
class VariationalStep:
    """One step of a hybrid system with its derivatives.

    Attributes:
        x_next: (n,) the state just after the reset, P(x0).
        duration: the flow's duration [s].
        transition: (n, n) Phi, the flow's state-transition matrix from x0 to the event.
        saltation: (n, n) Xi, the saltation matrix of the event.
        monodromy: (n, n) Xi Phi, the map of perturbations at equal times.
        jacobian: (n, n) DP(x0), the return map's Jacobian (event time free).
    """

    x_next: np.ndarray
    duration: float
    transition: np.ndarray
    saltation: np.ndarray
    monodromy: np.ndarray
    jacobian: np.ndarray


def variational_step(system: HybridSystem, x0: np.ndarray, t_max: float) -> VariationalStep:
    """Integrate one step from ``x0`` with its variational equations and apply the saltation.

    Args:
        system: the hybrid system (its ``flow_jacobian``, ``guard_gradient`` and
            ``reset_jacobian`` are used).
        x0: (n,) the start, just after a reset.
        t_max: the longest flow allowed [s].

    Returns:
        The step and its derivatives.

    Raises:
        ReturnMapFailedError: the step cannot finish (as in `step_map`), or the flow grazes the
            guard (it crosses at zero rate, where the event time is not differentiable).
    """
    x0 = as_state("x0", x0)
    hit = flow_to_guard(system, x0, t_max, variational=True)
    assert hit.transition is not None  # variational=True always integrates it
    x_pre = hit.x_pre
    x_post = system.reset(x_pre)
    f_pre, f_post = system.flow(x_pre), system.flow(x_post)
    gradient = system.guard_gradient(x_pre)
    crossing_rate = float(gradient @ f_pre)
    if not abs(crossing_rate) > 1e-12 * np.linalg.norm(gradient) * np.linalg.norm(f_pre):
        raise ReturnMapFailedError(f"the flow grazes the guard at {x_pre} (rate {crossing_rate})")
    reset_jacobian = system.reset_jacobian(x_pre)
    saltation = reset_jacobian + np.outer(f_post - reset_jacobian @ f_pre, gradient) / crossing_rate
    monodromy = saltation @ hit.transition
    jacobian = monodromy - np.outer(f_post, gradient @ hit.transition) / crossing_rate
    return VariationalStep(x_post, hit.time, hit.transition, saltation, monodromy, jacobian)
