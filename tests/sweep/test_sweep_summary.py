from __future__ import annotations

import math
from pathlib import Path

import matplotlib
import pandas as pd
import pytest

from biped9.plots.sweep import plot_error_vs_level, plot_success_rate
from biped9.sweep import SweepError, SweepSpec, run_sweep, summarize, summary_markdown, worst_case
from biped9.sweep.report import write_summary
from biped9.sweep.summary import wilson_interval


@pytest.fixture
def rows() -> pd.DataFrame:
    """Two controllers at two levels; pd at level 2 fails twice, smc there has one NaN error."""
    data = []
    for level, controller, status, error in [
        (0.45, "smc", "ok", 0.01),
        (0.45, "smc", "ok", 0.03),
        (0.45, "pd", "ok", 0.05),
        (0.45, "pd", "fell", 0.2),
        (2.0, "smc", "ok", 0.02),
        (2.0, "smc", "error", math.nan),
        (2.0, "pd", "scuffed", 0.4),
        (2.0, "pd", "diverged", 0.9),
    ]:
        data.append(
            {
                "case_id": f"e{level:g}-{controller}-{len(data):04d}",
                "level": level,
                "controller": controller,
                "draw": "uniform",
                "status": status,
                "reason": "" if status == "ok" else "why",
                "steps_completed": 2 if status == "ok" else 0,
                "mean_abs_error_rad": error,
                "max_abs_error_rad": 2 * error,
                "step0_mean_abs_error_rad": error,
                "step1_mean_abs_error_rad": error if status == "ok" else math.nan,
                "peak_torque_nm": 100.0,
                "sliding_violation_ticks": 0,
            }
        )
    return pd.DataFrame(data)


def test_summary_per_level_and_controller(rows: pd.DataFrame) -> None:
    summary = summarize(rows)
    assert list(zip(summary["level"], summary["controller"], strict=True)) == [
        (0.45, "smc"),
        (0.45, "pd"),
        (2.0, "smc"),
        (2.0, "pd"),
    ]
    line = summary.set_index(["level", "controller"]).loc[(2.0, "pd")]
    assert (line["cases"], line["ok"], line["success_rate"]) == (2, 0, 0.0)
    assert (line["scuffed"], line["diverged"], line["fell"]) == (1, 1, 0)
    assert line["mean_error_median_rad"] == pytest.approx(0.65)
    assert line["max_error_max_rad"] == pytest.approx(1.8)
    smc = summary.set_index(["level", "controller"]).loc[(2.0, "smc")]
    assert smc["error"] == 1 and smc["mean_error_median_rad"] == pytest.approx(0.02)
    assert smc["success_ci_low"] < 0.5 < smc["success_ci_high"]


def test_wilson_interval() -> None:
    low, high = wilson_interval(10, 10)
    assert high == 1.0 and 0.69 < low < 0.73
    assert all(math.isnan(x) for x in wilson_interval(0, 0))


def test_markdown_has_a_line_per_group(rows: pd.DataFrame) -> None:
    text = summary_markdown(summarize(rows))
    assert text.count("\n") == 2 + 4
    assert "| 2 | pd | 2 | 0 | 0 % (0–66 %) | scuffed 1, diverged 1 |" in text


def test_the_worst_case_is_the_largest_error_at_the_top_level(rows: pd.DataFrame) -> None:
    assert worst_case(rows) == "e2-smc-0004"
    assert worst_case(rows, "pd") == "e2-pd-0007"
    assert worst_case(rows.iloc[:0]) is None


def test_bad_tables_are_refused() -> None:
    with pytest.raises(SweepError, match="missing columns controller, status"):
        summarize(pd.DataFrame({"level": [0.1]}))


def test_plots_draw(rows: pd.DataFrame) -> None:
    summary = summarize(rows)
    ax = plot_success_rate(summary)
    assert len(ax.get_legend().get_texts()) == 2
    ax = plot_error_vs_level(summary)
    assert ax.get_yscale() == "log"
    matplotlib.pyplot.close("all")


@pytest.mark.slow
def test_write_summary_with_the_worst_case_figure(
    tmp_path: Path, fake_walk, threads, small_spec: SweepSpec
) -> None:
    sweep_rows = run_sweep(small_spec, threads, tmp_path, progress=False)
    written = write_summary(tmp_path, sweep_rows, small_spec.cases(), threads)
    assert set(written) == {
        "summary.csv",
        "summary.md",
        "success_rate",
        "error_vs_level",
        "worst_case_errors",
    }
    for path in written.values():
        assert path.stat().st_size > 100
    assert len(pd.read_csv(written["summary.csv"])) == 4
    text = written["summary.md"].read_text()
    assert "Worst case: `e2-smc-" in text and "plots/worst_case_errors.png" in text
    assert fake_walk.calls == 8 + 1  # the worst case ran once more, recorded
