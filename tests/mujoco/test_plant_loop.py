"""The closed loop on the MuJoCo plant: it walks, and with the toe held it is the ideal plant's."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from biped9.errors import ParameterError
from biped9.mujoco.plant_loop import mujoco_settings, walk_mujoco
from biped9.mujoco.validation import first_step_agreement
from biped9.sim.config import WalkConfig
from biped9.sim.simulator import walk


def test_timestep_must_divide_the_control_period() -> None:
    config = WalkConfig(steps=1)
    settings = dataclasses.replace(mujoco_settings(config), timestep_s=0.0015)
    with pytest.raises(ParameterError, match="must divide the control period"):
        walk_mujoco(config, settings)


def test_default_floor_is_stiff_and_held() -> None:
    settings = mujoco_settings(WalkConfig(friction=0.6))
    assert settings.friction == 0.6 and settings.stance == "held"
    assert settings.solref[0] >= 2 * settings.timestep_s  # MuJoCo's own stability bound


@pytest.fixture(scope="module")
def one_step() -> tuple:
    """One step of the nominal robot on both plants, recorded."""
    config = WalkConfig(steps=1)
    return walk(config), walk_mujoco(config, mujoco_settings(config))


@pytest.mark.slow
def test_held_stance_reproduces_the_ideal_step(one_step: tuple) -> None:
    """Validation: the toe welded, MuJoCo's step is the ideal plant's (docs/contact.md)."""
    ideal, mujoco = one_step
    assert ideal.metrics.status == mujoco.metrics.status == "ok"
    row = first_step_agreement(ideal, mujoco)
    # measured 3.5e-5 rad at the default floor (4 ms), 8.8e-6 at 2 ms: docs/contact.md
    assert row["max_joint_difference_rad"] < 1e-4
    assert abs(row["touchdown_difference_s"]) <= 0.001  # one MuJoCo step
    step = mujoco.metrics.steps[0]
    assert step.max_abs_error_rad < 2 * ideal.metrics.steps[0].max_abs_error_rad
    assert row["penetration_m"] < 5e-5  # measured 0.014 mm


@pytest.mark.slow
def test_floor_figures_are_physical(one_step: tuple) -> None:
    _, mujoco = one_step
    trajectory = mujoco.trajectory
    weight = 75.76 * 9.81
    # the ground carries the robot: over the step the mean vertical reaction is its weight
    F_z = trajectory.wrench[:, 1]
    assert np.mean(F_z) == pytest.approx(weight, rel=0.02)
    floor = mujoco.metrics.extra["floor"]
    assert floor["foot_rotation_rad"][0] < 1e-3 and floor["slip_m"][0] < 1e-3
    assert mujoco.metrics.max_friction_ratio < 0.8  # within the cone: MuJoCo's own
    assert mujoco.metrics.steps[0].touchdown


@pytest.mark.slow
def test_nominal_robot_walks_five_steps_with_the_ideal_plant_s_errors() -> None:
    """Issue 12's acceptance (within 2x), pinned tighter to catch a regression.

    Measured (scripts/mujoco_landing.py, docs/contact.md): step 1 1.04x in the mean and 1.00x
    at the peak; steps 2-5 0.79-1.19x in the mean and 0.10-0.28x at the peak (the peak is
    lower because the 48 ms after a landing are re-based); with a one-time-constant landing
    4.6-13x and 7-18x. Bounds: 1.3x the largest measured mean ratio, 0.4x at the peak.
    """
    config = WalkConfig(steps=5, record=False)
    ideal, result = walk(config).metrics, walk_mujoco(config).metrics
    assert result.status == "ok", result.reason
    assert result.steps_completed == 5
    assert result.distance_m > 2.0
    first, *later = zip(result.steps, ideal.steps, strict=True)
    assert first[0].mean_abs_error_rad < 1.1 * first[1].mean_abs_error_rad
    assert first[0].max_abs_error_rad < 1.1 * first[1].max_abs_error_rad
    for on_mujoco, on_ideal in later:
        assert on_mujoco.mean_abs_error_rad < 1.3 * on_ideal.mean_abs_error_rad
        assert on_mujoco.max_abs_error_rad < 0.4 * on_ideal.max_abs_error_rad
    assert result.extra["mujoco"]["landing_s"] == pytest.approx(0.048)
    assert result.extra["mujoco"]["contact_filter"] is False  # the held toe runs without it


@pytest.mark.slow
def test_a_toe_first_landing_is_re_based_as_the_controller_sees_it() -> None:
    """A robot of the paper's box (sweep seed 0, sample 7) lands on its toe tip B: re-based on
    the raw joints instead of its foot as if flat, its first tick asked 2.3 kN m of the knee and
    the walk diverged 3 ms after the touchdown (t = 2.059 s)."""
    from biped9.model import PAPER_ERRORS
    from biped9.sweep import SweepSpec

    spec = SweepSpec(levels=(1.0,), controllers=("smc",), samples=8, steps=2, box=PAPER_ERRORS)
    config = spec.cases()[7].walk_config()
    result = walk_mujoco(config).metrics
    assert result.status == "ok", result.reason
    assert result.steps[0].landing == "right_B"  # step 1 ends toe first
    assert result.steps[1].peak_torque_nm < 300.0


@pytest.mark.parametrize("window", [-1.0, float("inf"), float("nan"), True])
def test_the_landing_window_must_be_a_finite_number(window: object) -> None:
    with pytest.raises(ParameterError, match="landing_time_constants must be a finite number"):
        walk_mujoco(WalkConfig(steps=1), landing_time_constants=window)  # type: ignore[arg-type]


@pytest.mark.slow
def test_agreement_needs_recorded_walks(one_step: tuple) -> None:
    ideal, mujoco = one_step
    unrecorded = dataclasses.replace(mujoco, trajectory=None)
    with pytest.raises(ParameterError, match="must be recorded"):
        first_step_agreement(ideal, unrecorded)


def test_a_free_stance_walk_ends_with_its_floor_s_outcome() -> None:
    """On the soft floor the free stance's flat sole is not exactly at 0 (its metatarsal off
    by ~1e-4 rad): the contact filter still runs, and the walk ends with what the floor did
    (the nominal robot slips at 16 ms, docs/contact.md), not with an exception."""
    config = WalkConfig(steps=1)
    result = walk_mujoco(config, dataclasses.replace(mujoco_settings(config), stance="free"))
    assert result.metrics.status == "slipped", result.metrics.reason
    assert result.trajectory is not None and len(result.trajectory.t) >= 5  # past its 2nd tick
