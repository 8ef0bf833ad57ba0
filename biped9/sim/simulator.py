"""The closed-loop walk: the gait scheduler around a zero-order-hold controller and the plant.

The controller sees the nominal phase model of its support foot (foot flat: 7 joints, the
support metatarsal's torque from `FlatFootSharing`; kick: 8 joints) at every control tick
(2 ms, `ControlTick`), and again at once after every impact (Section 3.2.4: the controller sees
the collision). The plant is the true robot on the ground (`biped9.hybrid`): integrated with
RK4 between ticks with the torque held, every contact point a unilateral contact with its own
touchdown and lift-off events, located inside the step. A step ends at the swing foot's first
touchdown: the landing impact and the support exchange (`hybrid.exchange`: nothing moves), and
the next step's reference starts there, at the event's time.

Failure is an answer: a scuff, a fall, a divergence or an energy balance that does not close
stops the run with that status, where and when; a contact the ground cannot hold is recorded
and, with contact="strict", stops it (`WalkLog`).

(Longer than most modules, ~400 lines, on purpose: `_Walk` is the scheduler's one loop, the
tick, the events inside it and the step's end, with the state they share; what it calls is in
`biped9.hybrid` and `biped9.sim.control_tick`.)
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from biped9 import native
from biped9.control.registry import make_controller
from biped9.errors import ParameterError
from biped9.gait.step_reference import StepReference
from biped9.gait.walking_reference import WalkingReference, cached_walking_reference
from biped9.hybrid.contacts import ContactSet, point_side, sole_height
from biped9.hybrid.energy import EnergyAudit, mechanical_energy
from biped9.hybrid.events import Guards, advance, guards, lift_off, settle, touch_down
from biped9.hybrid.exchange import exchange, joints
from biped9.hybrid.impact import ImpactResult
from biped9.hybrid.plant import Plant, PlantState, PlantStateError
from biped9.model.parameters import SIDES
from biped9.model.robot import Robot
from biped9.model.urdf import joint_names, other_side
from biped9.sim.config import WalkConfig
from biped9.sim.control_tick import ControlTick, phase_slice
from biped9.sim.metrics import RunMetrics
from biped9.sim.step_start import standing_pose
from biped9.sim.trajectory import Trajectory
from biped9.sim.walk_log import StepLog, WalkLog

#: Guards: the trunk pitch beyond which the robot has fallen [rad], the c.o.g. height below
#: which it has fallen [m], the joint rate beyond which it diverged [rad/s], checked every
#: FALL_CHECK_S [s].
TRUNK_LIMIT_RAD = 1.0
COM_HEIGHT_MIN_M = 0.55
RATE_LIMIT = 500.0
FALL_CHECK_S = 0.01
#: A joint turned further than this has folded its links through each other [rad] (the URDF's
#: limits; the plant does not enforce them): the walk has diverged.
JOINT_LIMIT_RAD = np.pi
#: The swing foot counts as lifted once its lowest point is this high [m]; a touchdown before
#: that is the foot still leaving the ground, one after it a landing (or a scuff).
LIFT_HEIGHT_M = 0.005
#: Time after the reference's touchdown by which the swing foot must have landed [s].
LANDING_GRACE_S = 1.0
#: Contact events in one control interval beyond which the contact modes chatter and the walk
#: ends "inconsistent" (a landing has fewer than 10; an endless cycle of touchdowns and
#: lift-offs, each a new tick at the impact, would never reach the next tick).
MAX_TICK_EVENTS = 50
#: The force (f_x, f_z) of a sole point off the ground (read-only: shared by every tick).
_NO_FORCE = np.zeros(2)
_NO_FORCE.flags.writeable = False


def divergence_py(
    v: np.ndarray, q: np.ndarray, j: np.ndarray, rate_limit: float, joint_limit: float
) -> int:
    """How a state diverged: 1 runaway or non-finite, 2 a joint folded, 0 not at all.

    1 if a rate of ``v`` is not within +-``rate_limit`` (a nan is not) or a coordinate of ``q``
    is not finite; else 2 if an angle of ``j`` is beyond +-``joint_limit`` (a nan is not); else
    0. The twin of the compiled ``biped9.sim._watch_kernel.divergence`` (`biped9.native`).
    """
    # on Python floats: a few numbers per substep cost less than numpy's reductions (a nan
    # rate fails its comparison, as a nan maximum did; a nan angle passes, as a nan max did)
    runaway = not all(abs(rate) <= rate_limit for rate in v.tolist())
    if runaway or not all(map(math.isfinite, q.tolist())):
        return 1
    return 2 if any(abs(angle) > joint_limit for angle in j.tolist()) else 0


_native = native.load("biped9.sim._watch_kernel")
# compiled: the walk checks every substep, and the twin's three passes over Python floats
# were most of `_Walk.watch`'s cost
_divergence = _native.divergence if _native else divergence_py


@dataclass(frozen=True)
class WalkResult:
    """A walk's metrics, its trajectory (None unless recorded), its impacts and contact events.

    Attributes:
        metrics: the `RunMetrics`.
        trajectory: the `Trajectory`, or None.
        impacts: every impact, in order.
        events: (t [s], kind, points) of every contact event, in order.
        end: where the next step would start, after the last step's exchange (None if a step
            failed): the state a return map reads.
    """

    metrics: RunMetrics
    trajectory: Trajectory | None
    impacts: tuple[ImpactResult, ...] = field(default=())
    events: tuple[tuple[float, str, tuple[str, ...]], ...] = field(default=())
    end: StepStart | None = None


@dataclass(frozen=True, eq=False)
class StepStart:
    """Where a step of the walk starts: just after the last touchdown's exchange.

    Attributes:
        index: the step's index in the walk (0-based; its reference is
            `WalkingReference.step` of it, so the support alternates with its parity).
        support: the step's support foot.
        state: the plant's state, just after the exchange.
    """

    index: int
    support: str
    state: PlantState


def walk(
    config: WalkConfig | None = None,
    progress: Callable[[float], None] | None = None,
    *,
    start: StepStart | None = None,
    reference: WalkingReference | None = None,
) -> WalkResult:
    """Walk the robot under closed-loop control (a pure function of its arguments).

    Args:
        config: the walk (default: `WalkConfig()`, 5 steps of the nominal robot under SMC).
        progress: called once per control tick with the simulated time so far [s] (a progress
            bar); it does not change the walk.
        start: walk ``config.steps`` steps from this post-touchdown state, at time 0 (a return
            map's step, `biped9.stability`), instead of from standing upright.
        reference: the nominal references to track, prepared once for many walks
            (`walking_reference`); default: `walking_reference` of ``config``, from the
            process's cache.

    Returns:
        the `WalkResult`; its ``metrics.status`` is "ok" only if the robot walked every step
        with contacts the ground can hold and an energy balance that closes.

    Raises:
        ParameterError: if ``reference`` was built for another walking pattern, nominal robot
            or impact map than ``config``'s, or does not start on the left foot.
    """
    config = config if config is not None else WalkConfig()
    started = time.perf_counter()
    nominal, true = Robot(config.controller_params), Robot(config.plant_params)
    reference = checked_reference(config, reference)
    return _Walk(config, nominal, true, reference, progress).run(started, start)


def _tracked(phase: str, held: bool) -> np.ndarray:
    """(8,) the joints a tick tracks (read-only): its phase's, less a support foot not held."""
    tracked = np.zeros(8, dtype=bool)
    tracked[phase_slice(phase)] = True
    tracked[:2] &= held  # a support foot the ground does not hold is not tracked
    tracked.flags.writeable = False  # shared by the ticks' rows
    return tracked


def walking_reference(config: WalkConfig) -> WalkingReference:
    """The nominal references a walk of ``config`` tracks (`cached_walking_reference`).

    Those of its controller's robot, walking pattern and impact map, first support left.
    """
    return cached_walking_reference(config.controller_params, config.pattern, "left", config.impact)


def checked_reference(config: WalkConfig, reference: WalkingReference | None) -> WalkingReference:
    """``reference`` if it fits ``config`` (pattern, robot, impact map, left first), else an error.

    None gives `walking_reference` of ``config``.
    """
    if reference is None:
        return walking_reference(config)
    if reference.pattern != config.pattern:
        raise ParameterError(
            f"the references were built for another walking pattern ({reference.pattern}) "
            f"than the walk's ({config.pattern})"
        )
    if reference.first.support != "left":
        raise ParameterError(
            f"a walk starts on the left foot; the references start on {reference.first.support}"
        )
    if reference.params != config.controller_params:
        raise ParameterError(
            "the references were built for another nominal robot than the walk's controller's "
            "(config.nominal_params)"
        )
    if reference.impact_mode != config.impact:
        raise ParameterError(
            f"the references anticipate the {reference.impact_mode!r} impact map; the walk's "
            f"is {config.impact!r}"
        )
    return reference


class _Walk:
    """The mutable state of one walk (kept off the models, per STYLE)."""

    def __init__(
        self,
        config: WalkConfig,
        nominal: Robot,
        true: Robot,
        reference: WalkingReference,
        progress: Callable[[float], None] | None = None,
    ) -> None:
        self.config, self.true, self.reference = config, true, reference
        self.progress = progress
        self.dt = config.dt_control
        self.h = config.dt_control / config.substeps
        self.plant = Plant(true)
        self.world_air = true.model("left", "air")
        controller = make_controller(config.controller, config.settings)
        self.control = ControlTick(config, nominal, true, controller, LANDING_GRACE_S)
        self.log = WalkLog(
            self.world_air, config.friction, config.contact == "strict", config.record
        )
        # per tick, looked up, not built: the support sole's points and the tracked joints
        self.sole_points = {side: tuple(f"{side}_{p}" for p in "AMB") for side in SIDES}
        self.tracked = {
            (phase, held): _tracked(phase, held)
            for phase in ("foot_flat", "kick")
            for held in (True, False)
        }

    def run(self, started: float, start: StepStart | None = None) -> WalkResult:
        support, first = "left", 0
        j, jd = self.reference.start_state(0)
        j = standing_pose(self.true, support, j)
        lowest = sole_height(self.true.model(support, "kick"), j, other_side(support))
        state = None
        if start is not None:
            support, first, state = start.support, start.index, start.state
        elif lowest < 0.0:
            self.log.fail(
                "scuffed",
                f"step 1: the true robot cannot stand in the start pose: its swing sole is "
                f"{-lowest * 1000:.0f} mm in the ground however its swing leg bends",
            )
        else:
            q_air = np.concatenate((np.zeros(3), j))
            v_air = np.concatenate((np.zeros(3), jd))
            mode = self.plant.mode_for(ContactSet.flat(support), (support,), q_air, support)
            state = self.plant.from_air(mode, q_air, v_air, support)
        t, end = 0.0, None
        for index in range(first, first + (self.config.steps if state is not None else 0)):
            assert state is not None
            try:
                outcome = self.run_step(index, self.reference.step(index), support, t, state)
            except (
                PlantStateError
            ) as error:  # a bug of the hybrid bookkeeping: say so, do not crash
                self.log.fail(
                    "inconsistent", f"step {index + 1}: the plant refused a state: {error}"
                )
                outcome = None
            if outcome is None:
                end = None
                break
            support, t, state = outcome
            end = StepStart(index + 1, support, state)
        distance = self.plant.to_air(state, support)[0][0] if state is not None else 0.0
        metrics, trajectory = self.log.result(started, float(distance))
        impacts, events = tuple(self.log.impacts), tuple(self.log.events)
        return WalkResult(metrics, trajectory, impacts, events, end)

    def energy(self, state: PlantState) -> float:
        return mechanical_energy(self.world_air, *self.plant.to_air(state, "left"))

    def run_step(
        self, index: int, step_ref: StepReference, support: str, t0: float, state: PlantState
    ) -> tuple[str, float, PlantState] | None:
        """Walk one step from ``t0``; the next step's (support, start time, state), or None.

        The step ends at the swing foot's first touchdown (the paper's exchange, Section
        3.2.3). A foot lands the way its geometry says (toe or heel first, or flat) and turns
        until it lies flat; its contacts stick from the first (eq. 4 stops the toe in x and
        z), and the old support, until it lifts, is frictionless
        (`hybrid.contacts.constraint_rows`). Every impact re-bases the reference on the
        measured state (`Recovery`).
        """
        log, control = self.log, self.control
        swing = other_side(support)
        toe_tip = float(self.true.foot(support).B[0])
        step = StepLog(index, support, t0, len(log.recorder), EnergyAudit(self.energy(state)))
        phase = "foot_flat"
        recovery = control.rebase(step_ref, 0.0, t0, *self.seen(state, support, phase)[1:])
        flat_seen = state.mode.contacts.is_flat(support)
        lifted = False
        measured: Guards | None = None  # the contact forces under the last tick's torques
        control.sharing.reset()
        control.leveling.reset(t0)
        t, k = t0, 0  # the tick's time; the next regular tick is t0 + (k + 1) dt
        tick_events = 0  # contact events since the last regular tick
        last_fall_check = -np.inf
        while log.ok:
            if self.progress is not None:
                self.progress(t)
            if t - t0 >= step_ref.duration + LANDING_GRACE_S:
                log.fail("fell", f"step {index + 1}: no touchdown by t={t:.3f} s")
                break
            j, jd = joints(self.plant, state, support)
            contacts = state.mode.contacts
            flat_seen = flat_seen or contacts.is_flat(support)
            heel_up = flat_seen and f"{support}_A" not in contacts
            if phase == "foot_flat" and control.kick_now(step_ref, t - t0, support, j, heel_up):
                phase = "kick"
            sole = None
            if measured is not None:
                forces, points = measured.forces, self.sole_points[support]
                sole = np.array([forces.get(p, _NO_FORCE) for p in points])
            held, j_seen, jd_seen = self.seen(state, support, phase, (j, jd))
            tau, violations, ref_j, ref_jd = control.torques(
                t,
                step_ref,
                t - t0,
                recovery,
                phase,
                j_seen,
                jd_seen,
                sole,
                held,
                not contacts.on(swing),
            )
            g: Guards | None = guards(self.plant, state, tau, support, measured)
            assert g is not None
            j_now = j  # the joints the torque starts to work from
            if min(g.loads.values(), default=1.0) <= 0.0:
                # a new torque can pull where the last one pushed: those points leave at once
                log.events.append((t, "liftoff", tuple(p for p, f in g.loads.items() if f <= 0)))
                state = settle(self.plant, state, tau, support)
                g = guards(self.plant, state, tau, support)
                j_now = joints(self.plant, state, support)[0]
            world = self.plant.to_air(state, "left")
            log.tick(
                t, step, phase, state, world, (j, jd), (ref_j, ref_jd), tau,
                self.tracked[phase, held], g, violations, control.filter_change,
                mechanical_energy(self.world_air, *world),
            )  # fmt: skip
            tick_state, tick_guards, tick_t = state, g, t
            if t - last_fall_check >= FALL_CHECK_S - 1e-12:
                last_fall_check = t
                if fallen := self.fallen(world[0]):
                    log.fail("fell", f"step {index + 1}: {fallen} at t={t:.3f} s")
            if not log.ok:
                break
            # integrate to the next regular tick with the torque held, event by event; an impact
            # ends the tick early (the controller sees the collision at once, Section 3.2.4)
            t_next = t0 + (k + 1) * self.dt
            impact_now = False
            while t < t_next - 1e-12 and log.ok and not impact_now:
                new, event, done, g = advance(
                    self.plant, state, tau, support, min(self.h, t_next - t), g
                )
                j_new = joints(self.plant, new, support)[0]
                step.audit.add_work(tau, j_new - j_now)
                state, t, j_now = new, t + done, j_new
                self.watch(index, state, j_now, support, g, t)
                if event is None or not log.ok:
                    continue
                log.events.append((t, event.kind, event.points))
                tick_events += 1
                if tick_events > MAX_TICK_EVENTS:
                    log.fail(
                        "inconsistent",
                        f"step {index + 1}: {tick_events} contact events within the control "
                        f"interval at t={t:.6f} s (the contact modes chatter)",
                    )
                    break
                g = None  # the state changes below
                if event.kind == "liftoff":
                    state = lift_off(self.plant, state, event.points[0], tau, support)
                    j_now = joints(self.plant, state, support)[0]  # a mode change's snap moves it
                    log.moved(state)
                    continue
                landing = lifted and any(point_side(p) == swing for p in event.points)
                if landing and self.step_length(state, support) <= toe_tip:
                    log.fail(
                        "scuffed",
                        f"step {index + 1}: swing foot hit the ground "
                        f"{self.step_length(state, support):.3f} m from the support M, behind "
                        f"its toe, t={t:.3f} s",
                    )
                    break
                if landing:  # the exchange: the next step's first tick is at this instant
                    state, impact = exchange(
                        self.plant, state, event.points, swing, self.config.impact
                    )
                    log.impact(step, impact, state)
                    step.landing, step.t_end = impact, t
                    log.finish_step(step, self.energy(state))
                    return (swing, t, state) if log.ok else None  # its audit may fail
                state, impact = touch_down(self.plant, state, event.points, self.config.impact)
                log.impact(step, impact, state)
                state = settle(self.plant, state, tau, support)
                recovery = control.rebase(
                    step_ref, t - t0, t, *self.seen(state, support, phase)[1:]
                )
                impact_now = True
            if not log.ok:
                break
            if impact_now:  # a tick that an impact cut short is part of the impact
                log.cut_short()
            else:
                log.check_contact(step, phase, flat_seen, tick_state, tick_guards, tick_t)
                k += 1
                tick_events = 0
                t = t_next  # exact grid time (the substeps add up to it within rounding)
            measured = g if g is not None else guards(self.plant, state, tau, support)
            lifted = lifted or self.swing_height(state, swing) > LIFT_HEIGHT_M
        step.t_end = t
        log.finish_step(step, self.energy(state))
        return None

    def seen(
        self,
        state: PlantState,
        support: str,
        phase: str,
        measured: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> tuple[bool, np.ndarray, np.ndarray]:
        """Whether the ground holds the support foot, and the angles and rates the controller sees.

        The ground holds the segment the phase's model fixes: the whole sole in foot flat, the
        toe segment in the kick. The angles and rates are `ControlTick.view`'s, from
        ``measured`` (the state's `joints` in the ``support`` chain, if the caller has them).
        """
        contacts = state.mode.contacts
        held = contacts.is_flat(support) if phase == "foot_flat" else contacts.holds_toe(support)
        j, jd = measured if measured is not None else joints(self.plant, state, support)
        trunk = (0.0, 0.0)  # `ControlTick.view` reads the trunk only for a foot not held
        if not held:  # a kinematics pass per tick saved while it is held (most ticks)
            world = self.plant.to_air(state, "left")
            pose, velocity = self.world_air.frame_state(*world, "trunk")
            trunk = (float(pose[2]), float(velocity[2]))
        return (held, *self.control.view(support, held, j, jd, trunk))

    # --- what the walk watches -------------------------------------------------------------------
    def swing_height(self, state: PlantState, swing: str) -> float:
        """Height of the swing sole's lowest point [m] (0 while a point is on the ground)."""
        if state.mode.contacts.on(swing):
            return 0.0
        return sole_height(self.world_air, self.plant.to_air(state, "left")[0], swing)

    def step_length(self, state: PlantState, support: str) -> float:
        """X of the swing M from the support M [m]."""
        q_air = self.plant.to_air(state, "left")[0]
        swing = other_side(support)
        return float(
            self.world_air.frame_position(q_air, f"{swing}_M")[0]
            - self.world_air.frame_position(q_air, f"{support}_M")[0]
        )

    def watch(
        self, index: int, state: PlantState, j: np.ndarray, support: str, g: Guards, t: float
    ) -> None:
        """Divergence, and how deep any point went below the ground (its guards' heights).

        ``j`` is the state's joint angles in the ``support`` chain.
        """
        diverged = _divergence(state.v, state.q, j, RATE_LIMIT, JOINT_LIMIT_RAD)
        if diverged == 1:
            self.log.fail(
                "diverged", f"step {index + 1}: non-finite or runaway state at t={t:.3f} s"
            )
            return
        if diverged == 2:
            angles = [abs(angle) for angle in j.tolist()]
            turned = angles.index(max(angles))
            self.log.fail(
                "diverged",
                f"step {index + 1}: the {joint_names(support)[turned]} joint turned to "
                f"{j[turned]:+.2f} rad at t={t:.3f} s, beyond +-pi (its links folded)",
            )
            return
        self.log.depth(max(-min(g.heights.values(), default=0.0), self.plant.row_residual(state)))

    def fallen(self, q_world: np.ndarray) -> str:
        """Why the robot has fallen ("" if it has not): the trunk's pitch, the c.o.g.'s height."""
        trunk = float(self.world_air.frame_pitch(q_world, "trunk_top"))
        if abs(trunk) > TRUNK_LIMIT_RAD:
            return f"trunk pitched {trunk:+.2f} rad"
        com_z = self.world_air.center_of_mass(q_world)[1]
        if com_z < COM_HEIGHT_MIN_M:
            return f"c.o.g. down to {com_z:.2f} m"
        return ""
