"""A hybrid system with one event per step, and its step as a return map.

The system flows by x' = f(x) until its guard g(x) crosses zero upwards (a foot touches down),
then jumps by the reset x+ = R(x-) (the impact and the relabelling of the support). One step
from just after a reset to just after the next is the return map of the section {x = R(x-)}.
The rimless wheel (`biped9.stability.rimless_wheel`) is one; `biped9.stability.variational`
differentiates its step exactly.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from biped9.stability.errors import ReturnMapFailedError
from biped9.stability.return_map import ReturnMap

#: Integration tolerances (relative and absolute) of a step: the map is then smooth to ~1e-12,
#: which central differences at step 1e-4 turn into ~1e-8 on the Jacobian.
TOLERANCE = 1e-12


class HybridSystem(ABC):
    """A flow, a guard that ends the step, a reset, and their derivatives (n states)."""

    @abstractmethod
    def flow(self, x: np.ndarray) -> np.ndarray:
        """The vector field f(x), (n,)."""

    @abstractmethod
    def flow_jacobian(self, x: np.ndarray) -> np.ndarray:
        """Df(x), (n, n)."""

    @abstractmethod
    def guard(self, x: np.ndarray) -> float:
        """g(x): the step ends where it crosses zero upwards."""

    @abstractmethod
    def guard_gradient(self, x: np.ndarray) -> np.ndarray:
        """The gradient of g, (n,)."""

    @abstractmethod
    def reset(self, x: np.ndarray) -> np.ndarray:
        """R(x-): the state just after the event, (n,)."""

    @abstractmethod
    def reset_jacobian(self, x: np.ndarray) -> np.ndarray:
        """DR(x-), (n, n)."""

    def fall(self, x: np.ndarray) -> float:
        """Where this crosses zero downwards the step cannot finish (default: never)."""
        return 1.0


@dataclass(frozen=True, eq=False)
class GuardHit:
    """The flow of one step, up to the event.

    Attributes:
        time: duration of the flow [s].
        x_pre: (n,) the state at the event, before the reset.
        transition: (n, n) the flow's state-transition matrix Phi from the start to the event
            at fixed time (None unless asked for).
    """

    time: float
    x_pre: np.ndarray
    transition: np.ndarray | None


def flow_to_guard(
    system: HybridSystem, x0: np.ndarray, t_max: float, *, variational: bool = False
) -> GuardHit:
    """Integrate the flow from ``x0`` to the guard (DOP853, tolerances `TOLERANCE`).

    Args:
        system: the hybrid system.
        x0: (n,) the start, just after a reset.
        t_max: the longest flow allowed [s].
        variational: also integrate Phi' = Df(x) Phi, Phi(0) = I.

    Returns:
        Where and when the guard was reached.

    Raises:
        ReturnMapFailedError: the system fell, the guard was not reached within ``t_max``, or the
            integrator failed.
    """
    n = x0.size

    def rhs(_t: float, y: np.ndarray) -> np.ndarray:
        x = y[:n]
        if not variational:
            return system.flow(x)
        transition = y[n:].reshape(n, n)
        return np.concatenate([system.flow(x), (system.flow_jacobian(x) @ transition).ravel()])

    def guard(_t: float, y: np.ndarray) -> float:
        return system.guard(y[:n])

    def fall(_t: float, y: np.ndarray) -> float:
        return system.fall(y[:n])

    guard.terminal, guard.direction = True, 1.0  # type: ignore[attr-defined]
    fall.terminal, fall.direction = True, -1.0  # type: ignore[attr-defined]
    y0 = np.concatenate([x0, np.eye(n).ravel()]) if variational else x0
    events = (guard, fall)
    span = (0.0, t_max)
    solution = solve_ivp(
        rhs, span, y0, method="DOP853", events=events, rtol=TOLERANCE, atol=TOLERANCE
    )
    if solution.status == -1:
        raise ReturnMapFailedError(f"the integrator failed: {solution.message}")
    if solution.t_events[1].size:
        at = solution.t_events[1][0]
        raise ReturnMapFailedError(f"fell at t = {at:.3f} s, state {solution.y_events[1][0][:n]}")
    if not solution.t_events[0].size:
        raise ReturnMapFailedError(f"no event within {t_max} s from {x0}")
    y = solution.y_events[0][0]
    transition = y[n:].reshape(n, n) if variational else None
    return GuardHit(float(solution.t_events[0][0]), y[:n].copy(), transition)


def step_map(system: HybridSystem, t_max: float) -> ReturnMap:
    """The return map of one step: flow to the guard, then reset.

    Args:
        system: the hybrid system.
        t_max: the longest flow allowed per step [s].

    Returns:
        P(x: (n,) just after a reset) -> (n,) just after the next reset; raises
        `ReturnMapFailedError` where the step cannot finish.
    """

    def return_map(x: np.ndarray) -> np.ndarray:
        return system.reset(flow_to_guard(system, x, t_max).x_pre)

    return return_map
