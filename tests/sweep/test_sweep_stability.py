"""A stability sweep: the margin columns, stored, resumed and summarized (machinery, with a
stand-in walk and a stand-in analysis; the analysis itself is tested in tests/stability)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from biped9.sim.config import WalkConfig
from biped9.stability.basin import BasinEstimate
from biped9.stability.biped_analysis import BipedStability
from biped9.stability.biped_basin import BasinSettings
from biped9.stability.result import StabilityResult
from biped9.sweep import SweepError, SweepSpec, run_sweep
from biped9.sweep.report import write_summary
from biped9.sweep.stability_columns import STABILITY_TYPES, stability_columns


def margin_of(config: WalkConfig) -> float:
    """The stand-in's max |multiplier|: grows with the robot's mass, unstable past 130 kg."""
    assert config.true_params is not None
    return config.true_params.total_mass / 130.0


class FakeAnalysis:
    """Records what it was asked; answers with `margin_of` and a basin of 0.1 rad/s."""

    def __init__(self) -> None:
        self.basins: list[BasinSettings | None] = []

    def __call__(self, config, settings, basin=None):  # type: ignore[no-untyped-def]
        self.basins.append(basin)
        margin = margin_of(config)
        result = StabilityResult(
            fixed_point_found=True,
            fixed_point=np.zeros(14),
            fixed_point_residual=1e-10,
            newton_iterations=2,
            multipliers=np.array([margin + 0j]),
            multiplier_steps=settings.multiplier_steps,
            multiplier_agreement=1e-5,
            max_abs_multiplier=margin,
            stable=margin < 1.0,
            steps_to_converge=2 if margin < 1.0 else None,
            map_evaluations=117,
            reason="",
        )
        estimate = None
        if basin is not None:
            estimate = BasinEstimate(
                np.eye(basin.directions, 14),
                np.full(basin.directions, 0.1),
                np.full(basin.directions, 0.12),
                basin.max_radius,
            )
        return BipedStability(result, "left", ("left_M",), np.zeros(21), 3, estimate)


@pytest.fixture
def fake_analysis(monkeypatch: pytest.MonkeyPatch) -> FakeAnalysis:
    fake = FakeAnalysis()
    monkeypatch.setattr("biped9.sweep.stability_columns.analyze_biped", fake)
    return fake


@pytest.mark.slow
def test_a_stability_sweep_stores_and_summarizes_the_margin(
    tmp_path: Path, fake_walk, fake_analysis: FakeAnalysis, threads
) -> None:  # type: ignore[no-untyped-def]
    spec = SweepSpec(
        levels=(0.0, 0.45),
        controllers=("smc",),
        samples=3,
        steps=1,
        stability=True,
        basin_directions=2,
    )
    rows = run_sweep(spec, threads, tmp_path, progress=False)
    assert set(STABILITY_TYPES) <= set(rows.columns)
    assert len(fake_analysis.basins) == 4 and all(
        b and b.directions == 2 for b in fake_analysis.basins
    )
    masses = rows[[c for c in rows.columns if c.endswith(".mass")]].sum(axis=1)
    np.testing.assert_allclose(rows["max_abs_multiplier"], masses / 130.0, rtol=1e-12)
    assert (rows["stable"] == (rows["max_abs_multiplier"] < 1.0)).all()
    assert (rows["basin_rad_s"] == 0.1).all()
    # the stored rows read back with the columns, and a resume runs nothing again
    again = run_sweep(spec, threads, tmp_path, progress=False)
    assert len(fake_analysis.basins) == 4
    pd.testing.assert_frame_equal(
        again.drop(columns=["wall_time_s"]), rows.drop(columns=["wall_time_s"])
    )
    written = write_summary(tmp_path, rows)
    summary = pd.read_csv(written["summary.csv"])
    at = summary.set_index("level")
    assert at.loc[0.45, "analysed"] == 3
    assert at.loc[0.45, "max_abs_multiplier_median"] == pytest.approx(
        float(np.median(rows.loc[rows["level"] == 0.45, "max_abs_multiplier"]))
    )
    assert at.loc[0.45, "stable_cases"] == int(rows.loc[rows["level"] == 0.45, "stable"].sum())
    assert "Stability margin" in written["summary.md"].read_text()
    assert written["margin_vs_level"].stat().st_size > 10_000


def test_a_walk_that_is_not_ok_is_not_analysed(fake_analysis: FakeAnalysis) -> None:
    columns = stability_columns(WalkConfig(), "diverged", 0, 0)
    assert columns == {"stability_reason": "not analysed: the walk ended diverged"}
    assert fake_analysis.basins == []


def test_a_sweep_without_stability_has_no_margin_columns(
    tmp_path: Path, fake_walk, threads
) -> None:  # type: ignore[no-untyped-def]
    rows = run_sweep(
        SweepSpec(levels=(0.0,), controllers=("smc",), steps=1), threads, tmp_path, progress=False
    )
    assert not set(STABILITY_TYPES) & set(rows.columns)


def test_a_basin_needs_the_analysis_and_old_manifests_read_without_it() -> None:
    with pytest.raises(SweepError, match="needs the stability analysis"):
        SweepSpec(basin_directions=3)
    with pytest.raises(SweepError, match="basin directions must be an integer >= 0"):
        SweepSpec(stability=True, basin_directions=-1)
    stored = SweepSpec().to_dict()
    del stored["stability"], stored["basin_directions"]  # a manifest written before them
    spec = SweepSpec.from_dict(stored)
    assert not spec.stability and spec.basin_directions == 0
