"""The synthesized steps are dynamically feasible: the ground can give the wrench they need.

Along the nominal references (j, j', j'') of every synthesized step, the ground reaction at the
support foot (`GroundReactionModel`) has F_z > 0, a friction ratio below 0.8 and its centre of
pressure inside the support ([A, B] foot flat, [M, B] in the kick) shrunk by the pattern's
``cop_margin``, which is what the synthesis clamps it to.
"""

from __future__ import annotations

import numpy as np
import pytest

from biped9.errors import Biped9Error
from biped9.gait.pattern import GaitPattern
from biped9.gait.step_reference import StepPlan, StepReference, build_step, task_from_joints
from biped9.gait.synthesis import (
    ANKLE,
    KICK,
    StepDynamics,
    free_start,
    integrate_to_touchdown,
    synthesize_step,
    with_integrated_curves,
)
from biped9.gait.touchdown import solve_touchdown
from biped9.gait.walking_reference import WalkingReference
from biped9.hybrid.ground_reaction import GroundReactionModel
from biped9.model import Robot, other_side

DT_SYNTHESIS = 2e-3
FRICTION = 0.8
#: Measured synthesized durations [s] (the paper plans 1.3 s and 2.0 s; the synthesis lands
#: when the swing sole reaches the ground: the first step takes 2.056 s, ~0.76 s longer, the
#: later ones 1.91-1.95 s, ~0.07 s shorter).
FIRST_STEP_S = 2.056
LATER_STEPS_S = (1.90, 1.96)


def knot_times(step: StepReference) -> np.ndarray:
    """The synthesis samples: the knots of the integrated ankle curve (step-local) [s]."""
    return np.array([k.t for k in step.curves[1].knots])


def reactions(
    robot: Robot, step: StepReference, t: np.ndarray, pattern: GaitPattern
) -> dict[str, np.ndarray]:
    """Ground reaction along the reference at step-local times t, with the phase of each."""
    model = GroundReactionModel(robot, step.support)
    j, jd, jdd = step.evaluate(step.t_start + t)
    t_kick = step.kick_start - step.t_start
    rows = []
    for k, tk in enumerate(t):
        phase = "kick" if tk >= t_kick - 1e-9 else "foot_flat"
        reaction = model.reaction(j[k], jd[k], jdd[k], phase)
        shrunk = pattern.cop_margin * model.intervals[phase].length
        rows.append(
            (reaction.force[1], reaction.friction_ratio, reaction.cop_margin - shrunk, reaction.cop)
        )
    normal, friction, margin, cop = np.array(rows).T
    return {"normal": normal, "friction": friction, "margin": margin, "cop": cop}


def sole_height(robot: Robot, step: StepReference, t: float) -> float:
    """Lowest z of the swing sole (A or B) at step-local time t [m]."""
    kick = robot.model(step.support, "kick")
    j = step.evaluate(step.t_start + t)[0]
    return min(kick.frame_position(j, f"{other_side(step.support)}_{p}")[1] for p in "AB")


@pytest.fixture(scope="module")
def at_knots(robot: Robot, walking: WalkingReference) -> list[dict[str, np.ndarray]]:
    return [reactions(robot, s, knot_times(s), walking.pattern) for s in walking.steps]


def test_every_synthesized_step_is_checked(walking: WalkingReference) -> None:
    assert len(walking.steps) >= 3
    assert [s.support for s in walking.steps[:3]] == ["left", "right", "left"]


def test_cop_inside_the_shrunk_support_at_the_synthesis_samples(
    at_knots: list[dict[str, np.ndarray]],
) -> None:
    for index, r in enumerate(at_knots):
        assert r["margin"].min() > -1e-9, f"step {index}"


def test_normal_force_positive_and_friction_below_limit(
    at_knots: list[dict[str, np.ndarray]], robot: Robot
) -> None:
    weight = robot.total_mass * 9.81
    for index, r in enumerate(at_knots):
        # measured: F_z >= 410 N (0.55 m g), friction ratio <= 0.50
        assert r["normal"].min() > 0.5 * weight, f"step {index}"
        assert r["friction"].max() < FRICTION, f"step {index}"
        assert r["normal"].max() < 1.5 * weight, f"step {index}"


def test_kick_cop_sits_at_its_place_on_the_toe(
    at_knots: list[dict[str, np.ndarray]], robot: Robot, walking: WalkingReference
) -> None:
    """In the kick the robot falls forward with the CoP held at kick_cop of the toe from M."""
    B = float(robot.foot("left").B[0])
    for step, r in zip(walking.steps, at_knots, strict=True):
        kick = knot_times(step) >= step.kick_start - step.t_start - 1e-9
        np.testing.assert_allclose(r["cop"][kick], walking.pattern.kick_cop * B, atol=1e-9)


@pytest.mark.parametrize("index", [0, 1, 2])
def test_cop_between_the_samples(robot: Robot, walking: WalkingReference, index: int) -> None:
    """Between the 2 ms samples too, except across the kick start: a C2 curve cannot jump in
    acceleration, so in the one interval before the heel rises the foot-flat CoP is off the
    shrunk interval, yet still under the foot."""
    step = walking.steps[index]
    t = np.arange(0.0, step.duration, 2.5e-4)
    r = reactions(robot, step, t, walking.pattern)
    t_kick = step.kick_start - step.t_start
    smear = (t > t_kick - DT_SYNTHESIS - 1e-9) & (t < t_kick - 1e-9)
    assert r["margin"][~smear].min() > -1e-3 * 0.206  # 0.1 % of the foot
    shrunk = walking.pattern.cop_margin * 0.206
    assert (r["margin"][smear] + shrunk).min() > 0.0
    assert r["normal"].min() > 0.0
    assert r["friction"].max() < FRICTION


def test_step_durations(robot: Robot, walking: WalkingReference) -> None:
    """Touchdown is located inside the synthesis step: the sole reaches the ground there."""
    first, *steady = walking.steps
    assert first.duration == pytest.approx(FIRST_STEP_S, abs=3 * DT_SYNTHESIS)
    for step in steady:
        assert LATER_STEPS_S[0] < step.duration < LATER_STEPS_S[1]
    for step in walking.steps:
        landing = sole_height(robot, step, step.duration)
        assert abs(landing) < 1e-7
        assert sole_height(robot, step, step.duration - DT_SYNTHESIS) > 0.0


def test_landing_pose_is_the_solved_touchdown(walking: WalkingReference) -> None:
    """The integrated kick lands at the solved kick angle, within one sample of its rate.

    (Or slightly before it, when the support ankle has not quite returned to 90 deg: measured
    -4.5e-4 .. +1.8e-3 rad from the solved angle.)
    """
    solved = walking.touchdown.kick_angle
    for step in walking.steps:
        j, jd, _ = step.evaluate(step.t_start + step.duration)
        assert -1e-3 < j[0] - solved < jd[0] * DT_SYNTHESIS * 1.01
        assert jd[0] > 0.8  # still falling forward: measured 0.92-0.97 rad/s
        # trunk upright (the hip cancels the kick), support knee straight, swing leg as solved
        assert j[2] == 0.0
        assert float(np.sum(j[:4])) == pytest.approx(0.0, abs=1e-12)
        np.testing.assert_allclose(j[4:], walking.touchdown.joints[4:], atol=1e-12)


def test_kick_start_time(walking: WalkingReference) -> None:
    pattern = walking.pattern
    assert walking.steps[0].kick_start == pytest.approx(
        pattern.kick_start_time * pattern.first_step_duration
    )
    for step in walking.steps[1:]:
        assert step.kick_start == pytest.approx(pattern.kick_start_time * pattern.step_duration)


@pytest.mark.slow
@pytest.mark.parametrize("com_lead", [0.0, -0.05])
def test_kick_refused_when_the_cog_is_not_ahead_of_M(robot: Robot, com_lead: float) -> None:
    pattern = GaitPattern(com_lead=com_lead)
    touchdown = solve_touchdown(robot, pattern)
    with pytest.raises(Biped9Error, match=r"kick cannot start at t=0\.936 s.*raise com_lead"):
        synthesize_step(robot, pattern, StepPlan.from_upright("left", touchdown.joints, pattern))


# --- the synthesis' parts ---------------------------------------------------------------------
def test_the_free_coordinates_start_at_the_plan_s_kick_and_ankle() -> None:
    rng = np.random.default_rng(5)
    j, jd = rng.uniform(-0.3, 0.3, 8), rng.uniform(-1.0, 1.0, 8)
    q, v = free_start(StepPlan("left", 0.0, 2.0, j, jd, np.zeros(8)))
    np.testing.assert_array_equal(q, task_from_joints(j)[[KICK, ANKLE]])
    np.testing.assert_array_equal(v, task_from_joints(jd)[[KICK, ANKLE]])


def test_the_integrated_curves_pass_through_the_samples_and_end_the_step() -> None:
    plan = StepPlan("right", 3.0, 2.0, np.zeros(8), np.zeros(8), np.zeros(8))
    designed = build_step(plan, GaitPattern())
    times = [0.0, 0.5, 1.0, 1.5, 1.8]
    samples = [
        (s, np.array([s**2, -s]), np.array([2 * s, -1.0]), np.array([2.0, 0.0])) for s in times
    ]
    step = with_integrated_curves(designed, samples)
    assert (step.support, step.t_start, step.kick_start) == ("right", 3.0, designed.kick_start)
    assert step.duration == 1.8
    for index in (KICK, ANKLE):
        knots = [(k.t, k.q, k.qd, k.qdd) for k in step.curves[index].knots]
        assert knots == [(s, q[index], v[index], a[index]) for s, q, v, a in samples]
    assert step.curves[2:] == designed.curves[2:]  # the designed curves are kept as they are


@pytest.mark.slow
def test_the_first_step_integrates_from_rest_to_the_sole_s_touchdown(robot: Robot) -> None:
    pattern = GaitPattern()
    plan = StepPlan.from_upright("left", solve_touchdown(robot, pattern).joints, pattern)
    designed = build_step(plan, pattern)
    dynamics = StepDynamics.of(robot, pattern, designed)
    t_kick = designed.kick_start - plan.t_start
    samples = integrate_to_touchdown(dynamics, plan, t_kick, DT_SYNTHESIS)
    times = np.array([s[0] for s in samples])
    np.testing.assert_allclose(np.diff(times[:-1]), DT_SYNTHESIS, rtol=0, atol=1e-12)
    assert 0.0 < times[-1] - times[-2] <= DT_SYNTHESIS
    assert times[-1] == pytest.approx(FIRST_STEP_S, abs=3 * DT_SYNTHESIS)
    np.testing.assert_array_equal(samples[0][1], np.zeros(2))
    np.testing.assert_array_equal(samples[0][2], np.zeros(2))
    # foot flat: the metatarsal is locked until the heel rises, then the kick turns it
    flat = times < t_kick - 1e-12
    assert all(s[1][KICK] == 0.0 for s, f in zip(samples, flat, strict=True) if f)
    assert samples[-1][1][KICK] > 0.5 * task_from_joints(plan.touchdown_joints)[KICK]
    # the last sample is the touchdown: the swing sole on the ground, above it one sample before
    step = with_integrated_curves(designed, samples)
    assert abs(sole_height(robot, step, times[-1])) < 1e-7
    assert sole_height(robot, step, times[-2]) > 0.0
