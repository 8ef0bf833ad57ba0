"""The closed-loop walk: it walks the nominal robot; failure is an answer, not an exception."""

from __future__ import annotations

import numpy as np
import pytest

from biped9.model import nominal_parameters
from biped9.model.perturb import ParameterErrors, draw_parameters, scale_parameters
from biped9.sim.config import WalkConfig
from biped9.sim.simulator import walk

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def nominal_walk():  # type: ignore[no-untyped-def]
    return walk(WalkConfig(steps=2))


def test_smc_walks_the_nominal_robot_with_near_zero_error(nominal_walk) -> None:  # type: ignore[no-untyped-def]
    """Exact model, no uncertainty: the references are the nominal hybrid dynamics' own, so the
    sliding-mode controller tracks to near zero (measured 2.19e-5 / 6.67e-5 rad mean and
    5.2e-4 / 5.94e-3 rad max in steps 1 / 2; pinned to 25 %)."""
    m = nominal_walk.metrics
    assert m.status == "ok", m.reason
    assert m.steps_completed == 2
    measured = ((2.19e-5, 5.23e-4), (6.67e-5, 5.94e-3))  # (mean, max) |error| [rad] per step
    for step, (mean, peak) in zip(m.steps, measured, strict=True):
        assert step.mean_abs_error_rad == pytest.approx(mean, rel=0.25)
        assert step.max_abs_error_rad == pytest.approx(peak, rel=0.25)
        assert step.min_normal_force_n > 0.0
        assert step.min_cop_margin_m > 0.0
        assert step.max_friction_ratio < 0.8
        assert step.sliding_violation_ticks == 0  # the true model is the nominal one
        assert step.touchdown
    # one step advances the support by the solved step length, 0.528 m
    assert m.distance_m == pytest.approx(2 * 0.528, abs=0.02)


def test_trajectory_is_consistent(nominal_walk) -> None:  # type: ignore[no-untyped-def]
    tr = nominal_walk.trajectory
    n = len(tr.t)
    assert tr.joints.shape == (n, 8) and tr.q_world.shape == (n, 11)
    assert np.all(np.diff(tr.t) > 0)
    # the support alternates at the exchange, and the locked metatarsal carries no torque
    assert list(dict.fromkeys(tr.support)) == ["left", "right"]
    flat = tr.phase == "foot_flat"
    assert np.all(tr.torque[flat, 0] == 0.0) and not np.any(tr.tracked[flat, 0])
    # the world pose: the robot moves forward, the trunk stays upright
    assert tr.q_world[-1, 0] > tr.q_world[0, 0]
    assert np.abs(tr.joints[:, :4].sum(axis=1)).max() < 0.1


def test_a_robot_that_cannot_stand_is_reported_not_raised() -> None:
    # a right leg 2.5 x as long cannot stand beside the left however it bends (a 40 % longer
    # one can: it starts in a squat)
    longer = {f"right_{k}": {"length": 2.5} for k in ("shin", "thigh")}
    config = WalkConfig(steps=1, true_params=scale_parameters(nominal_parameters(), longer))
    m = walk(config).metrics
    assert m.status == "scuffed"
    assert "cannot stand" in m.reason


def test_strict_contact_stops_at_the_first_infeasible_reaction() -> None:
    # friction 0.01: the first push-off already needs more
    report = walk(WalkConfig(steps=1, friction=0.01, record=False)).metrics
    strict = walk(WalkConfig(steps=1, friction=0.01, contact="strict", record=False)).metrics
    assert report.status == strict.status == "infeasible-contact"
    assert report.infeasible_contact_ticks > strict.infeasible_contact_ticks == 1
    assert strict.sim_time_s < report.sim_time_s


def test_without_recording_only_metrics_come_back() -> None:
    result = walk(WalkConfig(steps=1, controller="computed-torque", record=False))
    assert result.trajectory is None
    assert result.metrics.status == "ok"


def test_the_paper_s_upper_corner_walks_within_its_errors() -> None:
    """45 % box, every parameter at its upper bound: the paper reports 0.017 rad in step 1 and
    0.062 in step 2 (docs/walking.md); measured 0.00689 / 0.00652, pinned to 15 %, and a feasible
    ground reaction throughout."""
    true = draw_parameters(
        nominal_parameters(), ParameterErrors(0.45, 0.45, 0.10, 0.20), 0, "upper"
    )
    m = walk(WalkConfig(steps=2, true_params=true, record=False)).metrics
    assert m.status == "ok", m.reason
    assert m.steps[0].mean_abs_error_rad == pytest.approx(0.00689, rel=0.15)
    assert m.steps[1].mean_abs_error_rad == pytest.approx(0.00652, rel=0.15)
