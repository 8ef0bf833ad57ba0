"""Synthesis of a dynamically feasible step: the support ankle and the kick follow the dynamics.

The paper's rules fix the shape of the gait; they do not make it feasible on a foot of 0.21 m.
At touchdown the c.o.g. is ~0.3 m ahead of the support metatarsal joint M, the toe reaches only
0.108 m ahead of M, so a kick curve drawn by hand puts the centre of pressure (CoP) far outside
the foot (see docs/gait.md for the numbers). Here the two support coordinates that carry the
whole robot are integrated from the nominal dynamics instead:

- foot flat: the support ankle follows a small forward lean (``ankle_lean``) that brings the
  c.o.g. ahead of M before the heel rises, with the CoP clamped inside [A, B] shrunk by a margin;
- kick: the support metatarsal follows the kick curve (heel rising to the solved touchdown angle
  with the touchdown rate), with the CoP clamped inside [M, B] shrunk by a margin: when the curve
  asks for more than the toe can give, the robot falls forward as the dynamics say (the paper's
  "ballistic" walking, Section 2).

Every other task angle is a designed C2 curve (`step_reference.build_step`, from the step's
`StepPlan`). The integration is
the walk's own RK4 at ``dt`` on the two free coordinates (`hybrid.integrator`), the touchdown is
located by its event locator on the swing sole's height (`hybrid.contacts.sole_height`), and the
result is sampled into C2 quintic splines, so the references keep exact first and second
derivatives. The CoP of a fixed-base motion is affine in the free coordinate's acceleration
(the ground wrench is the air model's RNEA at the root), so clamping the CoP gives that
acceleration in closed form.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from biped9.errors import Biped9Error
from biped9.gait.curves import Knot, QuinticSpline
from biped9.gait.pattern import GaitPattern
from biped9.gait.step_reference import (
    TASK_TO_JOINTS,
    StepPlan,
    StepReference,
    build_step,
    task_from_joints,
)
from biped9.hybrid.contacts import sole_height
from biped9.hybrid.ground_reaction import GroundReactionModel, SupportInterval, support_interval
from biped9.hybrid.integrator import locate_event, rk4_step
from biped9.model.phase_model import PhaseModel
from biped9.model.robot import Robot
from biped9.model.urdf import other_side

#: The free coordinates: the support metatarsal (the kick) and the support ankle (task angles).
KICK, ANKLE = 0, 1
GRAVITY = 9.81
#: Touchdown comes at most this long after the planned step duration [s].
LATE_TOUCHDOWN_S = 1.0


def acceleration_for_cop(base: np.ndarray, per_unit: np.ndarray, cop: float) -> float:
    """The free coordinate's acceleration that puts the CoP at ``cop`` (x from M) [rad/s^2].

    The CoP is -M_y / F_z with (F_z, M_y) affine in the acceleration a:
    -(M0 + a M1) = cop (F0 + a F1)  ->  a = -(M0 + cop F0) / (M1 + cop F1).

    Args:
        base: (3,) the ground wrench (F_x, F_z, M_y) with the free coordinate not accelerating.
        per_unit: (3,) its change per unit acceleration of the free coordinate.
        cop: where the CoP is to be [m].
    """
    F0, M0 = base[1], base[2]
    F1, M1 = per_unit[1], per_unit[2]
    return float(-(M0 + cop * F0) / (M1 + cop * F1))


@dataclass(frozen=True)
class StepDynamics:
    """The nominal dynamics of one step's two free coordinates, with the other curves designed.

    Attributes:
        curves: the designed task curves (`build_step`), step-local time.
        ground: the support foot's ground reaction model.
        kick_model: the support-rooted kick model (for the swing sole's height).
        swing: the swing foot.
        flat: where the CoP may be with the foot flat (the support shrunk by the margin).
        kick: where it may be in the kick.
        kick_cop: where the kick puts the CoP, x from M [m].
        pattern: the walking pattern.
    """

    curves: tuple[QuinticSpline, ...]
    ground: GroundReactionModel
    kick_model: PhaseModel
    swing: str
    flat: SupportInterval
    kick: SupportInterval
    kick_cop: float
    pattern: GaitPattern
    # the designed curves' values at the last few times (`_designed`)
    _designed_at: dict[float, list[tuple[float, float, float]]] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )

    @classmethod
    def of(cls, robot: Robot, pattern: GaitPattern, designed: StepReference) -> StepDynamics:
        """The dynamics of the designed step ``designed`` on ``robot``."""
        support = designed.support
        margin = pattern.cop_margin
        return cls(
            curves=designed.curves,
            ground=GroundReactionModel(robot, support),
            kick_model=robot.model(support, "kick"),
            swing=other_side(support),
            flat=support_interval(robot, support, "foot_flat").shrunk(margin),
            kick=support_interval(robot, support, "kick").shrunk(margin),
            kick_cop=pattern.kick_cop * float(robot.foot(support).B[0]),
            pattern=pattern,
        )

    def task(
        self, t: float, q: np.ndarray, v: np.ndarray, ankle_kick: QuinticSpline | None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Task angles, rates and accelerations at ``t`` with the free coordinates (q, v).

        In the kick (``ankle_kick`` given) the ankle follows that curve; the free coordinate's
        acceleration is left at 0 (`acceleration` fills it).
        """
        task, task_d, task_dd = (
            np.array(column) for column in zip(*self._designed(t), strict=True)
        )
        task[KICK], task[ANKLE], task_d[KICK], task_d[ANKLE] = q[0], q[1], v[0], v[1]
        if ankle_kick is None:  # foot flat: the metatarsal is locked, the ankle is free
            task_dd[KICK] = task_dd[ANKLE] = 0.0
        else:  # kick: the toe joint turns, the ankle returns to 90 deg
            task[ANKLE], task_d[ANKLE], task_dd[ANKLE] = ankle_kick.values(t)
            task_dd[KICK] = 0.0
        return task, task_d, task_dd

    def _designed(self, t: float) -> list[tuple[float, float, float]]:
        """Each task curve's (angle, rate, acceleration) at ``t``; zeros for the free two.

        The free coordinates' come from the state (`task`). Kept for the last few times: RK4's
        two middle stages share a time, and its last stage's is the next step's first.
        """
        values = self._designed_at.get(t)
        if values is None:
            if len(self._designed_at) >= 4:
                self._designed_at.clear()
            values = self._designed_at[t] = [
                (0.0, 0.0, 0.0) if k in (KICK, ANKLE) else curve.values(t)
                for k, curve in enumerate(self.curves)
            ]
        return values

    def capture_point_cop(self, j: np.ndarray, jd: np.ndarray) -> float:
        """The CoP that brings the c.o.g.'s capture point to rest ``com_lead`` ahead of M [m]."""
        (x, z), (xd, _) = self.ground.center_of_mass(j, jd)
        xi = x + xd / np.sqrt(GRAVITY / z)
        return xi + self.pattern.capture_gain * (xi - self.pattern.com_lead)

    def acceleration(
        self, t: float, q: np.ndarray, v: np.ndarray, ankle_kick: QuinticSpline | None
    ) -> np.ndarray:
        """(kick'', ankle'') [rad/s^2]: the free coordinate's puts the CoP where the phase says."""
        task, task_d, task_dd = self.task(t, q, v, ankle_kick)
        free = ANKLE if ankle_kick is None else KICK
        interval = self.flat if ankle_kick is None else self.kick
        j, jd = TASK_TO_JOINTS @ task, TASK_TO_JOINTS @ task_d
        base = self.ground.wrench(j, jd, TASK_TO_JOINTS @ task_dd)
        per_unit = self.ground.wrench_per_acceleration(j, TASK_TO_JOINTS[:, free])
        cop = self.kick_cop if ankle_kick is not None else self.capture_point_cop(j, jd)
        # clamped on Python floats (np.clip of one number costs more than the rest of the line)
        a_free = acceleration_for_cop(
            base, per_unit, min(max(float(cop), interval.low), interval.high)
        )
        if ankle_kick is None:
            return np.array([0.0, a_free])
        return np.array([a_free, task_dd[ANKLE]])

    def swing_height(self, t: float, q: np.ndarray, ankle_kick: QuinticSpline | None) -> float:
        """Height of the swing sole's lowest point [m]."""
        task = self.task(t, q, np.zeros(2), ankle_kick)[0]
        return sole_height(self.kick_model, TASK_TO_JOINTS @ task, self.swing)


def synthesize_step(
    robot: Robot, pattern: GaitPattern, plan: StepPlan, dt: float = 0.002
) -> StepReference:
    """The references of one step with the support ankle and the kick integrated (module doc).

    The designed curves (`build_step`), the free coordinates integrated along them to the
    touchdown (`integrate_to_touchdown`), and those samples as the kick's and the ankle's curves
    (`with_integrated_curves`).

    Args:
        robot: the nominal robot (the references are the controller's knowledge).
        pattern: the walking pattern.
        plan: the step's support, start time and state, touchdown pose, and its planned
            duration (the designed curves are timed on it); touchdown comes when the swing sole
            reaches the ground, at most `LATE_TOUCHDOWN_S` later.
        dt: integration and sampling step [s].

    Returns:
        the `StepReference`, whose ``duration`` is the synthesized touchdown time.

    Raises:
        Biped9Error: if the swing sole does not reach the ground within `LATE_TOUCHDOWN_S` of
            the plan, or the c.o.g. is not ahead of M when the heel should rise.
    """
    designed = build_step(plan, pattern)
    dynamics = StepDynamics.of(robot, pattern, designed)
    samples = integrate_to_touchdown(dynamics, plan, designed.kick_start - plan.t_start, dt)
    return with_integrated_curves(designed, samples)


#: One sample of the integrated coordinates: (t, (kick, ankle), their rates, accelerations).
Sample = tuple[float, np.ndarray, np.ndarray, np.ndarray]


def free_start(plan: StepPlan) -> tuple[np.ndarray, np.ndarray]:
    """The free coordinates (kick, ankle) [rad] and their rates [rad/s] at the plan's start."""
    task, rate = task_from_joints(plan.start_joints), task_from_joints(plan.start_rates)
    return np.array([task[KICK], task[ANKLE]]), np.array([rate[KICK], rate[ANKLE]])


def with_integrated_curves(designed: StepReference, samples: list[Sample]) -> StepReference:
    """``designed`` with the kick's and the ankle's curves through ``samples``, to the last one.

    Every sample is a knot of both curves (its angle, rate and acceleration), so the references
    keep the integration's exact first and second derivatives; the step ends at the last
    sample's time (the touchdown).
    """
    curves = list(designed.curves)
    for index in (KICK, ANKLE):
        curves[index] = QuinticSpline(
            [
                Knot(s, float(qs[index]), float(vs[index]), float(a[index]))
                for s, qs, vs, a in samples
            ]
        )
    return StepReference(
        designed.support, designed.t_start, samples[-1][0], designed.kick_start, tuple(curves)
    )


def integrate_to_touchdown(
    dynamics: StepDynamics, plan: StepPlan, t_kick: float, dt: float
) -> list[Sample]:
    """The free coordinates (kick, ankle) integrated by RK4 from the step's start to touchdown.

    The heel rises at ``t_kick`` (step-local [s], `_start_kick`); the samples are ``dt`` apart
    in step-local time, and the last is the touchdown, located inside its step
    (`integrator.locate_event`) so the step's end does not jump with the grid.

    Raises:
        Biped9Error: no touchdown within `LATE_TOUCHDOWN_S` of the plan's duration, or a kick
            that cannot start.
    """
    q, v = free_start(plan)
    end_task = task_from_joints(plan.touchdown_joints)
    samples: list[Sample] = []
    ankle_kick: QuinticSpline | None = None
    t, t_limit = 0.0, plan.duration + LATE_TOUCHDOWN_S
    while t < t_limit:
        if ankle_kick is None and t >= t_kick - 1e-12:
            ankle_kick = _start_kick(dynamics, t, q, v, float(end_task[ANKLE]), plan, t_limit)
        acceleration = _phase_acceleration(dynamics, ankle_kick)
        a = acceleration(t, q, v)
        samples.append((t, q.copy(), v.copy(), a))
        q_next, v_next = rk4_step(acceleration, t, q, v, dt, a)  # the sample's a: RK4's first stage
        if (
            ankle_kick is not None
            and q_next[KICK] > 0.5 * end_task[KICK]
            and dynamics.swing_height(t + dt, q_next, ankle_kick) <= 0.0
        ):
            t, q, v = _touchdown(dynamics, ankle_kick, t, q, v, dt)
            samples.append((t, q.copy(), v.copy(), acceleration(t, q, v)))
            return samples
        q, v, t = q_next, v_next, t + dt
    raise Biped9Error(
        f"the swing foot did not reach the ground by t={plan.t_start + t_limit:.2f} s "
        f"(planned touchdown {plan.t_start + plan.duration:.2f} s)"
    )


def _phase_acceleration(
    dynamics: StepDynamics, ankle_kick: QuinticSpline | None
) -> Callable[[float, np.ndarray, np.ndarray], np.ndarray]:
    """(t, q, v) -> (kick'', ankle'') in the phase ``ankle_kick`` says (None: foot flat)."""
    return functools.partial(dynamics.acceleration, ankle_kick=ankle_kick)


def _start_kick(
    dynamics: StepDynamics,
    t: float,
    q: np.ndarray,
    v: np.ndarray,
    end_ankle: float,
    plan: StepPlan,
    t_limit: float,
) -> QuinticSpline:
    """The kick's ankle curve from ``t`` to ``end_ankle``, if the heel can rise there.

    The heel rises: the ankle returns to 90 deg within the pattern's ``ankle_return_time``.

    Raises:
        Biped9Error: with the CoP on the toe the heel would be pushed down.
    """
    a_now = dynamics.acceleration(t, q, v, None)[ANKLE]
    t_back = t + dynamics.pattern.ankle_return_time
    ankle_kick = QuinticSpline(
        [Knot(t, q[ANKLE], v[ANKLE], a_now), Knot(t_back, end_ankle), Knot(t_limit, end_ankle)]
    )
    if dynamics.acceleration(t, q, v, ankle_kick)[KICK] < 0.0:
        raise Biped9Error(
            f"the kick cannot start at t={plan.t_start + t:.3f} s: with the CoP on the toe the "
            "heel would be pushed down (the c.o.g. is not ahead of M); raise com_lead"
        )
    return ankle_kick


def _touchdown(
    dynamics: StepDynamics,
    ankle_kick: QuinticSpline,
    t: float,
    q: np.ndarray,
    v: np.ndarray,
    dt: float,
) -> tuple[float, np.ndarray, np.ndarray]:
    """(t, q, v) where the swing sole reaches the ground inside the kick's step from (t, q, v)."""
    acceleration = _phase_acceleration(dynamics, ankle_kick)

    def advance(s: float) -> tuple[float, np.ndarray, np.ndarray]:
        return (t + s, *rk4_step(acceleration, t, q, v, s))

    def height(state: tuple[float, np.ndarray, np.ndarray]) -> float:
        return dynamics.swing_height(state[0], state[1], ankle_kick)

    return locate_event(advance, height, dt)[1]
