"""What a walk reports: per-step figures and the run's status (DESIGN, "What a run reports")."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

#: Statuses of a run; only "ok" means it walked, physically. "foot-rolled" and "slipped" are
#: the MuJoCo floor's (`biped9.mujoco.floor_log`): the ideal plant's support cannot roll or slide.
STATUSES = (
    "ok",
    "fell",
    "scuffed",
    "diverged",
    "infeasible-contact",
    "inconsistent",
    "foot-rolled",
    "slipped",
    "error",
)


@dataclass(frozen=True)
class StepMetrics:
    """The figures of one step.

    Attributes:
        index: step index (0-based).
        support: support foot.
        t_start: start time [s].
        duration: duration [s] (to touchdown, or to the end of the run).
        mean_abs_error_rad: mean |j - j_ref| over the step's ticks and tracked joints [rad].
        max_abs_error_rad: max |j - j_ref| [rad].
        peak_torque_nm: max |tau| [N m].
        rms_torque_nm: RMS of tau over ticks and joints [N m].
        chattering_nm_per_s: total variation of tau per second, summed over joints [N m/s].
        min_normal_force_n: least F_z [N].
        max_friction_ratio: largest |F_x| / F_z.
        min_cop_margin_m: least signed distance of the CoP inside the support [m].
        sliding_violation_ticks: ticks where some joint's model error exceeded K - eta.
        filter_active_ticks: ticks where the contact filter changed the controller's torques.
        max_filter_change_nm: the largest change of a torque by the filter [N m].
        touchdown: whether the step ended with a touchdown.
        impact_energy_loss_j: kinetic energy the step's impacts took [J] (nan without one).
        old_support_lifts_off: whether the landing impact lifted the old support foot off the
            ground (otherwise the ground holds it until its load reaches zero).
        landing: the points the swing foot landed on first, e.g. "right_B" (toe first),
            "right_A" (heel first), or several joined by "+" ("" without a touchdown).
        energy_work_j: work of the joint torques over the step [J].
        energy_change_j: change of kinetic plus potential energy over the step [J].
        energy_residual_j: work - change - impact losses [J]: the integrator's error.
    """

    index: int
    support: str
    t_start: float
    duration: float
    mean_abs_error_rad: float
    max_abs_error_rad: float
    peak_torque_nm: float
    rms_torque_nm: float
    chattering_nm_per_s: float
    min_normal_force_n: float
    max_friction_ratio: float
    min_cop_margin_m: float
    sliding_violation_ticks: int
    touchdown: bool
    filter_active_ticks: int = 0
    max_filter_change_nm: float = 0.0
    impact_energy_loss_j: float = float("nan")
    old_support_lifts_off: bool = True
    landing: str = ""
    energy_work_j: float = float("nan")
    energy_change_j: float = float("nan")
    energy_residual_j: float = float("nan")


@dataclass(frozen=True)
class RunMetrics:
    """The figures of a run.

    Attributes:
        status: one of `STATUSES`.
        reason: what went wrong, where and when ("" when ok).
        steps: per-step figures.
        steps_completed: steps that ended in a touchdown.
        distance_m: how far the support foot advanced [m].
        sim_time_s: simulated time [s].
        wall_time_s: wall-clock time of the run [s].
        min_normal_force_n: least F_z of the run [N].
        max_friction_ratio: largest friction ratio of the run.
        min_cop_margin_m: least CoP margin of the run [m].
        contact_violation: first contact the ground could not hold, "" if none.
        infeasible_contact_ticks: ticks with such a contact.
        sliding_violation_ticks: ticks where the sliding condition's premise failed.
        filter_active_ticks: ticks where the contact filter changed the controller's torques
            (the sliding condition, eq. 18, is given up there).
        control_ticks: control ticks of the run.
        max_energy_residual_rel: largest |energy residual| / step energy over the steps.
        max_penetration_m: deepest any contact point went below the ground [m].
        max_relabel_jump_m: the most a change of coordinates (support exchange, a foot landing
            flat) moved a point or changed its velocity [m, m/s].
        extra: anything else a caller attaches (JSON-ready).
    """

    status: str
    reason: str
    steps: tuple[StepMetrics, ...]
    steps_completed: int
    distance_m: float
    sim_time_s: float
    wall_time_s: float
    min_normal_force_n: float
    max_friction_ratio: float
    min_cop_margin_m: float
    contact_violation: str
    infeasible_contact_ticks: int
    sliding_violation_ticks: int
    control_ticks: int
    filter_active_ticks: int = 0
    max_energy_residual_rel: float = float("nan")
    max_penetration_m: float = float("nan")
    max_relabel_jump_m: float = float("nan")
    extra: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """The metrics as plain JSON-ready data (``steps`` a list of dicts)."""
        data = asdict(self)
        return _finite(data)


def _finite(value: Any) -> Any:
    """Replace non-finite floats by None (JSON has no nan/inf)."""
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    if isinstance(value, float | np.floating):
        return float(value) if np.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def step_metrics(
    index: int,
    support: str,
    t: np.ndarray,
    error: np.ndarray,
    tracked: np.ndarray,
    torque: np.ndarray,
    normal_force: np.ndarray,
    friction_ratio: np.ndarray,
    cop_margin: np.ndarray,
    sliding_violations: np.ndarray,
    filter_change: np.ndarray,
    duration: float,
    touchdown: bool,
) -> StepMetrics:
    """The `StepMetrics` of one step's ticks (arrays over its N ticks; error/torque (N, 8)).

    ``duration`` is the step's length [s], from its start to its touchdown (or the run's end).
    The contact figures (normal force, friction ratio, CoP margin) may cover fewer ticks (the
    regular ones); with none they are nan.
    """
    abs_error = np.abs(error[tracked])
    variation = np.abs(np.diff(torque, axis=0)).sum() if len(t) > 1 else 0.0
    return StepMetrics(
        index=index,
        support=support,
        t_start=float(t[0]),
        duration=duration,
        mean_abs_error_rad=float(abs_error.mean()) if abs_error.size else 0.0,
        max_abs_error_rad=float(abs_error.max()) if abs_error.size else 0.0,
        peak_torque_nm=float(np.abs(torque).max()),
        rms_torque_nm=float(np.sqrt(np.mean(torque[tracked] ** 2))) if abs_error.size else 0.0,
        chattering_nm_per_s=float(variation / duration) if duration > 0.0 else 0.0,
        min_normal_force_n=float(np.min(normal_force)) if normal_force.size else float("nan"),
        max_friction_ratio=float(np.max(friction_ratio)) if friction_ratio.size else float("nan"),
        min_cop_margin_m=float(np.min(cop_margin)) if cop_margin.size else float("nan"),
        sliding_violation_ticks=int(np.count_nonzero(sliding_violations)),
        touchdown=touchdown,
        filter_active_ticks=int(np.count_nonzero(filter_change)),
        max_filter_change_nm=float(filter_change.max()) if filter_change.size else 0.0,
    )
