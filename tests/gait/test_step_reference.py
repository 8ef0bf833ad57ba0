"""The references of one step: task angles, exact derivatives, and the walking pattern's rules
along the nominal references (swing foot above ground, trunk upright, support knee straight,
swing leg at 27/27 deg before touchdown)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.errors import ParameterError
from biped9.gait.pattern import GaitPattern
from biped9.gait.step_reference import (
    StepPlan,
    StepReference,
    build_step,
    joints_from_task,
    task_from_joints,
)
from biped9.gait.walking_reference import WalkingReference
from biped9.model import Robot, other_side

#: Steps of the walk checked (the first, the second, and steady ones).
STEPS = range(4)
#: Fine sampling of a step [s] (the synthesis samples every 2 ms).
DT_FINE = 5e-4
#: How far the swing sole may be below the ground [m]: before lift-off the old support toe sinks
#: with its post-impact rate (-2 mm/s at B, the impact map's), about 1.3 mm in the reference; in
#: the walk the ground holds it (the simulator's unilateral ground before lift-off).
GROUND_TOLERANCE_M = 1.5e-3
#: The synthesis grid [s].
DT_SYNTHESIS = 2e-3
seeds = st.integers(min_value=0, max_value=2**32 - 1)


def planned_duration(index: int, pattern: GaitPattern) -> float:
    return pattern.first_step_duration if index == 0 else pattern.step_duration


def fine_times(step: StepReference) -> np.ndarray:
    return np.append(np.arange(0.0, step.duration, DT_FINE), step.duration)


def swing_sole(robot: Robot, step: StepReference, j: np.ndarray) -> np.ndarray:
    """(N, 2): lowest z of the swing sole (A or B) and x of its heel A, support-rooted [m]."""
    kick = robot.model(step.support, "kick")
    swing = other_side(step.support)
    A, B = (kick.frame_id(f"{swing}_{p}") for p in "AB")
    out = np.empty((len(j), 2))
    for k, jj in enumerate(j):
        pin.forwardKinematics(kick.model, kick.data, jj)
        pA = pin.updateFramePlacement(kick.model, kick.data, A).translation
        pB = pin.updateFramePlacement(kick.model, kick.data, B).translation
        out[k] = min(pA[2], pB[2]), pA[0]
    return out


@pytest.fixture(scope="module")
def sampled(
    robot: Robot, walking: WalkingReference
) -> dict[int, tuple[StepReference, np.ndarray, np.ndarray, np.ndarray]]:
    """Per step: (reference, t, j, swing sole (z, x_A)) on the fine grid."""
    out = {}
    for index in STEPS:
        step = walking.step(index)
        t = fine_times(step)
        j = step.evaluate(t)[0]
        out[index] = (step, t, j, swing_sole(robot, step, j))
    return out


# --- task angles ----------------------------------------------------------------------------
@settings(max_examples=20, deadline=None)
@given(seed=seeds)
def test_task_angles_are_the_link_pitches(robot: Robot, seed: int) -> None:
    """Task angles 3..7 are the absolute pitches of the trunk and the swing leg's links."""
    j = np.random.default_rng(seed).uniform(-1.0, 1.0, 8)
    task = task_from_joints(j)
    np.testing.assert_allclose(task[:3], j[:3], atol=1e-15)
    kick = robot.model("left", "kick")
    for i, frame in enumerate(("trunk_top", "right_thigh", "right_shin", "right_heel")):
        pitch = kick.frame_pitch(j, frame)
        assert np.cos(pitch - task[3 + i]) == pytest.approx(1.0, abs=1e-12), frame
    assert np.cos(kick.frame_pitch(j, "right_toe") - task[7]) == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(joints_from_task(task), j, atol=1e-14)
    # rates map the same way (linear), and (N, 8) stacks are mapped row by row
    stack = np.stack([j, 2 * j])
    np.testing.assert_allclose(task_from_joints(stack)[1], 2 * task, atol=1e-14)


@pytest.mark.parametrize("name", ["start_joints", "start_rates", "touchdown_joints"])
def test_a_plan_refuses_wrong_shapes(name: str) -> None:
    arguments = {"start_joints": np.zeros(8), "start_rates": np.zeros(8)}
    arguments["touchdown_joints"] = np.zeros(8)
    arguments[name] = np.zeros(7)
    with pytest.raises(ParameterError, match=rf"expected {name} of shape \(8,\), got \(7,\)"):
        StepPlan("left", 0.0, 2.0, **arguments)


def test_the_first_plan_starts_upright_at_rest() -> None:
    pattern = GaitPattern()
    touchdown = np.linspace(-0.2, 0.3, 8)
    plan = StepPlan.from_upright("right", touchdown, pattern)
    assert (plan.support, plan.t_start, plan.duration) == ("right", 0.0, 1.3)
    assert plan.duration == pattern.first_step_duration and plan.first_step
    np.testing.assert_array_equal(plan.start_joints, np.zeros(8))
    np.testing.assert_array_equal(plan.start_rates, np.zeros(8))
    assert plan.touchdown_joints is touchdown
    assert not StepPlan("left", 1.0, 2.0, touchdown, touchdown, touchdown).first_step


def test_designed_step_goes_from_start_state_to_touchdown(walking: WalkingReference) -> None:
    """build_step's curves start at the start state (pose and rates) and end at touchdown."""
    rng = np.random.default_rng(3)
    start, rates = rng.uniform(-0.3, 0.3, 8), rng.uniform(-1.0, 1.0, 8)
    pattern = GaitPattern()
    step = build_step(StepPlan("right", 4.0, 2.0, start, rates, walking.touchdown.joints), pattern)
    j, jd, _ = step.evaluate(4.0)
    np.testing.assert_allclose(j, start, atol=1e-14)
    np.testing.assert_allclose(jd, rates, atol=1e-14)
    j_end, jd_end, _ = step.evaluate(step.t_end)
    np.testing.assert_allclose(j_end[1:], walking.touchdown.joints[1:], atol=1e-14)
    # the designed kick arrives at the touchdown angle still rising (the forward fall)
    assert j_end[0] == pytest.approx(walking.touchdown.kick_angle, abs=1e-14)
    assert jd_end[0] == pytest.approx(pattern.kick_rate_touchdown, abs=1e-14)
    assert step.kick_start == pytest.approx(4.0 + pattern.kick_start_time * 2.0)


# --- derivatives ----------------------------------------------------------------------------
@pytest.mark.parametrize("index", STEPS)
def test_reference_derivatives_equal_finite_differences(
    walking: WalkingReference, index: int
) -> None:
    step = walking.step(index)
    t = np.linspace(0.0, step.duration, 173)[1:-1] + 1.234e-4  # off the synthesis grid
    delta = 1e-6
    j_minus, jd_minus, _ = step.evaluate(t - delta)
    j_plus, jd_plus, _ = step.evaluate(t + delta)
    _, jd, jdd = step.evaluate(t)
    np.testing.assert_allclose(jd, (j_plus - j_minus) / (2 * delta), rtol=1e-6, atol=1e-7)
    np.testing.assert_allclose(jdd, (jd_plus - jd_minus) / (2 * delta), rtol=1e-5, atol=1e-5)


# --- the walking pattern along the nominal references -----------------------------------------
@pytest.mark.parametrize("index", STEPS)
def test_swing_foot_stays_above_ground_until_touchdown(sampled: dict, index: int) -> None:
    step, t, _, sole = sampled[index]
    z, x_heel = sole[:, 0], sole[:, 1]
    assert z[:-1].min() > -GROUND_TOLERANCE_M
    # once lifted (5 mm, the simulator's lift-off height) it stays clear of the ground until the
    # last synthesis interval, when it comes down onto it
    lifted = np.argmax(z > 0.005)
    before_landing = (t >= t[lifted]) & (t < step.duration - DT_SYNTHESIS)
    assert z[before_landing].min() > 0.0
    mid_swing = (t > 0.1 * step.duration) & (t < 0.8 * step.duration)
    assert z[mid_swing].min() > 0.02  # measured: >= 3.4 cm
    # it reaches the ground at the end, ahead of the support toe
    assert -GROUND_TOLERANCE_M < z[-1] <= 0.0
    assert x_heel[-1] > 0.4


@pytest.mark.parametrize("index", STEPS)
def test_trunk_stays_upright(sampled: dict, walking: WalkingReference, index: int) -> None:
    """The trunk's pitch, sum(j[:4]), rides out the impact's rate and is zero from mid-step."""
    _, t, j, _ = sampled[index]
    trunk = j[:, :4].sum(axis=1)
    # measured: 0 in the first step (from rest), up to 0.0255 rad right after an impact
    assert np.abs(trunk).max() < 0.03
    settled = t >= walking.pattern.knee_straight_time * planned_duration(index, walking.pattern)
    assert np.abs(trunk[settled]).max() < 1e-12


@pytest.mark.parametrize("index", STEPS)
def test_support_knee_straight_during_the_kick(sampled: dict, index: int) -> None:
    step, t, j, _ = sampled[index]
    kick = t >= step.kick_start - step.t_start
    assert kick.sum() > 100
    assert np.abs(j[kick, 2]).max() < 1e-12
    # the heel rises (the kick angle grows) and the support ankle returns to 90 deg; a steady
    # kick (measured 0.37-0.47 s) may land before ankle_return_time (0.4 s): 6.3e-4 rad short
    assert np.all(np.diff(j[kick, 0]) > 0.0)
    assert abs(j[-1, 1]) < 1e-3


@pytest.mark.parametrize("index", STEPS)
def test_swing_leg_holds_27_deg_before_touchdown(
    sampled: dict, walking: WalkingReference, index: int
) -> None:
    _, t, j, _ = sampled[index]
    pattern = walking.pattern
    T = planned_duration(index, pattern)
    hold = t >= pattern.swing_hold_time * T
    assert hold.sum() > 100
    np.testing.assert_allclose(j[hold, 4], -0.471, atol=1e-12)  # swing hip flexion qrs5
    np.testing.assert_allclose(j[hold, 5], 0.471, atol=1e-12)  # swing knee flexion qrs6
    # the swing foot parallel to the ground from swing_foot_flat_time on
    flat = t >= pattern.swing_foot_flat_time * T
    np.testing.assert_allclose(j[flat].sum(axis=1), 0.0, atol=1e-12)
