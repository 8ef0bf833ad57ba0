"""The closed-loop walk: the phase scheduler with impacts around a zero-order-hold controller.

Each step runs foot flat (support metatarsal locked, 7 joints) -> kick (support heel raised, 8
joints) -> touchdown of the swing foot -> toe impact (eq. 4) -> heel impact (eq. 6) -> support
exchange (the root moves to the new support toe) -> next step. The controller sees the nominal
model of the current phase at every control tick (2 ms); the plant (the true robot) is
integrated with RK4 between ticks with the torque held. Touchdown is located inside the RK4 step
by bisection. Failure is an answer: a scuff, a fall or a divergence stops the run with that
status, where and when; an infeasible ground reaction is recorded and, with contact="strict",
stops it.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np
import pinocchio as pin

from biped9.control.base import Controller
from biped9.control.reference import Reference
from biped9.control.registry import make_controller
from biped9.dynamics.ground_reaction import GroundReaction, GroundReactionModel
from biped9.gait.step_reference import StepReference
from biped9.gait.walking_reference import WalkingReference, cached_walking_reference
from biped9.model.coordinates import air_state, swap_support
from biped9.model.parameters import nominal_parameters
from biped9.model.phase_model import PhaseModel
from biped9.model.robot import Robot
from biped9.model.urdf import other_side
from biped9.phases.impact import ImpactResult, impulse_map, touchdown_impact
from biped9.sim.config import WalkConfig
from biped9.sim.integrator import rk4_step
from biped9.sim.metrics import RunMetrics, StepMetrics, step_metrics
from biped9.sim.step_start import Recovery, recovery_blend, standing_pose
from biped9.sim.trajectory import Trajectory

#: Guards: the trunk pitch beyond which the robot has fallen [rad], the c.o.g. height below
#: which it has fallen [m], the joint rate beyond which it diverged [rad/s].
TRUNK_LIMIT_RAD = 1.0
COM_HEIGHT_MIN_M = 0.55
RATE_LIMIT = 500.0
FALL_CHECK_TICKS = 5
#: The swing foot counts as lifted once its sole is this high [m]; before that it may slide
#: this deep into the ground (the old support toe leaving it) before it counts as a scuff.
LIFT_HEIGHT_M = 0.005
#: Time after the reference's touchdown by which the swing foot must have landed [s].
LANDING_GRACE_S = 1.0


@dataclass(frozen=True)
class WalkResult:
    """A walk's metrics, its trajectory (None unless recorded) and its impacts."""

    metrics: RunMetrics
    trajectory: Trajectory | None
    impacts: tuple[ImpactResult, ...] = field(default=())


class _StepGrid:
    """A step's references sampled on the control grid, k * dt from the step's start."""

    def __init__(self, step: StepReference, dt: float) -> None:
        n = math.ceil((step.duration + LANDING_GRACE_S) / dt) + 1
        self.j, self.jd, self.jdd = step.evaluate(np.arange(n) * dt)
        self.kick_tick = math.ceil((step.kick_start - step.t_start) / dt - 1e-9)

    def __len__(self) -> int:
        return len(self.j)


class _Recorder:
    def __init__(self) -> None:
        self.rows: dict[str, list] = {
            name: []
            for name in (
                "t",
                "step",
                "support",
                "phase",
                "joints",
                "rates",
                "joints_ref",
                "rates_ref",
                "torque",
                "tracked",
                "wrench",
                "cop",
                "cop_margin",
                "friction_ratio",
                "q_world",
                "sliding_violations",
            )
        }

    def add(self, **values: object) -> None:
        for name, value in values.items():
            self.rows[name].append(value)

    def arrays(self, start: int = 0) -> dict[str, np.ndarray]:
        return {name: np.array(values[start:]) for name, values in self.rows.items()}

    def __len__(self) -> int:
        return len(self.rows["t"])


def _phase_slice(phase: str) -> slice:
    return slice(1, 8) if phase == "foot_flat" else slice(0, 8)


def walk(
    config: WalkConfig | None = None, progress: Callable[[float], None] | None = None
) -> WalkResult:
    """Walk the robot under closed-loop control (a pure function of ``config``).

    Args:
        config: the walk (default: `WalkConfig()`, 5 steps of the nominal robot under SMC).
        progress: called once per control tick with the simulated time so far [s] (a progress
            bar); it does not change the walk.

    Returns:
        the `WalkResult`; its ``metrics.status`` is "ok" only if the robot walked every step
        with a feasible ground reaction.
    """
    config = config if config is not None else WalkConfig()
    started = time.perf_counter()
    nominal = Robot(
        config.nominal_params if config.nominal_params is not None else nominal_parameters()
    )
    true = Robot(config.true_params if config.true_params is not None else nominal.params)
    reference = cached_walking_reference(nominal.params, config.pattern, "left", config.impact)
    return _Walk(
        config,
        nominal,
        true,
        reference,
        make_controller(config.controller, config.settings),
        progress,
    ).run(started)


class _Walk:
    """The mutable state of one walk (kept off the models, per STYLE)."""

    def __init__(
        self,
        config: WalkConfig,
        nominal: Robot,
        true: Robot,
        reference: WalkingReference,
        controller: Controller,
        progress: Callable[[float], None] | None = None,
    ) -> None:
        self.config, self.nominal, self.true, self.reference = config, nominal, true, reference
        self.controller = controller
        self.progress = progress
        self.dt = config.dt_control
        self.h = config.dt_control / config.substeps
        self.grids: dict[int, _StepGrid] = {}
        self.ground = {side: GroundReactionModel(true, side) for side in ("left", "right")}
        self.recorder = _Recorder()
        self.impacts: list[ImpactResult] = []
        self.steps: list[StepMetrics] = []
        self.status, self.reason, self.contact_violation = "ok", "", ""
        self.liftoff_impulse = 0.0
        self.infeasible_ticks = 0
        self.recovery_blend = recovery_blend(self.dt)
        self.worst_violation: tuple[tuple[float, float], str] | None = None

    def grid(self, step: StepReference) -> _StepGrid:
        key = id(step.curves)
        if key not in self.grids:
            self.grids[key] = _StepGrid(step, self.dt)
        return self.grids[key]

    def fail(self, status: str, reason: str) -> None:
        self.status, self.reason = status, reason

    def run(self, started: float) -> WalkResult:
        support, x_support = "left", 0.0
        j, jd = self.reference.start_state(0)
        j = standing_pose(self.true, support, j)
        kick = self.true.model(support, "kick")
        start_sole = min(kick.frame_position(j, f"{other_side(support)}_{p}")[1] for p in "AB")
        if start_sole < -LIFT_HEIGHT_M:
            self.fail(
                "scuffed",
                f"step 1: the true robot cannot stand in the start pose: its swing sole is "
                f"{-start_sole * 1000:.0f} mm in the ground however its swing leg bends",
            )
            return self.result(started, x_support)
        t = 0.0
        for index in range(self.config.steps):
            step_ref = self.reference.step(index)
            outcome = self.run_step(index, step_ref, support, x_support, j, jd, t)
            if outcome is None:
                break
            support, x_support, j, jd, t = outcome
        return self.result(started, x_support)

    def run_step(
        self,
        index: int,
        step_ref: StepReference,
        support: str,
        x_support: float,
        j: np.ndarray,
        jd: np.ndarray,
        t0: float,
    ):
        grid = self.grid(step_ref)
        swing = other_side(support)
        kick_true = self.true.model(support, "kick")
        sw_A, sw_B, sw_M = (kick_true.frame_id(f"{swing}_{p}") for p in ("A", "B", "M"))
        su_B = float(self.true.foot(support).B[0])
        first_row = len(self.recorder)
        phase = "foot_flat"
        lifted = False
        j, jd = j.copy(), jd.copy()
        k = 0
        impact: ImpactResult | None = None
        t = t0

        def sole(jj: np.ndarray) -> tuple[float, float]:
            """(lowest z of the swing sole, x of the swing M), support-relative."""
            pin.forwardKinematics(kick_true.model, kick_true.data, jj)
            zA = pin.updateFramePlacement(kick_true.model, kick_true.data, sw_A).translation[2]
            zB = pin.updateFramePlacement(kick_true.model, kick_true.data, sw_B).translation[2]
            xM = pin.updateFramePlacement(kick_true.model, kick_true.data, sw_M).translation[0]
            return float(min(zA, zB)), float(xM)

        # the support exchange flattens the new support foot, which can leave the old one a little
        # below the ground line: penetration counts from where the sole starts
        floor = min(0.0, sole(j)[0]) - LIFT_HEIGHT_M
        recovery = Recovery(j - grid.j[0], jd - grid.jd[0], self.recovery_blend)

        while True:
            t = t0 + k * self.dt
            if self.progress is not None:
                self.progress(t)
            if k >= len(grid):
                self.fail("fell", f"step {index + 1}: no touchdown by t={t:.3f} s")
                break
            if phase == "foot_flat" and self.kick_now(k, grid, support, j):
                phase = "kick"
            cut = _phase_slice(phase)
            nom = self.nominal.model(support, phase)
            plant = self.true.model(support, phase)
            q, v = j[cut].copy(), jd[cut].copy()
            ref_j, ref_jd, ref_jdd = recovery.reference(k, grid)
            ref = Reference(ref_j[cut], ref_jd[cut], ref_jdd[cut])
            tau = self.controller.torque(t, nom, q, v, ref)
            violations = self.controller.diagnostics(plant, q, v).sliding_violations
            a = plant.forward_dynamics(q, v, tau)
            jdd = np.zeros(8)
            jdd[cut] = a
            rear = None if lifted else self.resting_rear_x(kick_true, j, swing)
            reaction = self.ground[support].reaction(j, jd, jdd, phase, rear)
            if not reaction.feasible(self.config.friction):
                self.note_infeasible(index, phase, t, reaction)
            tau_full = np.zeros(8)
            tau_full[cut] = tau
            tracked = np.zeros(8, dtype=bool)
            tracked[cut] = True
            self.recorder.add(
                t=t,
                step=index,
                support=support,
                phase=phase,
                joints=j.copy(),
                rates=jd.copy(),
                joints_ref=ref_j,
                rates_ref=ref_jd,
                torque=tau_full,
                tracked=tracked,
                wrench=np.array([*reaction.force, reaction.moment]),
                cop=reaction.cop,
                cop_margin=reaction.cop_margin,
                friction_ratio=reaction.friction_ratio,
                q_world=self.world(support, x_support, j) if self.config.record else None,
                sliding_violations=violations,
            )
            if self.status != "ok":
                break
            # integrate one control period, watching the swing sole
            touched = False
            for _ in range(self.config.substeps):
                q_new, v_new = rk4_step(plant, q, v, tau, self.h)
                j_new = j.copy()
                j_new[cut] = q_new
                z_new, x_swing = sole(j_new)
                if not np.all(np.isfinite(q_new)) or np.abs(v_new).max() > RATE_LIMIT:
                    self.fail(
                        "diverged", f"step {index + 1}: non-finite or runaway state at t={t:.3f} s"
                    )
                    break
                if not lifted:
                    lifted = z_new > LIFT_HEIGHT_M
                    if z_new < 0.0:
                        v_new = self.ground_holds(plant, q_new, v_new, swing)
                    if z_new < floor:
                        self.fail(
                            "scuffed",
                            f"step {index + 1}: swing foot dragged {(-z_new) * 1000:.1f} mm "
                            f"into the ground at lift-off, t={t:.3f} s",
                        )
                        break
                elif z_new <= 0.0:
                    if x_swing > su_B:
                        q, v = self.locate(plant, q, v, tau, j, cut, sole)
                        jd = jd.copy()
                        j[cut], jd[cut] = q, v
                        touched = True
                        break
                    self.fail(
                        "scuffed",
                        f"step {index + 1}: swing foot hit the ground {x_swing:.3f} m from "
                        f"the support M, behind its toe, t={t:.3f} s",
                    )
                    break
                q, v = q_new, v_new
            if self.status != "ok":
                break
            if not touched:
                j = j.copy()
                jd = jd.copy()
                j[cut], jd[cut] = q, v
                # the fall guard every FALL_CHECK_TICKS (a fall takes far longer than 10 ms)
                if k % FALL_CHECK_TICKS == 0 and (fallen := self.fallen(support, j)):
                    self.fail("fell", f"step {index + 1}: {fallen} at t={t:.3f} s")
                    break
                k += 1
                continue
            # touchdown: impacts, support exchange
            q_air, v_air = air_state(np.array([x_support, 0.0, 0.0]), j, np.zeros(3), jd)
            impact = touchdown_impact(self.true, support, q_air, v_air, self.config.impact)
            self.impacts.append(impact)
            q_new_air, v_new_air = swap_support(self.true, support, q_air, impact.v_post)
            break
        self.steps.append(self.finish_step(index, support, first_row, impact))
        if impact is None or self.status != "ok":
            return None
        new_support = other_side(support)
        j_new, jd_new = q_new_air[3:].copy(), v_new_air[3:].copy()
        # The new support foot lies flat on the ground: its toe's pitch and its metatarsal angle
        # go into the ankle, so the shin and everything above keep their orientation (turning the
        # whole robot instead, which keeps the joint angles, starts the step with a larger
        # transient: 82 infeasible ground-reaction ticks instead of 30 on the 45 % robot).
        j_new[1] += q_new_air[2] + j_new[0]
        j_new[0] = 0.0
        jd_new[1] += v_new_air[2] + jd_new[0]
        jd_new[0] = 0.0
        return new_support, float(q_new_air[0]), j_new, jd_new, t + self.dt

    @staticmethod
    def resting_rear_x(kick: PhaseModel, j: np.ndarray, swing: str) -> float | None:
        """The x of the rearmost swing-sole point that rests on the ground, if any [m]."""
        points = [kick.frame_position(j, f"{swing}_{p}") for p in ("A", "B")]
        resting = [float(p[0]) for p in points if p[1] < LIFT_HEIGHT_M]
        return min(resting) if resting else None

    def note_infeasible(self, index: int, phase: str, t: float, reaction: GroundReaction) -> None:
        """Record an infeasible ground reaction: the count, the first and the worst."""
        self.infeasible_ticks += 1
        where = (
            f"step {index + 1} ({phase}) at t={t:.3f} s: F_z={reaction.force[1]:.0f} N, CoP "
            f"margin {reaction.cop_margin * 1000:+.1f} mm, "
            f"friction ratio {reaction.friction_ratio:.2f}"
        )
        badness = (
            min(reaction.cop_margin, 0.0 if reaction.force[1] > 0 else -np.inf),
            -reaction.friction_ratio,
        )
        if not self.contact_violation:
            self.contact_violation = where
        if self.worst_violation is None or badness < self.worst_violation[0]:
            self.worst_violation = (badness, where)
        if self.config.contact == "strict":
            self.fail("infeasible-contact", where)

    def ground_holds(
        self, plant: PhaseModel, q: np.ndarray, v: np.ndarray, swing: str
    ) -> np.ndarray:
        """Velocity after the ground stops the swing sole's points that press into it.

        There is no double-support model: until the old support foot has lifted, the ground
        under it is a unilateral, frictionless constraint, applied as a plastic impulse on the
        points A, B that are below the ground line and moving down (a time-stepping contact).
        """
        rows = []
        for point in ("A", "B"):
            name = f"{swing}_{point}"
            if plant.frame_position(q, name)[1] < 0.0:
                J_z = plant.contact_jacobian(q, name)[1]
                if J_z @ v < 0.0:
                    rows.append(J_z)
        if not rows:
            return v
        v_held, impulse = impulse_map(plant.mass_matrix(q), np.array(rows), v)
        self.liftoff_impulse += float(np.sum(impulse))
        return v_held

    def kick_now(self, k: int, grid: _StepGrid, support: str, j: np.ndarray) -> bool:
        """Whether the support heel rises now (the kick-start event)."""
        if self.config.kick_trigger == "reference":
            return k >= grid.kick_tick
        kick = self.true.model(support, "kick")
        swing = other_side(support)
        return bool(
            kick.frame_position(j, f"{swing}_K")[0] > kick.frame_position(j, f"{support}_K")[0]
            and k >= grid.kick_tick // 2
        )

    def locate(self, plant, q, v, tau, j, cut, sole, iterations: int = 30):
        """Bisect the RK4 substep for the instant the swing sole reaches the ground."""
        low, high = 0.0, self.h
        for _ in range(iterations):
            mid = 0.5 * (low + high)
            q_mid, _ = rk4_step(plant, q, v, tau, mid)
            jj = j.copy()
            jj[cut] = q_mid
            if sole(jj)[0] > 0.0:
                low = mid
            else:
                high = mid
        return rk4_step(plant, q, v, tau, high)

    def fallen(self, support: str, j: np.ndarray) -> str:
        trunk = float(np.sum(j[:4]))
        if abs(trunk) > TRUNK_LIMIT_RAD:
            return f"trunk pitched {trunk:+.2f} rad"
        com_z = self.true.model(support, "kick").center_of_mass(j)[1]
        if com_z < COM_HEIGHT_MIN_M:
            return f"c.o.g. down to {com_z:.2f} m"
        return ""

    def world(self, support: str, x_support: float, j: np.ndarray) -> np.ndarray:
        q_air = np.concatenate(([x_support, 0.0, 0.0], j))
        if support == "left":
            return q_air
        return swap_support(self.true, "right", q_air, np.zeros(11))[0]

    def finish_step(
        self, index: int, support: str, first_row: int, impact: ImpactResult | None
    ) -> StepMetrics:
        rows = self.recorder.arrays(first_row)
        metrics = step_metrics(
            index,
            support,
            rows["t"],
            rows["joints"] - rows["joints_ref"],
            rows["tracked"],
            rows["torque"],
            rows["wrench"][:, 1],
            rows["friction_ratio"],
            rows["cop_margin"],
            rows["sliding_violations"],
            self.dt,
            impact is not None,
        )
        metrics = replace(metrics, liftoff_ground_impulse_ns=self.liftoff_impulse)
        self.liftoff_impulse = 0.0
        if impact is None:
            return metrics
        return replace(
            metrics,
            impact_energy_loss_j=impact.energy_loss,
            old_support_lifts_off=impact.old_support_lifts_off,
            residual_base_velocity=float(np.linalg.norm(impact.residual_foot_velocity[:2])),
        )

    def result(self, started: float, x_support: float) -> WalkResult:
        rows = self.recorder.arrays()
        completed = sum(1 for s in self.steps if s.touchdown)
        status, reason = self.status, self.reason
        if status == "ok" and self.contact_violation:
            assert self.worst_violation is not None
            status = "infeasible-contact"
            reason = (
                f"{self.infeasible_ticks} of {len(rows['t'])} ticks need a ground reaction the "
                f"ground cannot give; first: {self.contact_violation}; "
                f"worst: {self.worst_violation[1]}"
            )
        sim_time = float(len(rows["t"]) * self.dt)
        metrics = RunMetrics(
            status=status,
            reason=reason,
            steps=tuple(self.steps),
            steps_completed=completed,
            distance_m=float(x_support),
            sim_time_s=sim_time,
            wall_time_s=time.perf_counter() - started,
            min_normal_force_n=float(np.min(rows["wrench"][:, 1]))
            if len(rows["t"])
            else float("nan"),
            max_friction_ratio=float(np.max(rows["friction_ratio"]))
            if len(rows["t"])
            else float("nan"),
            min_cop_margin_m=float(np.min(rows["cop_margin"])) if len(rows["t"]) else float("nan"),
            contact_violation=self.contact_violation,
            infeasible_contact_ticks=self.infeasible_ticks,
            sliding_violation_ticks=int(np.count_nonzero(rows["sliding_violations"]))
            if len(rows["t"])
            else 0,
            control_ticks=len(rows["t"]),
        )
        trajectory = Trajectory(**rows) if self.config.record else None
        return WalkResult(metrics, trajectory, tuple(self.impacts))
