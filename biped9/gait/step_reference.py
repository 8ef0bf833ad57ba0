"""The references of one step: eight C2 curves in the chain rooted at the support foot.

The curves are drawn in "task" angles, which say the walking pattern's rules directly: the
support metatarsal (the kick), ankle and knee angles, then the absolute pitches of the trunk, the
swing thigh, shin, heel and toe. The joints follow linearly (`joints_from_task`): the trunk's
pitch is the sum of the support joints and the hip, each swing link's pitch adds its joint.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biped9.errors import ParameterError
from biped9.gait.curves import Knot, QuinticSpline
from biped9.gait.pattern import GaitPattern

#: task angle i -> joints: j = TASK_TO_JOINTS @ task (see `joints_from_task`)
TASK_TO_JOINTS = np.eye(8)
TASK_TO_JOINTS[3, :3] = -1.0
for _i in range(4, 8):
    TASK_TO_JOINTS[_i, _i - 1] = -1.0
JOINTS_TO_TASK = np.linalg.inv(TASK_TO_JOINTS)


def joints_from_task(task: np.ndarray) -> np.ndarray:
    """Joint angles (or rates) from task angles (or rates): (..., 8) -> (..., 8)."""
    return np.asarray(task) @ TASK_TO_JOINTS.T


def task_from_joints(j: np.ndarray) -> np.ndarray:
    """Task angles (or rates) from joint angles (or rates): (..., 8) -> (..., 8)."""
    return np.asarray(j) @ JOINTS_TO_TASK.T


@dataclass(frozen=True)
class StepReference:
    """The references of one step, in the chain rooted at ``support``.

    Attributes:
        support: the support foot of this step.
        t_start: absolute start time [s].
        duration: the step's planned duration [s] (touchdown is planned at its end).
        kick_start: absolute time at which the support heel starts to rise [s].
        curves: eight `QuinticSpline` of the task angles, in step-local time.
    """

    support: str
    t_start: float
    duration: float
    kick_start: float
    curves: tuple[QuinticSpline, ...]

    @property
    def t_end(self) -> float:
        """Planned touchdown time [s]."""
        return self.t_start + self.duration

    def evaluate(self, t: float | np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(j, j', j'') of the 8 joints at absolute time(s) t: each (8,) or (N, 8)."""
        local = np.asarray(t, dtype=float) - self.t_start
        values = [curve(local) for curve in self.curves]
        task = np.stack([v[0] for v in values], axis=-1)
        task_d = np.stack([v[1] for v in values], axis=-1)
        task_dd = np.stack([v[2] for v in values], axis=-1)
        return joints_from_task(task), joints_from_task(task_d), joints_from_task(task_dd)


@dataclass(frozen=True, eq=False)
class StepPlan:
    """What one step is to do: from its start state to the touchdown pose in its planned time.

    Attributes:
        support: the support foot.
        t_start: absolute start time [s].
        duration: planned duration [s] (the designed curves are timed on it).
        start_joints: (8,) joints at the start (the relabelled touchdown pose, or upright).
        start_rates: (8,) joint rates at the start (the relabelled post-impact rates, or zero),
            so that the reference agrees with the nominal robot right after the impact.
        touchdown_joints: (8,) joints of the touchdown pose.
        first_step: the step from upright (both feet flat, the swing foot on the ground).

    Raises:
        ParameterError: for start or touchdown poses of the wrong shape.
    """

    support: str
    t_start: float
    duration: float
    start_joints: np.ndarray
    start_rates: np.ndarray
    touchdown_joints: np.ndarray
    first_step: bool = False

    def __post_init__(self) -> None:
        for name in ("start_joints", "start_rates", "touchdown_joints"):
            if np.shape(getattr(self, name)) != (8,):
                raise ParameterError(
                    f"expected {name} of shape (8,), got {np.shape(getattr(self, name))}"
                )

    @classmethod
    def from_upright(
        cls, support: str, touchdown_joints: np.ndarray, pattern: GaitPattern
    ) -> StepPlan:
        """The first step: from upright at rest at t = 0, in the pattern's first duration."""
        return cls(
            support,
            0.0,
            pattern.first_step_duration,
            np.zeros(8),
            np.zeros(8),
            touchdown_joints,
            first_step=True,
        )


def build_step(plan: StepPlan, pattern: GaitPattern) -> StepReference:
    """The references of one step, designed curves from the plan's start state to touchdown.

    Args:
        plan: the step's support, start time and state, planned duration and touchdown pose.
        pattern: the walking pattern's numbers.
    """
    T = plan.duration
    p = pattern
    start = task_from_joints(plan.start_joints)
    rate0 = task_from_joints(plan.start_rates)
    end = task_from_joints(plan.touchdown_joints)
    t_knee, t_flat = p.knee_straight_time * T, p.swing_foot_flat_time * T
    t_mid, t_hold, t_kick = p.swing_mid_time * T, p.swing_hold_time * T, p.kick_start_time * T

    def settle(i: int, t_settle: float) -> QuinticSpline:
        """From the start state to the touchdown value at t_settle, then hold."""
        return QuinticSpline(
            [Knot(0.0, start[i], rate0[i]), Knot(t_settle, end[i]), Knot(T, end[i])]
        )

    kick = QuinticSpline(
        [
            Knot(0.0, start[0], rate0[0]),
            Knot(t_kick, 0.0),
            Knot(T, end[0], p.kick_rate_touchdown, p.kick_accel_touchdown),
        ]
    )
    # the trunk stays upright while the support leg tilts: the hip's rate cancels the kick's
    trunk = settle(3, t_knee)
    thigh = QuinticSpline([Knot(0.0, start[4], rate0[4]), Knot(t_hold, end[4]), Knot(T, end[4])])
    thigh_mid, thigh_rate_mid, _ = thigh(t_mid)
    # from upright the swing foot rests flat beside the support: it lifts more gently
    t_lift = (p.first_swing_lift_time if plan.first_step else p.swing_lift_time) * T
    thigh_lift, thigh_rate_lift, _ = thigh(t_lift)
    # the knee flexes first so the toe leaves the ground (the hip still drops after the impact)
    shin = QuinticSpline(
        [
            Knot(0.0, start[5], rate0[5]),
            Knot(t_lift, float(thigh_lift) + p.swing_lift_knee, float(thigh_rate_lift)),
            Knot(t_mid, float(thigh_mid) + p.swing_mid_knee, float(thigh_rate_mid)),
            Knot(t_hold, end[5]),
            Knot(T, end[5]),
        ]
    )
    curves = (
        kick,
        settle(1, t_knee),
        settle(2, t_knee),
        trunk,
        thigh,
        shin,
        settle(6, t_flat),
        settle(7, t_flat),
    )
    return StepReference(plan.support, plan.t_start, T, plan.t_start + t_kick, curves)
