"""The per-step table of a walk's metrics, as ``biped9 walk`` prints it."""

from __future__ import annotations

from biped9.sim.metrics import RunMetrics


def format_table(metrics: RunMetrics) -> str:
    """The per-step table and the status lines.

    Per step: errors, torques, chattering, contact margins, and the ticks where the sliding
    condition's premise failed and where the contact filter acted.
    """
    header = (
        f"{'step':>4} {'support':>7} {'t0 [s]':>7} {'dur [s]':>7} {'mean err':>9} "
        f"{'max err':>8} {'peak tau':>9} {'rms tau':>8} {'chatter':>9} {'min Fz':>7} "
        f"{'max mu':>7} {'CoP mrg':>8} {'SC viol':>7} {'filter':>7}"
    )
    units = (
        f"{'':>4} {'':>7} {'':>7} {'':>7} {'[rad]':>9} {'[rad]':>8} {'[N m]':>9} {'[N m]':>8} "
        f"{'[N m/s]':>9} {'[N]':>7} {'':>7} {'[mm]':>8} {'[ticks]':>7} {'[ticks]':>7}"
    )
    lines = [header, units]
    for s in metrics.steps:
        lines.append(
            f"{s.index + 1:>4} {s.support:>7} {s.t_start:>7.3f} {s.duration:>7.3f} "
            f"{s.mean_abs_error_rad:>9.4f} {s.max_abs_error_rad:>8.4f} {s.peak_torque_nm:>9.1f} "
            f"{s.rms_torque_nm:>8.1f} {s.chattering_nm_per_s:>9.0f} "
            f"{s.min_normal_force_n:>7.0f} {s.max_friction_ratio:>7.2f} "
            f"{s.min_cop_margin_m * 1000:>8.1f} {s.sliding_violation_ticks:>7d} "
            f"{s.filter_active_ticks:>7d}"
        )
    lines.append("")
    lines.append(f"status: {metrics.status}" + (f" ({metrics.reason})" if metrics.reason else ""))
    lines.append(
        f"steps completed: {metrics.steps_completed}, distance: {metrics.distance_m:.3f} m, "
        f"simulated: {metrics.sim_time_s:.2f} s, wall: {metrics.wall_time_s:.2f} s"
    )
    return "\n".join(lines)
