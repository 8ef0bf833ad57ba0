"""What every walk's log keeps: a tick's row, the first failure, the run's figures."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import pytest

from biped9.hybrid.contacts import CONTACT_POINTS
from biped9.sim.run_log import RunLog


@dataclass
class Step:
    index: int
    support: str


def record_one_tick(log: RunLog) -> None:
    j, jd = np.arange(8.0), -np.arange(8.0)
    log.record_tick(
        0.002,
        Step(0, "left"),
        "foot_flat",
        (j, jd),
        (j + 0.1, jd + 0.1),
        np.full(8, 3.0),
        np.ones(8, bool),
        (np.array([1.0, 700.0, -2.0]), 0.01, 0.05, 0.2),
        (np.zeros(11), np.ones(11)),
        {"left_A", "left_B"},
        {"left_A": np.array([1.0, 300.0]), "left_M": np.array([0.0, 0.0])},
        violations=2,
        filter_change=0.5,
    )


def test_a_tick_s_row_has_every_field_and_the_contacts_in_their_order() -> None:
    log = RunLog(record_world=True)
    record_one_tick(log)
    rows = log.recorder.arrays()
    assert rows["step"].tolist() == [0] and rows["support"].tolist() == ["left"]
    assert rows["contact"][0].tolist() == [p in ("left_A", "left_B") for p in CONTACT_POINTS]
    forces = rows["contact_force"][0]
    assert forces[CONTACT_POINTS.index("left_A")].tolist() == [1.0, 300.0]
    assert np.count_nonzero(forces) == 2
    assert rows["cop_margin"].tolist() == [0.05] and rows["regular"].tolist() == [True]
    np.testing.assert_array_equal(rows["v_world"][0], np.ones(11))


def test_the_world_is_kept_only_on_request() -> None:
    log = RunLog(record_world=False)
    record_one_tick(log)
    assert log.recorder.rows["q_world"] == [None] and log.recorder.rows["v_world"] == [None]
    metrics, trajectory = log.run_result(
        time.perf_counter(), 0.0, "ok", "", contact_violation="", infeasible_contact_ticks=0
    )
    assert trajectory is None
    assert metrics.control_ticks == 1 and metrics.sliding_violation_ticks == 1
    assert metrics.filter_active_ticks == 1


def test_the_first_failure_is_the_one_kept() -> None:
    log = RunLog(record_world=False)
    assert log.ok
    log.fail("fell", "first")
    log.fail("diverged", "second")
    assert (log.status, log.reason) == ("fell", "first") and not log.ok


def test_a_run_without_ticks_has_no_figures() -> None:
    log = RunLog(record_world=True)
    log.max_penetration = 1e-4
    metrics, _ = log.run_result(
        time.perf_counter(),
        0.0,
        "fell",
        "at once",
        contact_violation="",
        infeasible_contact_ticks=0,
    )
    assert (metrics.status, metrics.reason, metrics.control_ticks) == ("fell", "at once", 0)
    assert metrics.sim_time_s == 0.0 and np.isnan(metrics.min_normal_force_n)
    assert metrics.max_penetration_m == 1e-4


def test_a_run_needs_its_plant_s_own_fields() -> None:
    with pytest.raises(TypeError, match="contact_violation"):
        RunLog(record_world=False).run_result(time.perf_counter(), 0.0, "ok", "")
