"""Write a finished sweep's summary: tables (markdown + CSV) and figures, into its directory.

Files: ``summary.csv`` (every statistic of `summarize`), ``summary.md`` (the table a reader
compares, with the worst case), ``plots/success_rate.png``, ``plots/error_vs_level.png`` and
``plots/worst_case_errors.png``: the worst case (`worst_case`) re-run with its trajectory
recorded and its joint tracking errors plotted against time, as the paper's Fig. 10 does at
200 % error. The re-run goes to the sweep's executor when given (a warm worker), else runs here.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from biped9.outputs import write_atomic
from biped9.sweep.case import SweepCase
from biped9.sweep.row import LEGACY_CASE_VALUES, record_case
from biped9.sweep.runner import as_executor
from biped9.sweep.summary import summarize, summary_markdown, worst_case

SUMMARY_CSV = "summary.csv"
SUMMARY_MD = "summary.md"
PLOTS = "plots"


def _save(fig: Any, path: Path) -> Path:
    return write_atomic(path, lambda tmp: fig.savefig(tmp, dpi=120, format="png"))


def _new_axes() -> tuple[Any, Any]:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 4.0), layout="constrained")
    return fig, fig.add_subplot()


def write_summary(
    out_dir: str | Path,
    rows: pd.DataFrame,
    cases: Sequence[SweepCase] = (),
    executor: Any = None,
    plots: bool = True,
) -> dict[str, Path]:
    """Write the summary tables and, with ``plots``, the figures into ``out_dir``.

    Args:
        out_dir: the sweep directory.
        rows: the sweep's rows.
        cases: the sweep's cases (to re-run the worst one; no Fig. 10 plot without them).
        executor: where to re-run the worst case (`run_sweep`'s kinds), default: here.
        plots: also draw the figures (and re-run the worst case).

    Returns:
        the files written, by name ("summary.csv", "summary.md", "success_rate", ...).

    Raises:
        OutputError: for a file that cannot be written (each is written whole or not at all).
    """
    out_dir = Path(out_dir)
    summary = summarize(rows)
    written: dict[str, Path] = {}
    written[SUMMARY_CSV] = write_atomic(
        out_dir / SUMMARY_CSV, lambda tmp: summary.to_csv(tmp, index=False)
    )

    worst_id = worst_case(rows)
    worst = next((c for c in cases if c.case_id == worst_id), None)
    # rows stored before the plant column are the ideal plant's
    legacy = LEGACY_CASE_VALUES["plant"]
    plants = sorted(set(rows["plant"].fillna(legacy))) if "plant" in rows else [legacy]
    where = f"{len(rows)} cases in `{out_dir}`, on the {' and '.join(plants)} plant."
    text = ["# Sweep summary", "", where, ""]
    text.append(summary_markdown(summary))
    if worst_id is not None:
        row = rows.set_index("case_id").loc[worst_id]
        text += [
            f"Worst case: `{worst_id}` ({row['controller']}, level {row['level']:g}, draw "
            f"{row['draw']}): status {row['status']}, mean |error| "
            f"{row.get('mean_abs_error_rad', float('nan')):.4g} rad"
            + (f" — {row['reason']}" if row["reason"] else ""),
            "",
        ]
    if plots:
        folder = out_dir / PLOTS
        folder.mkdir(exist_ok=True)
        from biped9.plots.sweep import (
            plot_error_vs_level,
            plot_margin_vs_level,
            plot_success_rate,
        )

        figures = [("success_rate", plot_success_rate), ("error_vs_level", plot_error_vs_level)]
        if "max_abs_multiplier_median" in summary:
            figures.append(("margin_vs_level", plot_margin_vs_level))
        for name, plot in figures:
            fig, ax = _new_axes()
            plot(summary, ax)
            written[name] = _save(fig, folder / f"{name}.png")
        figure = _worst_case_figure(folder, worst, executor) if worst is not None else None
        if figure is not None:
            written["worst_case_errors"] = figure
            text += [f"![worst case tracking errors]({PLOTS}/{figure.name})", ""]
    markdown = "\n".join(text)
    written[SUMMARY_MD] = write_atomic(out_dir / SUMMARY_MD, lambda tmp: tmp.write_text(markdown))
    return written


def _worst_case_figure(folder: Path, case: SweepCase, executor: Any) -> Path | None:
    """Re-run ``case`` with its trajectory and plot its tracking errors (cf. Fig. 10)."""
    if executor is None:
        trajectory = record_case(case)
    else:
        trajectory = as_executor(executor).submit(record_case, case).result()
    if trajectory is None or len(trajectory.t) == 0:
        return None
    from biped9.plots.walk import plot_errors

    coordinates = case.true_parameters().paper_coordinates
    errors = case.uncertainty.errors
    box = ", ".join(f"{name} {100 * e:g} %" for name, e in dataclasses.asdict(errors).items())
    fig = plot_errors(
        trajectory,
        coordinates,
        title=f"Tracking errors of the worst case {case.case_id}: {case.controller}, "
        f"errors up to {box} ({case.draw}) (cf. Fig. 10)",
    )
    path = _save(fig, folder / "worst_case_errors.png")
    import matplotlib.pyplot as plt

    plt.close(fig)
    text = json.dumps(case.to_dict(), indent=2) + "\n"
    write_atomic(folder / "worst_case.json", lambda tmp: tmp.write_text(text))
    return path
