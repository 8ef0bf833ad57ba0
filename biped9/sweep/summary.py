"""The sweep's answer: success rate and tracking-error statistics per level x controller.

Success is status "ok": the robot walked every step with a feasible ground reaction. The error
statistics are over every case that reports an error (also those that failed: a run that
stops early has a short, often small, error record, so read them next to the success rate),
and, in the ``*_ok`` columns, over the successful cases only.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from biped9.control.registry import CONTROLLER_NAMES
from biped9.sim.metrics import STATUSES
from biped9.sweep.errors import SweepError


def wilson_interval(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """The Wilson score interval of a success rate (95 % for z = 1.96); (nan, nan) for n = 0."""
    if n == 0:
        return math.nan, math.nan
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    # at 0 or n successes the bound is exactly 0 or 1 (not a rounding error away from it)
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == n else min(1.0, centre + half)
    return low, high


def _stats(values: pd.Series) -> dict[str, float]:
    values = values.dropna()
    if values.empty:
        return {"mean": math.nan, "median": math.nan, "p90": math.nan, "max": math.nan}
    return {
        "mean": float(values.mean()),
        "median": float(values.median()),
        "p90": float(np.percentile(values, 90)),
        "max": float(values.max()),
    }


def _column(group: pd.DataFrame, name: str) -> pd.Series:
    return group[name] if name in group else pd.Series(dtype=float)


def _margin(group: pd.DataFrame) -> dict[str, object]:
    """The stability margin of a level x controller.

    The robots analysed (their walk was ok), how many are stable, the median and worst max
    |multiplier|, and the median basin.
    """
    analysed = group[group["max_abs_multiplier"].notna()]
    multiplier = _stats(analysed["max_abs_multiplier"])
    return {
        "analysed": len(analysed),
        "stable_cases": int(analysed["stable"].fillna(False).astype(bool).sum()),
        "max_abs_multiplier_median": multiplier["median"],
        "max_abs_multiplier_max": multiplier["max"],
        "basin_median_rad_s": _stats(_column(analysed, "basin_rad_s"))["median"],
    }


def summarize(rows: pd.DataFrame) -> pd.DataFrame:
    """One line per (level, controller): cases, success rate, statuses, error statistics.

    Args:
        rows: the sweep's rows (`run_sweep`'s result or `load_rows`).

    Returns:
        columns level, controller, cases, ok, success_rate, success_ci_low/high (Wilson 95 %),
        one count per status, steps_completed_mean, mean_error_{mean,median,p90,max}_rad (of the
        run's mean |error|), mean_error_ok_median_rad, max_error_max_rad, step0/step1 median of
        the step's mean error, peak_torque_median_nm, sliding_violation_ticks_mean; for a sweep
        with the stability columns also `_margin`'s.

    Raises:
        SweepError: for a table without the sweep's columns.
    """
    missing = {"level", "controller", "status"} - set(rows.columns)
    if missing:
        raise SweepError(f"not sweep rows: missing columns {', '.join(sorted(missing))}")
    # the registry's order (smc, smc-sign, computed-torque, pd), whatever the rows' order
    order = list(CONTROLLER_NAMES) + sorted(set(rows["controller"]) - set(CONTROLLER_NAMES))
    lines = []
    for (level, controller), group in rows.groupby(["level", "controller"], sort=False):
        n = len(group)
        ok = int((group["status"] == "ok").sum())
        low, high = wilson_interval(ok, n)
        line: dict[str, object] = {
            "level": float(level),  # type: ignore[arg-type]
            "controller": controller,
            "cases": n,
            "ok": ok,
            "success_rate": ok / n,
            "success_ci_low": low,
            "success_ci_high": high,
        }
        for status in STATUSES:
            line[status] = int((group["status"] == status).sum())
        line["steps_completed_mean"] = float(_column(group, "steps_completed").mean())
        error = _stats(_column(group, "mean_abs_error_rad"))
        for key, value in error.items():
            line[f"mean_error_{key}_rad"] = value
        ok_rows = group[group["status"] == "ok"]
        line["mean_error_ok_median_rad"] = _stats(_column(ok_rows, "mean_abs_error_rad"))["median"]
        line["max_error_max_rad"] = _stats(_column(group, "max_abs_error_rad"))["max"]
        for step in (0, 1):
            values = _column(group, f"step{step}_mean_abs_error_rad")
            line[f"step{step}_mean_error_median_rad"] = _stats(values)["median"]
        line["peak_torque_median_nm"] = _stats(_column(group, "peak_torque_nm"))["median"]
        line["sliding_violation_ticks_mean"] = float(
            _column(group, "sliding_violation_ticks").mean()
        )
        if "max_abs_multiplier" in group:
            line.update(_margin(group))
        lines.append(line)
    table = pd.DataFrame(lines)
    table["_order"] = table["controller"].map(order.index)
    return table.sort_values(["level", "_order"]).drop(columns="_order").reset_index(drop=True)


def _fmt(value: object, digits: int = 4) -> str:
    if isinstance(value, float):
        return "–" if math.isnan(value) else f"{value:.{digits}g}"
    return str(value)


def summary_markdown(summary: pd.DataFrame) -> str:
    """The summary as a markdown table (the figures a reader compares; the CSV has them all)."""
    header = (
        "| level | controller | cases | ok | success (95 % CI) | statuses | steps done "
        "| mean error median [rad] | p90 [rad] | step 1 / step 2 median [rad] |"
    )
    lines = [header, "|" + "---|" * 10]
    for line in summary.to_dict("records"):
        statuses = ", ".join(f"{s} {line[s]}" for s in STATUSES if line.get(s))
        lines.append(
            f"| {line['level']:g} | {line['controller']} | {line['cases']} | {line['ok']} "
            f"| {100 * line['success_rate']:.0f} % ({100 * line['success_ci_low']:.0f}–"
            f"{100 * line['success_ci_high']:.0f} %) | {statuses} "
            f"| {_fmt(line['steps_completed_mean'], 3)} | {_fmt(line['mean_error_median_rad'])} "
            f"| {_fmt(line['mean_error_p90_rad'])} "
            f"| {_fmt(line['step0_mean_error_median_rad'])} / "
            f"{_fmt(line['step1_mean_error_median_rad'])} |"
        )
    if "max_abs_multiplier_median" in summary:
        lines += [
            "",
            "Stability margin of the robots that walked (`biped9 stability` on each):",
            "",
            "| level | controller | ok | analysed | stable | max \\|multiplier\\| median "
            "| worst | basin median [rad/s] |",
            "|" + "---|" * 8,
        ]
        for line in summary.to_dict("records"):
            lines.append(
                f"| {line['level']:g} | {line['controller']} | {line['ok']} "
                f"| {line['analysed']} | {line['stable_cases']} "
                f"| {_fmt(line['max_abs_multiplier_median'], 3)} "
                f"| {_fmt(line['max_abs_multiplier_max'], 3)} "
                f"| {_fmt(line['basin_median_rad_s'], 3)} |"
            )
    return "\n".join(lines) + "\n"


def worst_case(rows: pd.DataFrame, controller: str | None = None) -> str | None:
    """The id of the worst case: the largest run mean |error| at the highest level.

    Among the rows of ``controller`` (default: "smc" if present, else the first controller) at
    their highest level; falls back to the largest max |error|, then to any case of that level.
    None for an empty table.
    """
    if rows.empty:
        return None
    if controller is None:
        controller = "smc" if "smc" in set(rows["controller"]) else str(rows["controller"].iloc[0])
    mine = rows[rows["controller"] == controller]
    if mine.empty:
        return None
    top = mine[mine["level"] == mine["level"].max()]
    for column in ("mean_abs_error_rad", "max_abs_error_rad"):
        if column in top and top[column].notna().any():
            return str(top.loc[top[column].idxmax(), "case_id"])
    return str(top["case_id"].iloc[0])
