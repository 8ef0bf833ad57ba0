"""Figures of an uncertainty sweep: success rate, tracking error and stability margin vs level.

Both take the table of `biped9.sweep.summarize` (one line per level x controller). The
worst case's joint errors over time (the paper's Fig. 10) are `biped9.plots.walk.plot_errors`
of its re-run trajectory.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

if TYPE_CHECKING:
    from matplotlib.axes import Axes

#: A colour per controller, the same in every figure.
CONTROLLER_COLORS = {
    "smc": "#0072bd",
    "smc-sign": "#4dbeee",
    "computed-torque": "#d95319",
    "pd": "#77ac30",
}


def _axes(ax: Axes | None) -> Axes:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots(figsize=(6.4, 4.0))
    return ax


def _by_controller(summary: pd.DataFrame) -> list[tuple[str, pd.DataFrame]]:
    order = list(dict.fromkeys(summary["controller"]))
    return [(c, summary[summary["controller"] == c].sort_values("level")) for c in order]


def _label(ax: Axes, ylabel: str, title: str, legend_fontsize: float) -> Axes:
    """The labels, the level axis, the grid and the legend every figure of a sweep has."""
    ax.set_xlabel("parameter error level e [%]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, color="0.9", lw=0.6)
    ax.legend(fontsize=legend_fontsize)
    return ax


def _median_and_tail(
    ax: Axes, summary: pd.DataFrame, columns: tuple[str, str], tail_name: str, **tail_style: Any
) -> list[np.ndarray]:
    """Per controller, a median column (solid, dots) and a tail column (dashed) vs level.

    Args:
        ax: the axes to draw in.
        summary: `biped9.sweep.summarize` of the rows.
        columns: the summary's (median, tail) columns.
        tail_name: the tail's name in the legend ("p90", "worst").
        **tail_style: more of the tail's line style.

    Returns:
        per controller, the values drawn (its medians, then its tails).
    """
    drawn = []
    for controller, lines in _by_controller(summary):
        x = 100.0 * lines["level"].to_numpy()
        median, tail = (lines[column].to_numpy(dtype=float) for column in columns)
        color = CONTROLLER_COLORS.get(controller)
        ax.plot(x, median, marker="o", color=color, label=f"{controller} median")
        label = f"{controller} {tail_name}"
        ax.plot(x, tail, ls="--", lw=1.0, color=color, label=label, **tail_style)
        drawn.append(np.concatenate([median, tail]))
    return drawn


def plot_success_rate(summary: pd.DataFrame, ax: Axes | None = None) -> Axes:
    """Success rate (status ok) [%] vs level, one line per controller, Wilson 95 % bars.

    Args:
        summary: `biped9.sweep.summarize` of the rows.
        ax: the axes to draw in; a new figure when omitted.

    Returns:
        the axes.
    """
    ax = _axes(ax)
    groups = _by_controller(summary)
    span = 100.0 * float(np.ptp(summary["level"])) or 100.0
    for i, (controller, lines) in enumerate(groups):
        # controllers side by side at each level, so equal rates do not hide each other
        dodge = (i - (len(groups) - 1) / 2) * 0.012 * span
        x = 100.0 * lines["level"].to_numpy() + dodge
        rate = 100.0 * lines["success_rate"].to_numpy()
        low = 100.0 * lines["success_ci_low"].to_numpy()
        high = 100.0 * lines["success_ci_high"].to_numpy()
        ax.errorbar(
            x,
            rate,
            yerr=np.clip(np.vstack([rate - low, high - rate]), 0.0, None),
            marker="o",
            capsize=3,
            elinewidth=0.8,
            label=f"{controller}",
            color=CONTROLLER_COLORS.get(controller),
        )
    ax.set_ylim(-5, 105)
    return _label(ax, "walked (status ok) [%]", "Success rate vs parameter error", 8)


def plot_error_vs_level(summary: pd.DataFrame, ax: Axes | None = None) -> Axes:
    """Run mean |tracking error| [rad] vs level per controller: median (solid), p90 (dashed).

    Args:
        summary: `biped9.sweep.summarize` of the rows.
        ax: the axes to draw in; a new figure when omitted.

    Returns:
        the axes (log scale when every value is positive).
    """
    ax = _axes(ax)
    columns = ("mean_error_median_rad", "mean_error_p90_rad")
    drawn = _median_and_tail(ax, summary, columns, "p90")
    finite = [values[np.isfinite(values)] for values in drawn]
    if all(values.size and np.all(values > 0) for values in finite):
        ax.set_yscale("log")
    return _label(ax, "mean |q - qr| over the run [rad]", "Tracking error vs parameter error", 7)


def plot_margin_vs_level(summary: pd.DataFrame, ax: Axes | None = None) -> Axes:
    """The stability margin vs level: median and worst max |multiplier| of the robots analysed.

    A stability sweep's summary (`biped9.sweep.summarize` of rows with the stability columns);
    the dotted line is |multiplier| = 1, beyond which the gait is unstable. Log scale.

    Args:
        summary: `biped9.sweep.summarize` of a stability sweep's rows.
        ax: the axes to draw in; a new figure when omitted.

    Returns:
        the axes.
    """
    ax = _axes(ax)
    columns = ("max_abs_multiplier_median", "max_abs_multiplier_max")
    _median_and_tail(ax, summary, columns, "worst", marker="v")
    ax.axhline(1.0, color="0.3", ls=":", lw=1.0)
    ax.set_yscale("log")
    ylabel = "max |Floquet multiplier| of the robots that walked"
    return _label(ax, ylabel, "Stability margin vs parameter error", 7)
