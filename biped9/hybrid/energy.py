"""The energy audit of a walk: the cheapest proof that the bookkeeping between phases is right.

Over a step, the work of the joint torques equals the change of kinetic plus potential energy
plus what the impacts took:

    W_tau = Delta(T + V) + E_impacts + residual.

With the torque held over each integration step (zero-order hold), W_tau = sum tau . Delta j is
exact; the contacts do no work (they stick); so the residual is the integrator's energy error,
plus whatever a phase change got wrong: a point moved, a velocity reset, a clock skipped.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from biped9.model.phase_model import PhaseModel


def mechanical_energy(air: PhaseModel, q: np.ndarray, v: np.ndarray) -> float:
    """Kinetic plus potential energy [J] of the robot in the world, from its air state (11,).

    The potential energy is m g z_cog, with z from the ground.
    """
    # one kinematics pass for both: the same sums, in the same order, as Pinocchio's
    # computeKineticEnergy plus computePotentialEnergy (one pass each)
    return float(pin.computeMechanicalEnergy(air.model, air.data, q, v))


@dataclass(frozen=True)
class StepEnergy:
    """The energy balance of one step [J].

    Attributes:
        work: work of the joint torques.
        delta: change of kinetic plus potential energy.
        impact_loss: kinetic energy the impacts took (>= 0).
        residual: work - delta - impact_loss.
        energy: the step's energy scale: the largest T + V along it.
    """

    work: float
    delta: float
    impact_loss: float
    residual: float
    energy: float

    @property
    def relative_residual(self) -> float:
        """|residual| / energy."""
        return abs(self.residual) / self.energy


class EnergyAudit:
    """Accumulates one step's balance (`StepEnergy`) as the walk goes.

    Args:
        energy: T + V at the step's start [J].
    """

    def __init__(self, energy: float) -> None:
        self.start = energy
        self.largest = energy
        self.work = 0.0
        self.impact_loss = 0.0

    def add_work(self, tau: np.ndarray, dj: np.ndarray) -> None:
        """Add the work tau . dj of torques held over a joint displacement (8,) each."""
        # `ndarray.dot`, not `@`: the same product of two vectors (matmul hands it to the same
        # dot) without the ufunc machinery, about half the cost per substep
        self.work += float(tau.dot(dj))

    def add_impact(self, loss: float) -> None:
        """Add the kinetic energy an impact took [J]."""
        self.impact_loss += loss

    def see(self, energy: float) -> None:
        """Note T + V at a point of the step (for its energy scale)."""
        self.largest = max(self.largest, energy)

    def close(self, energy: float) -> StepEnergy:
        """The step's balance, given T + V at its end [J]."""
        self.see(energy)
        delta = energy - self.start
        residual = self.work - delta - self.impact_loss
        return StepEnergy(self.work, delta, self.impact_loss, residual, self.largest)
