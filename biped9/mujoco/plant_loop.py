"""The closed-loop walk on the MuJoCo plant: biped9's controllers over MuJoCo's floor.

The controller's side is the ideal plant's, unchanged (`biped9.sim.control_tick.ControlTick`):
the nominal phase model of its support foot (D^, C^, G^ from Pinocchio), the step's references
with the recovery blend, the same controller, and a zero-order hold of ``config.dt_control``
(2 ms). Only the plant differs: the true robot's MJCF (`MujocoBiped`) on a plane with soft
unilateral contacts and Coulomb friction, integrated by ``mj_step`` between ticks with the
torques held as the motors' controls.

What the controller assumes of the support and the phase:
- the support foot follows the reference's schedule (left, right, ...), and a step ends at the
  swing foot's first *measured* touchdown (a sole sphere loaded after the swing sole rose
  `LIFT_HEIGHT_M`), as on the ideal plant; the next step's reference is re-based at once on the
  measured state (`ControlTick.rebase`). The schedule is what the phase models are built for
  (one support at a time); the touchdown is measured because a soft floor lands the foot when it
  lands, not when the reference says;
- foot flat turns to kick at the reference's kick time, or when the measured support heel A
  carries no load any more from `EARLY_KICK_S` before it (`ControlTick.kick_now`), as on the
  ideal plant; the flat foot's metatarsal torque shares the load from the measured loads of A,
  M and B (`FlatFootSharing`, the paper's sole force sensors), the contact filter reads the
  sole's measured wrench, and a support foot whose segment the floor does not hold keeps its
  ankle and metatarsal free while the body is tracked as if it lay flat
  (`ControlTick.view`).
So the controller is told exactly what it is told on the ideal plant, from MuJoCo's contacts.

The floor does not re-tick the controller at an impact (its impacts last milliseconds, not an
instant); a landing ends the step at the first substep that shows it, and for
`IMPACT_TIME_CONSTANTS` after it the reference is re-based every tick. The contact figures
(normal force, CoP margin, friction ratio) leave out the first time constant of it, whose sole
forces are the impact's, as the ideal plant's leave out its impact's tick.

The stance (`MujocoSettings.stance`): "held" welds the support toe flat on the floor from the
tick its M and B touch the ground to the next landing (the ideal plant's fixed base, the paper's
assumption; its loads are the weld's wrench), "free" leaves it on its contacts. The controller
needs the held toe: on the free floor it rolls the toe within a few ticks (docs/contact.md).

(Longer than most modules, ~410 lines, on purpose: `_FloorWalk.run_step` is one scheduler loop,
as the ideal plant's `biped9.sim.simulator`; what it reads from MuJoCo is `floor_state`.)
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from biped9.control.registry import make_controller
from biped9.errors import ParameterError
from biped9.gait.step_reference import StepReference
from biped9.gait.walking_reference import WalkingReference
from biped9.model.robot import Robot
from biped9.model.urdf import other_side
from biped9.mujoco.floor import Floor, support_reaction
from biped9.mujoco.floor_log import FloorLog, FloorStep
from biped9.mujoco.floor_state import FloorState
from biped9.mujoco.mjcf import MujocoSettings
from biped9.mujoco.model import MujocoBiped
from biped9.sim.config import WalkConfig
from biped9.sim.control_tick import ControlTick, phase_slice
from biped9.sim.simulator import (
    COM_HEIGHT_MIN_M,
    FALL_CHECK_S,
    LANDING_GRACE_S,
    LIFT_HEIGHT_M,
    RATE_LIMIT,
    TRUNK_LIMIT_RAD,
    WalkResult,
    checked_reference,
)
from biped9.sim.step_start import standing_pose

#: How long a landing lasts on the soft floor, in the contacts' time constants (solref[0]),
#: rounded up to whole control ticks: while it lasts, the controller re-bases its reference on
#: the measured state every tick and the flat foot's load sharing waits (its loads are impact
#: forces). A critically damped contact (solref's damping ratio 1) keeps (1 + x) e^-x of its
#: transient x time constants after the touchdown: 0.74 after 1, below 1e-4 after 12. Measured
#: on the nominal walk (`python scripts/mujoco_landing.py`, docs/contact.md): with 1 the
#: landing heel rises 8 ms after the touchdown and the mean errors of steps 2-5 are 4.6-13x the
#: ideal plant's; from 2 to 10 some steps walk and others do not (4 and 6 diverge); 12, 16 and
#: 24 give the same errors, 0.8-1.2x the ideal plant's in the mean, and 12 gives 0.9-1.0x and
#: 0.9-1.5x at contact time constants of 2 and 8 ms.
IMPACT_TIME_CONSTANTS = 12
#: How far the soles start below the floor's surface [m] (`_FloorWalk.run`).
START_SINK_M = 1e-9


def mujoco_settings(config: WalkConfig, stance: str = "held") -> MujocoSettings:
    """The floor of a walk on MuJoCo: stiff contacts, the walk's friction, 1 ms RK4 steps.

    MuJoCo's default contact (solref 0.02 s, solimp 0.9/0.95) is far softer than the
    controller: its 2 ms zero-order hold at lambda = 100 rad/s and the flat foot's load
    sharing assume a sole that does not give, and on the default floor the walk diverges within
    5 ms (docs/contact.md). A time constant of 4 ms (twice the control period; MuJoCo wants it
    at least twice the timestep) with the impedance at 0.9999 makes the floor give 0.014 mm
    under the standing robot and 0.34 mm at the nominal walk's landings; the convergence table
    of docs/contact.md shows what shorter timesteps and stiffer contacts change.

    Args:
        config: the walk (its friction and control period).
        stance: "held" (the support toe welded where it lands) or "free" (`MujocoSettings`).
    """
    return MujocoSettings(
        friction=config.friction,
        solref=(0.004, 1.0),
        solimp=(0.9999, 0.9999, 0.001, 0.5, 2.0),
        timestep_s=min(0.001, config.dt_control),
        integrator="RK4",
        stance=stance,
    )


def walk_mujoco(
    config: WalkConfig | None = None,
    settings: MujocoSettings | None = None,
    progress: Callable[[float], None] | None = None,
    *,
    reference: WalkingReference | None = None,
    landing_time_constants: float = IMPACT_TIME_CONSTANTS,
) -> WalkResult:
    """Walk the robot under closed-loop control on the MuJoCo plant (a pure function).

    Args:
        config: the walk, as for `biped9.sim.simulator.walk` (its ``friction`` and control
            period give the default floor; ``substeps``, ``impact`` and ``contact`` are the
            ideal plant's and do not apply).
        settings: the floor and integrator (default: `mujoco_settings` of ``config``); its
            timestep must divide the control period.
        progress: called once per control tick with the simulated time so far [s].
        reference: the nominal references, as for `biped9.sim.simulator.walk`.
        landing_time_constants: how long a landing lasts for the controller, in the contacts'
            time constants (`IMPACT_TIME_CONSTANTS`, which says why 12).

    Returns:
        the `WalkResult`, the ideal plant's type; its status is "ok" only if the robot walked
        every step without falling, its support toe turning or its support sliding
        (`biped9.mujoco.floor_log`). ``metrics.extra`` has the floor's settings and, per step,
        the foot rotation and slip; ``impacts`` and ``events`` are empty (a soft floor has no
        impact instants).

    Raises:
        ParameterError: if the timestep does not divide the control period, ``reference``
            does not fit ``config``, or ``landing_time_constants`` is not a finite number >= 0.
        MissingDependencyError: if mujoco is not installed.
    """
    config = config if config is not None else WalkConfig()
    settings = settings if settings is not None else mujoco_settings(config)
    substeps = round(config.dt_control / settings.timestep_s)
    if substeps < 1 or abs(substeps * settings.timestep_s - config.dt_control) > 1e-12:
        raise ParameterError(
            f"the MuJoCo timestep {settings.timestep_s} s must divide the control period "
            f"{config.dt_control} s"
        )
    if (
        isinstance(landing_time_constants, bool)
        or not isinstance(landing_time_constants, int | float)
        or not 0.0 <= landing_time_constants < np.inf
    ):
        raise ParameterError(
            f"landing_time_constants must be a finite number >= 0, got {landing_time_constants!r}"
        )
    started = time.perf_counter()
    nominal, true = Robot(config.controller_params), Robot(config.plant_params)
    reference = checked_reference(config, reference)
    landing_s = _whole_ticks(landing_time_constants * settings.solref[0], config.dt_control)
    loop = _FloorWalk(config, settings, substeps, nominal, true, reference, progress, landing_s)
    return loop.run(started)


def _whole_ticks(seconds: float, dt: float) -> float:
    """``seconds`` rounded up to whole control ticks of ``dt`` [s]."""
    return float(np.ceil(seconds / dt - 1e-9)) * dt


class _FloorWalk:
    """The mutable state of one walk on the floor (kept off the models, per STYLE)."""

    def __init__(
        self,
        config: WalkConfig,
        settings: MujocoSettings,
        substeps: int,
        nominal: Robot,
        true: Robot,
        reference: WalkingReference,
        progress: Callable[[float], None] | None,
        landing_s: float,
    ) -> None:
        self.config, self.settings, self.substeps = config, settings, substeps
        self.true, self.reference, self.progress = true, reference, progress
        self.biped = MujocoBiped(true.params, settings)
        self.floor = Floor(self.biped)
        controller = make_controller(config.controller, config.settings)
        if settings.stance == "held":
            # the weld holds any wrench, as the paper's fixed base: the contact filter (which
            # keeps the torques to a wrench a sole that only pushes can give) reads the weld's
            # pulls as sole loads and, measured, makes the nominal robot fall in step 4
            # (t = 7.47 s, docs/contact.md); the held stance runs the controller as the paper
            # writes it (`extra["mujoco"]["contact_filter"]` says so)
            config = replace(config, settings=replace(config.settings, contact_filter=False))
        self.control = ControlTick(config, nominal, true, controller, LANDING_GRACE_S)
        self.log = FloorLog(config.record)
        self.state = FloorState(self.biped, self.floor, true)
        self.landing_s = landing_s  # how long a landing lasts for the controller [s]
        # the ticks whose sole forces are the impact's, left out of the contact figures as the
        # ideal plant leaves out its impact's tick (`Trajectory.regular`): one time constant
        self.impact_s = _whole_ticks(settings.solref[0], config.dt_control)

    # --- the walk ------------------------------------------------------------------------------
    def run(self, started: float) -> WalkResult:
        support = "left"
        j, jd = self.reference.start_state(0)
        j = standing_pose(self.true, support, j)
        # the soles start on the floor: MuJoCo's contacts act from a distance below zero, so the
        # robot starts START_SINK_M into it (the ideal plant's start holds the flat sole at once)
        root = np.array([0.0, -START_SINK_M, 0.0])
        self.biped.set_state(np.concatenate((root, j)), np.concatenate((np.zeros(3), jd)))
        self.biped.data.ctrl[:] = 0.0
        self.state.forward()
        t = 0.0
        for index in range(self.config.steps):
            outcome = self.run_step(index, self.reference.step(index), support, t)
            if outcome is None:
                break
            support, t = outcome
        extra = {
            "plant": "mujoco",
            "mujoco": {
                "friction": self.settings.friction,
                "solref": list(self.settings.solref),
                "solimp": list(self.settings.solimp),
                "timestep_s": self.settings.timestep_s,
                "integrator": self.settings.integrator,
                "landing_s": self.landing_s,
                "contact_filter": self.control.contact_filter is not None,
            },
        }
        distance = float(self.floor.point_xz(f"{support}_M")[0])  # as the ideal plant's
        metrics, trajectory = self.log.result(started, distance, extra)
        return WalkResult(metrics, trajectory)

    def run_step(
        self, index: int, step_ref: StepReference, support: str, t0: float
    ) -> tuple[str, float] | None:
        """Walk one step from ``t0``: the next step's (support, start time), or None."""
        log, control, floor = self.log, self.control, self.floor
        swing = other_side(support)
        toe_tip = float(self.true.foot(support).B[0])
        x_M = float(floor.point_xz(f"{support}_M")[0])
        step = FloorStep(index, support, t0, len(log.recorder), x_M)
        step.energy_start = self.state.energy()
        recovery = control.rebase(step_ref, 0.0, t0, *self.state.joints(support))
        control.sharing.reset()
        control.leveling.reset(t0)
        phase, flat_seen, lifted = "foot_flat", False, False
        toe_points, held = {f"{support}_M", f"{support}_B"}, False
        toe_down = False  # the support's M and B have been on the ground together
        # a landing (every step but the first starts with one) lasts a few contact time
        # constants on the soft floor; the sole's loads are impact forces until it has settled
        landing_end = t0 + self.landing_s if index > 0 else None
        if self.settings.stance == "held":
            self.state.release()  # the old support leaves the weld at the landing, as its contacts
        dt, h = self.config.dt_control, self.settings.timestep_s
        last_fall_check = -np.inf
        for k in range(round((step_ref.duration + LANDING_GRACE_S) / dt)):
            t = t0 + k * dt
            if self.progress is not None:
                self.progress(t)
            if self.settings.stance == "held" and not held and self.state.touching() >= toe_points:
                self.state.hold(support)
                held = True
            j, jd = self.state.joints(support)
            forces = self.state.forces()  # under the last tick's torques, as the sole sensors
            on = {p for p in self.state.touching() if p.startswith(f"{support}_")}
            flat = len(on) == 3
            flat_seen = flat_seen or flat
            heel_up = flat_seen and f"{support}_A" not in on
            # the held stance's weld holds the toe segment: a raised heel is the kick model's
            # case at any time of the step (the ideal plant's early heel is a foot that rolls)
            early = heel_up and self.state.held is not None
            if phase == "foot_flat" and (
                early or control.kick_now(step_ref, t - t0, support, j, heel_up)
            ):
                phase = "kick"
            # the ground holds the segment the phase's model fixes: the sole, or the toe
            holds = on >= {f"{support}_{p}" for p in ("AMB" if phase == "foot_flat" else "MB")}
            j_seen, jd_seen = control.view(support, holds, j, jd, self.state.trunk())
            if landing_end is not None:
                # the ideal plant re-bases right after its instantaneous impact: here the impact
                # lasts until landing_end, and every tick of it re-bases on the state the
                # controller tracks (a foot landing on its toe: as if it lay flat, as there)
                recovery = control.rebase(step_ref, t - t0, t, j_seen, jd_seen)
                if t >= landing_end - 1e-9:
                    landing_end = None
            if self.state.held is not None and min(forces[p][1] for p in toe_points) < 0.0:
                log.toe_pull_ticks += 1  # the weld holds a toe that a floor would let turn
            sole = None
            if landing_end is None:
                sole = np.array([forces.get(f"{support}_{p}", (0.0, 0.0)) for p in "AMB"])
            swinging = not any(p.startswith(f"{swing}_") for p in self.state.touching())
            tau, violations, ref_j, ref_jd = control.torques(
                t, step_ref, t - t0, recovery, phase, j_seen, jd_seen, sole, holds, swinging
            )
            landing = index > 0 and t - t0 <= self.impact_s + 1e-9
            self.record(t, step, phase, forces, (j, jd), (ref_j, ref_jd), tau, violations, holds)
            if landing:  # a tick of the landing is part of the impact (`Trajectory.regular`)
                log.recorder.rows["regular"][-1] = False
            if t - last_fall_check >= FALL_CHECK_S - 1e-12:
                last_fall_check = t
                if fallen := self.fallen():
                    log.fail("fell", f"step {index + 1}: {fallen} at t={t:.3f} s")
            if not log.ok:
                break
            # the motors are the left chain's joints: a right-rooted torque is reversed, negated
            self.biped.data.ctrl[:] = tau if support == "left" else -tau[::-1]
            for sub in range(self.substeps):
                self.biped._mujoco.mj_step(self.biped.model, self.biped.data)
                self.state.forward()
                t_sub = t + (sub + 1) * h
                if not self.watch(index, t_sub):
                    break
                landed = [p for p in floor.forces() if p.startswith(f"{swing}_")]
                if lifted and landed:
                    step.work += float(tau @ (self.state.joints(support)[0] - j))
                    return self.land(index, step, support, landed, toe_tip, t_sub)
                lifted = lifted or floor.sole_height(swing) > LIFT_HEIGHT_M
            step.work += float(tau @ (self.state.joints(support)[0] - j))
            if not log.ok:
                break
            if not toe_down and self.state.touching() >= toe_points:
                # a landing foot turns until its toe lies on the ground: from then on it can
                # roll, and its slide is measured from there
                toe_down, step.x_m_start = True, float(floor.point_xz(f"{support}_M")[0])
            if toe_down:
                x_M = float(floor.point_xz(f"{support}_M")[0])
                log.watch_support(step, t + dt, self.state.toe_pitch(support), x_M)
            if not log.ok:
                break
        else:
            t_late = t0 + step_ref.duration + LANDING_GRACE_S
            log.fail("fell", f"step {index + 1}: no touchdown by t={t_late:.3f} s")
        step.t_end = t0 + (k + 1) * dt
        step.energy_end = self.state.energy()
        log.finish_step(step, touchdown=False)
        return None

    def land(
        self, index: int, step: FloorStep, support: str, landed: list[str], toe_tip: float, t: float
    ) -> tuple[str, float] | None:
        """End the step at the swing foot's touchdown (or a scuff, behind the support toe)."""
        length = (
            self.floor.point_xz(f"{other_side(support)}_M")[0]
            - self.floor.point_xz(f"{support}_M")[0]
        )
        step.t_end = t
        step.energy_end = self.state.energy()
        step.landing = "+".join(sorted(landed))
        if length <= toe_tip:
            self.log.fail(
                "scuffed",
                f"step {index + 1}: swing foot hit the ground {length:.3f} m from the support M, "
                f"behind its toe, t={t:.3f} s",
            )
            self.log.finish_step(step, touchdown=False)
            return None
        self.log.finish_step(step, touchdown=True)
        return other_side(support), t

    # --- what the walk watches and records -----------------------------------------------------
    def watch(self, index: int, t: float) -> bool:
        """Divergence (a non-finite or runaway state) and how deep a sphere went (penetration)."""
        _, v = self.state.world()
        if not np.all(np.isfinite(v)) or np.abs(v).max() > RATE_LIMIT:
            self.log.fail(
                "diverged", f"step {index + 1}: non-finite or runaway state at t={t:.3f} s"
            )
            return False
        self.log.max_penetration = max(self.log.max_penetration, self.floor.penetration())
        return True

    def fallen(self) -> str:
        """Why the robot has fallen ("" if it has not): the trunk's pitch, the c.o.g.'s height."""
        q = self.state.world()[0]
        trunk = float(self.state.world_air.frame_pitch(q, "trunk_top"))
        if abs(trunk) > TRUNK_LIMIT_RAD:
            return f"trunk pitched {trunk:+.2f} rad"
        com_z = self.state.world_air.center_of_mass(q)[1]
        if com_z < COM_HEIGHT_MIN_M:
            return f"c.o.g. down to {com_z:.2f} m"
        return ""

    def record(
        self,
        t: float,
        step: FloorStep,
        phase: str,
        forces: dict[str, np.ndarray],
        measured: tuple[np.ndarray, np.ndarray],
        reference: tuple[np.ndarray, np.ndarray],
        tau: np.ndarray,
        violations: int,
        holds: bool,
    ) -> None:
        """One control tick into the log, the support's reaction from the floor's forces."""
        x_M = self.floor.point_xz(f"{step.support}_M")[0]
        points_x = {
            f"{step.support}_{p}": float(self.floor.point_xz(f"{step.support}_{p}")[0] - x_M)
            for p in "AMB"
        }
        reaction = support_reaction(forces, points_x, step.support)
        tracked = np.zeros(8, dtype=bool)
        tracked[phase_slice(phase)] = True
        tracked[:2] &= holds  # a support foot the floor does not hold is not tracked
        # the points on the ground are those the floor pushes
        self.log.record_tick(
            t, step, phase, measured, reference, tau, tracked, reaction, self.state.world(),
            forces, forces, violations, self.control.filter_change,
        )  # fmt: skip
