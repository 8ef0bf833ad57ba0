"""The controller's side of a control tick: the reference, the phase model and the torques.

At each tick the controller knows the nominal robot, the step's nominal references and what it
measures: the joint angles and rates in the chain rooted at its support foot, and the support
sole's loads. It does not know the true robot (the simulator uses that only to report the
sliding condition's premise, eq. 18: `Controller.torque_and_diagnostics`).
"""

from __future__ import annotations

import math

import numpy as np

from biped9.control.base import Controller
from biped9.control.contact_filter import ContactFilter
from biped9.control.flat_foot import FlatFootSharing
from biped9.control.flat_view import FlatView
from biped9.control.reference import Reference
from biped9.control.sole_leveling import SoleLeveling
from biped9.gait.step_reference import StepReference
from biped9.model.parameters import SIDES
from biped9.model.robot import Robot
from biped9.model.urdf import other_side
from biped9.sim.config import WalkConfig
from biped9.sim.step_start import Recovery

#: How long before the reference's kick time a heel that has risen by itself starts the kick [s].
EARLY_KICK_S = 0.1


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
        true: the plant's robot (for the premise check only: what the simulator reports).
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
        self.leveling = SoleLeveling(nominal)
        self.flat_view = FlatView(nominal)
        self.contact_filter = ContactFilter(nominal) if config.settings.contact_filter else None
        # each tick's (nominal, true) phase models, looked up once: `Robot.model` checks its
        # arguments at every call
        self._models = {
            (side, phase): (nominal.model(side, phase), true.model(side, phase))
            for side in SIDES
            for phase in ("foot_flat", "kick")
        }
        #: the largest torque change of the last tick's contact filter [N m] (0: none)
        self.filter_change = 0.0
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

    def view(
        self,
        support: str,
        held: bool,
        j: np.ndarray,
        jd: np.ndarray,
        trunk: tuple[float, float],
    ) -> tuple[np.ndarray, np.ndarray]:
        """The joint angles and rates the controller tracks (8,) each, from the measured ones.

        The measured ones while the ground holds the support foot as the phase's model has it
        (``held``); otherwise (the foot turns down after a landing, or rolls) the robot with
        its support foot turned flat (`biped9.control.flat_view`), from the trunk's measured
        (pitch [rad], pitch rate [rad/s]) over the ground.
        """
        if held:
            return j, jd
        return self.flat_view.as_if_flat(support, j, jd, *trunk)

    def rebase(
        self, step: StepReference, local: float, t: float, j: np.ndarray, jd: np.ndarray
    ) -> Recovery:
        """The recovery blend from the measured (j, j') at time t (a step's start, an impact).

        The contact filter's last prediction is forgotten: the state has jumped.
        """
        if self.contact_filter is not None:
            self.contact_filter.reset()
        ref_j, ref_jd, _ = self.nominal_reference(step, local)
        return Recovery(j - ref_j, jd - ref_jd, t)

    def kick_now(
        self, step: StepReference, local: float, support: str, j: np.ndarray, heel_up: bool
    ) -> bool:
        """Whether the controller starts the kick ``local`` s into the step.

        The plant's heel leaves the ground when its load reaches zero (`biped9.hybrid`), which
        on a robot that is not the nominal one can happen at any time of the step: just after
        a landing the foot may roll onto its toe for a few ticks. The controller takes a raised
        heel for the kick only from `EARLY_KICK_S` before the reference's kick time; earlier it
        keeps the foot-flat model, whose ankle torque (held to the sole by the contact filter)
        sets the heel down again.
        """
        kick_time = step.kick_start - step.t_start
        if heel_up and local >= kick_time - EARLY_KICK_S:
            return True
        if self.config.kick_trigger == "reference":
            return local >= kick_time - 1e-9
        kick = self._models[support, "kick"][0]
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
        held: bool,
        swinging: bool,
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
            sole: (3, 2) the forces (f_x, f_z) [N] measured at the support A, M, B under the
                last torques (0 off the ground), or None (nothing measured since the step
                started or the last impact): for `FlatFootSharing` and `ContactFilter`.
            held: the ground holds the support foot's segment that the phase's model fixes (the
                whole sole in foot flat, the toe segment in the kick). When it does not (a foot
                that has landed on one point and turns until it lies flat, or rolls for a few
                ticks), the support ankle and metatarsal are free: the model has the foot
                fixed, and their torques would spin the light foot instead of carrying the
                body (the paper's support ankle is outside the kick, Section 2, condition 3).
            swinging: the swing foot is off the ground (`SoleLeveling` integrates then).
        """
        support = step.support
        cut = phase_slice(phase)
        nom, plant = self._models[support, phase]
        q, v = j[cut], jd[cut]  # views: a controller copies what it keeps (`Controller`)
        (j_nom, jd_nom, jdd_nom), (dj, djd, djdd) = (
            self.nominal_reference(step, local),
            recovery.offset(t),
        )
        ref_j, ref_jd, ref_jdd = j_nom + dj, jd_nom + djd, jdd_nom + djdd
        level_j, level_jd = self.leveling.offset(t, support, j, ref_j, swinging)
        ref_j, ref_jd = ref_j + level_j, ref_jd + level_jd
        tau = np.zeros(8)
        # ref_j and ref_jd go back to the caller: the reference gets its own copies (ref_jdd
        # is this call's own)
        reference = Reference.handed_over(ref_j[cut].copy(), ref_jd[cut].copy(), ref_jdd[cut])
        # the premise check (eq. 18) against the true robot's model of the same phase, with the
        # torque: the controller need not compare the states
        tau[cut], diagnostics = self.controller.torque_and_diagnostics(
            t, nom, plant, q, v, reference
        )
        violations = diagnostics.sliding_violations
        self.filter_change = 0.0
        tau_1 = None  # the flat support foot's metatarsal: how its load is shared
        if phase == "foot_flat":
            tau_1 = self.sharing.torque(support, sole[:, 1] if sole is not None and held else None)
        if self.contact_filter is not None:
            if held:
                filtered = self.contact_filter.filter(
                    support, phase, j, jd, cut, tau[cut], sole, tau_1
                )
                tau[cut], self.filter_change = filtered.tau, filtered.change
                if filtered.tau_1 is not None:  # it keeps the heel and the toe loaded
                    tau_1 = filtered.tau_1
                    self.sharing.applied(tau_1)
            else:
                self.contact_filter.reset()
        if tau_1 is not None:
            tau[0] = tau_1
        if not held:
            tau[:2] = 0.0
        return tau, violations, ref_j, ref_jd
