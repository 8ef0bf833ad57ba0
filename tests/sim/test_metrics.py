"""Per-step figures from a step's ticks, and the run's metrics as JSON-ready data."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from biped9.sim.metrics import RunMetrics, StepMetrics, step_metrics

DT = 0.5


def synthetic_step(**overrides: object) -> StepMetrics:
    """Four ticks of 0.5 s; joint 0 untracked (locked) in the first two."""
    n = 4
    tracked = np.ones((n, 8), dtype=bool)
    tracked[:2, 0] = False
    signs = np.where(np.arange(8) % 2 == 0, 1.0, -1.0)
    error = 0.01 * np.arange(1, n + 1)[:, None] * signs[None, :]
    error[:2, 0] = 100.0  # not tracked: must not count
    torque = np.zeros((n, 8))
    torque[:, 1] = [1.0, 3.0, -2.0, 5.0]
    torque[:, 0] = [0.0, 0.0, 4.0, 4.0]
    arguments = {
        "index": 2,
        "support": "right",
        "t": np.array([1.0, 1.5, 2.0, 2.5]),
        "error": error,
        "tracked": tracked,
        "torque": torque,
        "normal_force": np.array([700.0, 650.0, 720.0, 690.0]),
        "friction_ratio": np.array([0.1, 0.3, 0.2, 0.25]),
        "cop_margin": np.array([0.02, -0.01, 0.03, 0.0]),
        "sliding_violations": np.array([0, 2, 0, 1]),
        "filter_change": np.array([0.0, 12.5, 0.0, 3.0]),
        "duration": 4 * DT,
        "touchdown": True,
    }
    arguments.update(overrides)
    return step_metrics(**arguments)  # type: ignore[arg-type]


def test_step_metrics_of_synthetic_ticks() -> None:
    m = synthetic_step()
    assert (m.index, m.support, m.touchdown) == (2, "right", True)
    assert m.t_start == 1.0
    assert m.duration == 2.0  # 4 ticks of 0.5 s
    # |error| is 0.01 k on the 30 tracked entries (the two untracked ones are 0.01 and 0.02)
    assert m.mean_abs_error_rad == pytest.approx((8 * 0.01 * 10 - 0.03) / 30, rel=1e-12)
    assert m.max_abs_error_rad == pytest.approx(0.04, rel=1e-12)
    assert m.peak_torque_nm == 5.0
    assert m.rms_torque_nm == pytest.approx(math.sqrt((1 + 9 + 4 + 25 + 16 + 16) / 30), rel=1e-12)
    # total variation: joint 1: 2 + 5 + 7, joint 0: 4, over 2 s
    assert m.chattering_nm_per_s == pytest.approx(18.0 / 2.0, rel=1e-12)
    assert m.min_normal_force_n == 650.0
    assert m.max_friction_ratio == 0.3
    assert m.min_cop_margin_m == -0.01
    assert m.sliding_violation_ticks == 2
    assert (m.filter_active_ticks, m.max_filter_change_nm) == (2, 12.5)
    # the impact's figures are filled in later by the simulator
    assert math.isnan(m.impact_energy_loss_j) and math.isnan(m.energy_residual_j)
    assert m.landing == ""
    assert m.old_support_lifts_off


def test_a_single_tick_has_no_chattering() -> None:
    m = synthetic_step(
        t=np.array([0.0]),
        error=np.full((1, 8), 0.1),
        tracked=np.ones((1, 8), dtype=bool),
        torque=np.full((1, 8), 3.0),
        normal_force=np.array([700.0]),
        friction_ratio=np.array([0.1]),
        cop_margin=np.array([0.01]),
        sliding_violations=np.array([0]),
        duration=DT,
    )
    assert m.chattering_nm_per_s == 0.0
    assert m.duration == DT
    assert m.mean_abs_error_rad == pytest.approx(0.1)
    assert m.rms_torque_nm == pytest.approx(3.0)


def test_nothing_tracked_gives_zero_errors() -> None:
    m = synthetic_step(tracked=np.zeros((4, 8), dtype=bool))
    assert m.mean_abs_error_rad == m.max_abs_error_rad == m.rms_torque_nm == 0.0
    assert m.peak_torque_nm == 5.0


def run_metrics(step: StepMetrics) -> RunMetrics:
    return RunMetrics(
        status="infeasible-contact",
        reason="step 1 (kick) at t=3.100 s: CoP outside",
        steps=(step, replace(step, index=3, impact_energy_loss_j=np.float64(1.34))),
        steps_completed=np.int64(2),  # type: ignore[arg-type]
        distance_m=np.float64(1.055),
        sim_time_s=4.0,
        wall_time_s=1.5,
        min_normal_force_n=float("nan"),
        max_friction_ratio=float("inf"),
        min_cop_margin_m=-0.01,
        contact_violation="step 1 (kick)",
        infeasible_contact_ticks=3,
        sliding_violation_ticks=3,
        control_ticks=2000,
        extra={"old_toe_z": [np.float64(0.009), np.float64(-np.inf)], "lifts": np.bool_(False)},
    )


def test_to_dict_is_json_with_nan_as_none() -> None:
    data = run_metrics(synthetic_step()).to_dict()
    text = json.dumps(data, allow_nan=False)  # raises on nan/inf or numpy scalars left over
    back = json.loads(text)
    assert back == data
    assert back["status"] == "infeasible-contact"
    assert back["min_normal_force_n"] is None and back["max_friction_ratio"] is None
    assert back["steps_completed"] == 2 and back["distance_m"] == 1.055
    assert back["extra"] == {"old_toe_z": [0.009, None], "lifts": False}
    steps = back["steps"]
    assert [s["index"] for s in steps] == [2, 3]
    assert steps[0]["impact_energy_loss_j"] is None
    assert steps[1]["impact_energy_loss_j"] == 1.34
    assert steps[0]["mean_abs_error_rad"] == pytest.approx((0.8 - 0.03) / 30)
    assert steps[0]["max_abs_error_rad"] == pytest.approx(0.04)
    assert steps[0]["touchdown"] is True


def test_contact_figures_of_no_regular_tick_are_nan() -> None:
    """A step cut short before any regular tick (an impact at once) has no contact figures."""
    m = synthetic_step(
        normal_force=np.array([]), friction_ratio=np.array([]), cop_margin=np.array([])
    )
    assert math.isnan(m.min_normal_force_n) and math.isnan(m.max_friction_ratio)
    assert math.isnan(m.min_cop_margin_m)
