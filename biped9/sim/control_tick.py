"""The controller's side of a control tick: the reference, the phase model and the torques.

At each tick the controller knows the nominal robot, the step's nominal references and what it
measures: the joint angles and rates in the chain rooted at its support foot, and the support
sole's loads. It does not know the true robot (the simulator uses that only to report the
sliding condition's premise, `ControlTick.premise_violations`).
"""

from __future__ import annotations

import math

import numpy as np

from biped9.control.base import Controller
from biped9.control.flat_foot import FlatFootSharing
from biped9.control.reference import Reference
from biped9.gait.step_reference import StepReference
from biped9.model.robot import Robot
from biped9.model.urdf import other_side
from biped9.sim.config import WalkConfig
from biped9.sim.step_start import Recovery


def phase_slice(phase: str) -> slice:
    """The joints a phase's model drives, of the 8 in chain order (foot flat: not the first)."""
    return slice(1, 8) if phase == "foot_flat" else slice(0, 8)


class _StepGrid:
    """A step's references sampled on the control grid, k * dt from the step's start."""

    def __init__(self, step: StepReference, dt: float, span: float) -> None:
        n = math.ceil((step.duration + span) / dt) + 1
        self.j, self.jd, self.jdd = step.evaluate(step.t_start + np.arange(n) * dt)


class ControlTick:
    """The torques of one tick from what the controller measures (module doc).

    Args:
        config: the walk's configuration (controller period, kick trigger).
        nominal: the controller's robot.
        true: the plant's robot (for `premise_violations` and the swing-ahead kick trigger's
            geometry only).
        controller: the feedback controller.
        span: how far past a step's planned touchdown its references are sampled [s].
    """

    def __init__(
        self,
        config: WalkConfig,
        nominal: Robot,
        true: Robot,
        controller: Controller,
        span: float,
    ) -> None:
        self.config, self.nominal, self.true, self.controller = config, nominal, true, controller
        self.sharing = FlatFootSharing(nominal)
        self.span = span
        self._grids: dict[int, _StepGrid] = {}

    def nominal_reference(
        self, step: StepReference, local: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The step's nominal (j, j', j'') ``local`` s into it (sampled once on the tick grid)."""
        key = id(step.curves)
        if key not in self._grids:
            self._grids[key] = _StepGrid(step, self.config.dt_control, self.span)
        grid = self._grids[key]
        k = round(local / self.config.dt_control)
        if abs(local - k * self.config.dt_control) < 1e-9 and k < len(grid.j):
            return grid.j[k], grid.jd[k], grid.jdd[k]
        return step.evaluate(step.t_start + local)

    def rebase(
        self, step: StepReference, local: float, t: float, j: np.ndarray, jd: np.ndarray
    ) -> Recovery:
        """The recovery blend from the measured (j, j') at time t (a step's start, an impact)."""
        ref_j, ref_jd, _ = self.nominal_reference(step, local)
        return Recovery(j - ref_j, jd - ref_jd, t)

    def kick_now(self, step: StepReference, local: float, support: str, j: np.ndarray) -> bool:
        """Whether the controller starts the kick ``local`` s into the step.

        The heel may rise by itself earlier: the plant's heel leaves the ground when its load
        reaches zero, and the walk then counts the kick as started.
        """
        kick_time = step.kick_start - step.t_start
        if self.config.kick_trigger == "reference":
            return local >= kick_time - 1e-9
        kick = self.true.model(support, "kick")
        swing = other_side(support)
        return bool(
            kick.frame_position(j, f"{swing}_K")[0] > kick.frame_position(j, f"{support}_K")[0]
            and local >= kick_time / 2
        )

    def torques(
        self,
        t: float,
        step: StepReference,
        local: float,
        recovery: Recovery,
        phase: str,
        j: np.ndarray,
        jd: np.ndarray,
        sole: np.ndarray | None,
        landing: bool,
    ) -> tuple[np.ndarray, int, np.ndarray, np.ndarray]:
        """The 8 torques (support chain), the premise violations and the reference (j, j').

        Args:
            t: the time [s].
            step: the step's reference (its support is the controller's).
            local: time into the step [s].
            recovery: the blend from the last impact.
            phase: "foot_flat" or "kick".
            j: (8,) measured joint angles in the support chain [rad].
            jd: (8,) measured joint rates [rad/s].
            sole: the support sole's measured loads (f_A, f_M, f_B) under the last torques
                while it lies flat (else None), for `FlatFootSharing`.
            landing: the support foot has landed but does not lie flat yet: its ankle and
                metatarsal are free (the controller's model has the foot fixed, and their
                torque would spin the light foot instead of carrying the body), as the
                paper's support ankle is outside the kick (Section 2, condition 3).
        """
        support = step.support
        cut = phase_slice(phase)
        nom = self.nominal.model(support, phase)
        q, v = j[cut].copy(), jd[cut].copy()
        nominal, offset = self.nominal_reference(step, local), recovery.offset(t)
        ref_j, ref_jd, ref_jdd = (a + b for a, b in zip(nominal, offset, strict=True))
        tau = np.zeros(8)
        tau[cut] = self.controller.torque(
            t, nom, q, v, Reference(ref_j[cut], ref_jd[cut], ref_jdd[cut])
        )
        violations = self.premise_violations(support, phase, q, v)
        if phase == "foot_flat":
            tau[0] = self.sharing.torque(support, sole)
        if landing:
            tau[:2] = 0.0
        return tau, violations, ref_j, ref_jd

    def premise_violations(self, support: str, phase: str, q: np.ndarray, v: np.ndarray) -> int:
        """Joints where the true model's error broke the sliding condition's premise (eq. 18).

        The controller's own diagnostics of its last tick (`Controller.diagnostics`), against
        the true robot's model of the same phase (the simulator knows it; the controller not).
        """
        return self.controller.diagnostics(self.true.model(support, phase), q, v).sliding_violations
