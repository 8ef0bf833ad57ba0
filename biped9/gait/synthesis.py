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

Every other task angle is a designed C2 curve (`step_reference.build_step`). The integration is
RK4 at ``dt`` on the two free coordinates, and the result is sampled into C2 quintic splines, so
the references keep exact first and second derivatives. The CoP of a fixed-base motion is affine
in the free coordinate's acceleration (the ground wrench is the air model's RNEA at the root), so
clamping the CoP gives that acceleration in closed form.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biped9.dynamics.ground_reaction import GroundReactionModel
from biped9.errors import Biped9Error
from biped9.gait.curves import Knot, QuinticSpline
from biped9.gait.pattern import GaitPattern
from biped9.gait.step_reference import TASK_TO_JOINTS, StepReference, build_step, task_from_joints
from biped9.model.robot import Robot
from biped9.model.urdf import other_side

KICK, ANKLE = 0, 1
GRAVITY = 9.81


@dataclass(frozen=True)
class SupportInterval:
    """Where the CoP may be, relative to the support M along x [m], for one phase."""

    low: float
    high: float


def _support_intervals(robot: Robot, support: str, margin: float) -> dict[str, SupportInterval]:
    foot = robot.foot(support)
    A, B = float(foot.A[0]), float(foot.B[0])
    flat_margin, kick_margin = margin * (B - A), margin * B
    return {
        "foot_flat": SupportInterval(A + flat_margin, B - flat_margin),
        "kick": SupportInterval(kick_margin, B - kick_margin),
    }


def _acceleration_for_cop(base: np.ndarray, per_unit: np.ndarray, cop: float) -> float:
    """The free coordinate's acceleration that puts the CoP at ``cop`` (x from M) [rad/s^2].

    The CoP is -M_y / F_z with (F_z, M_y) affine in the acceleration a:
    -(M0 + a M1) = cop (F0 + a F1)  ->  a = -(M0 + cop F0) / (M1 + cop F1).
    """
    F0, M0 = base[1], base[2]
    F1, M1 = per_unit[1], per_unit[2]
    return float(-(M0 + cop * F0) / (M1 + cop * F1))


def synthesize_step(
    robot: Robot,
    pattern: GaitPattern,
    support: str,
    t_start: float,
    duration: float,
    start_joints: np.ndarray,
    start_rates: np.ndarray,
    touchdown_joints: np.ndarray,
    first_step: bool,
    dt: float = 0.002,
) -> StepReference:
    """The references of one step with the support ankle and the kick integrated (module doc).

    Args:
        robot: the nominal robot (the references are the controller's knowledge).
        pattern: the walking pattern.
        support: the support foot.
        t_start: absolute start time [s].
        duration: the planned duration [s] (the designed curves are timed on it); touchdown
            comes when the swing sole reaches the ground, at most 1 s later.
        start_joints: (8,) start pose.
        start_rates: (8,) start rates (the nominal post-impact rates, or zero from upright).
        touchdown_joints: (8,) the solved touchdown pose.
        first_step: whether this is the step from upright.
        dt: integration and sampling step [s].

    Returns:
        the `StepReference`, whose ``duration`` is the synthesized touchdown time.

    Raises:
        Biped9Error: if the swing sole does not reach the ground within 1 s of the plan, or the
            c.o.g. is not ahead of M when the heel should rise.
    """
    designed = build_step(
        support, t_start, duration, start_joints, start_rates, touchdown_joints, pattern, first_step
    )
    curves = list(designed.curves)
    intervals = _support_intervals(robot, support, pattern.cop_margin)
    ground = GroundReactionModel(robot, support)
    kick_model = robot.model(support, "kick")
    swing = other_side(support)
    t_kick = designed.kick_start - t_start
    end_task = task_from_joints(touchdown_joints)
    # the kick's CoP: this far along the toe from M, margin for model error on both sides
    kick_cop = pattern.kick_cop * float(robot.foot(support).B[0])

    def driven(t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        values = [curve(t) for curve in curves]
        return tuple(np.array([v[k] for v in values], dtype=float) for k in range(3))  # type: ignore[return-value]

    def capture_point_cop(j: np.ndarray, jd: np.ndarray) -> float:
        """CoP that brings the c.o.g.'s capture point to rest ``com_lead`` ahead of M."""
        (x, z), (xd, _) = ground.center_of_mass(j, jd)
        xi = x + xd / np.sqrt(GRAVITY / z)
        return xi + pattern.capture_gain * (xi - pattern.com_lead)

    def free_acceleration(t: float, x: np.ndarray, ankle_kick: QuinticSpline | None) -> np.ndarray:
        """X = (kick, ankle, kick', ankle'); returns (kick'', ankle'')."""
        task, task_d, task_dd = driven(t)
        task[KICK], task[ANKLE], task_d[KICK], task_d[ANKLE] = x
        if ankle_kick is None:  # foot flat: the metatarsal is locked, the ankle is free
            free, interval = ANKLE, intervals["foot_flat"]
            task_dd[KICK] = 0.0
        else:  # kick: the toe joint falls as if unpowered, the ankle returns to 90 deg
            free, interval = KICK, intervals["kick"]
            task[ANKLE], task_d[ANKLE], task_dd[ANKLE] = (float(v) for v in ankle_kick(t))
        task_dd[free] = 0.0
        j, jd = TASK_TO_JOINTS @ task, TASK_TO_JOINTS @ task_d
        base = ground.wrench(j, jd, TASK_TO_JOINTS @ task_dd)
        per_unit = ground.wrench_per_acceleration(j, TASK_TO_JOINTS[:, free])
        cop = kick_cop if ankle_kick is not None else capture_point_cop(j, jd)
        a_free = _acceleration_for_cop(
            base, per_unit, float(np.clip(cop, interval.low, interval.high))
        )
        return (
            np.array([a_free, task_dd[ANKLE]])
            if ankle_kick is not None
            else np.array([0.0, a_free])
        )

    def sole_height(t: float, x: np.ndarray, ankle_kick: QuinticSpline | None) -> float:
        task = driven(t)[0]
        task[KICK] = x[0]
        task[ANKLE] = x[1] if ankle_kick is None else float(ankle_kick(t)[0])
        j = TASK_TO_JOINTS @ task
        return min(kick_model.frame_position(j, f"{swing}_{p}")[1] for p in ("A", "B"))

    def rk4(
        t: float, x: np.ndarray, acc: np.ndarray, h: float, ankle_kick: QuinticSpline | None
    ) -> np.ndarray:
        """One RK4 step of the free coordinates (kick, ankle, their rates) over h."""
        k1 = np.concatenate((x[2:], acc))
        x2 = x + 0.5 * h * k1
        k2 = np.concatenate((x2[2:], free_acceleration(t + 0.5 * h, x2, ankle_kick)))
        x3 = x + 0.5 * h * k2
        k3 = np.concatenate((x3[2:], free_acceleration(t + 0.5 * h, x3, ankle_kick)))
        x4 = x + h * k3
        k4 = np.concatenate((x4[2:], free_acceleration(t + h, x4, ankle_kick)))
        return x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)

    start_task, rate_task = task_from_joints(start_joints), task_from_joints(start_rates)
    x = np.array([start_task[KICK], start_task[ANKLE], rate_task[KICK], rate_task[ANKLE]])
    samples: list[tuple[float, np.ndarray, np.ndarray]] = []
    ankle_kick: QuinticSpline | None = None
    t, t_limit = 0.0, duration + 1.0
    touchdown = None
    while t < t_limit:
        if ankle_kick is None and t >= t_kick - 1e-12:
            # the heel rises; the ankle returns to 90 deg within ankle_return_time
            a_now = free_acceleration(t, x, None)[1]
            t_back = t + pattern.ankle_return_time
            ankle_kick = QuinticSpline(
                [
                    Knot(t, x[1], x[3], a_now),
                    Knot(t_back, end_task[ANKLE]),
                    Knot(t_limit, end_task[ANKLE]),
                ]
            )
            if free_acceleration(t, x, ankle_kick)[0] < 0.0:
                raise Biped9Error(
                    f"the kick cannot start at t={t_start + t:.3f} s: with the CoP on the toe the "
                    "heel would be pushed down (the c.o.g. is not ahead of M); raise com_lead"
                )
        acc = free_acceleration(t, x, ankle_kick)
        samples.append((t, x.copy(), acc))
        x_next = rk4(t, x, acc, dt, ankle_kick)
        if (
            ankle_kick is not None
            and x_next[0] > 0.5 * end_task[KICK]
            and sole_height(t + dt, x_next, ankle_kick) <= 0.0
        ):
            # locate the touchdown inside the step, so the step's end (and the next step's
            # start) does not jump with the sampling grid
            low, high = 0.0, dt
            for _ in range(40):
                mid = 0.5 * (low + high)
                if sole_height(t + mid, rk4(t, x, acc, mid, ankle_kick), ankle_kick) > 0.0:
                    low = mid
                else:
                    high = mid
            touchdown = t + high
            x = rk4(t, x, acc, high, ankle_kick)
            samples.append((touchdown, x.copy(), free_acceleration(touchdown, x, ankle_kick)))
            break
        x, t = x_next, t + dt
    if touchdown is None:
        raise Biped9Error(
            f"the swing foot did not reach the ground by t={t_start + t_limit:.2f} s "
            f"(planned touchdown {t_start + duration:.2f} s)"
        )
    for index in (KICK, ANKLE):
        curves[index] = QuinticSpline(
            [Knot(t, float(x[index]), float(x[2 + index]), float(a[index])) for t, x, a in samples]
        )
    return StepReference(support, t_start, float(touchdown), designed.kick_start, tuple(curves))
