"""The controller contract: every controller of biped9 maps (time, state, reference) to torques.

A small abstract base class, as pink's ``Task``: the simulator calls `Controller.torque` once
per control tick and then `Controller.diagnostics` for the same tick, and never asks which
controller it holds. The registry that builds a controller by name is `biped9.control.registry`,
its settings `biped9.control.settings`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from biped9.control.reference import Reference
from biped9.model import RigidBodyDynamics


@dataclass(frozen=True)
class ControllerDiagnostics:
    """What a controller reports about one tick beside its torque.

    Attributes:
        sliding_violations: joints whose model error broke the premise of the sliding
            condition, |[D~ q_r'' + C~ q_r' + G~]_i| > K_i - eta_i (eq. 18); 0 for a controller
            without one.
    """

    sliding_violations: int = 0


#: The diagnostics of a controller that has nothing to report.
NO_DIAGNOSTICS = ControllerDiagnostics()


class Controller(ABC):
    """Maps (time, state, reference) to joint torques; all of biped9's controllers are one.

    The nominal model is passed in on every call because the biped's model changes with the
    support and the phase; a controller caches what it derives from a model per model object.
    The state may be handed over as views of the caller's arrays: a controller does not write to
    them, and copies what it keeps.
    """

    @abstractmethod
    def torque(
        self, t: float, model: RigidBodyDynamics, q: np.ndarray, v: np.ndarray, ref: Reference
    ) -> np.ndarray:
        """Joint torques tau for the current state.

        Args:
            t: time [s].
            model: the controller's nominal model of the current phase (D^, C^, G^).
            q: (nq,) measured joint angles [rad].
            v: (nv,) measured joint velocities [rad/s].
            ref: the desired motion at t, for the model's nv joints.

        Returns:
            (nv,) joint torques [N m].

        Raises:
            ShapeError: "expected q of shape (8,), got (7,)" for a state or reference that does
                not fit the model.
        """

    def diagnostics(
        self, plant: RigidBodyDynamics, q: np.ndarray, v: np.ndarray
    ) -> ControllerDiagnostics:
        """What the last `torque` call did, measured against the true robot (simulation only).

        Args:
            plant: the true robot's model of the phase of the last `torque` call.
            q: (nq,) the joint angles of that call [rad].
            v: (nv,) the joint velocities of that call [rad/s].

        Returns:
            the tick's diagnostics; by default nothing to report (`NO_DIAGNOSTICS`).
        """
        return NO_DIAGNOSTICS

    def torque_and_diagnostics(
        self,
        t: float,
        model: RigidBodyDynamics,
        plant: RigidBodyDynamics,
        q: np.ndarray,
        v: np.ndarray,
        ref: Reference,
    ) -> tuple[np.ndarray, ControllerDiagnostics]:
        """`torque`, then `diagnostics` against ``plant`` at the same state: a walk's tick.

        A controller may do both at once, from what its `torque` has just computed. The caller
        (a walk's tick) hands float arrays of the model's sizes and a reference for it: a
        controller may leave them unchecked, and what it does with other input is undefined.

        Args:
            t: time [s].
            model: the controller's nominal model of the current phase.
            plant: the true robot's model of the same phase.
            q: (nq,) measured joint angles [rad].
            v: (nv,) measured joint velocities [rad/s].
            ref: the desired motion at t.

        Returns:
            the (nv,) joint torques [N m] and the tick's diagnostics.
        """
        return self.torque(t, model, q, v, ref), self.diagnostics(plant, q, v)

    def reset(self) -> None:  # noqa: B027 -- optional hook, a no-op for stateless controllers
        """Forget what earlier calls left behind (last state, gains fixed at a first call)."""
