"""The references of a whole walk: continuous across steps, rates through the impact maps, and
the steps converging to one steady step."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from biped9.errors import ParameterError
from biped9.gait.pattern import GaitPattern
from biped9.gait.walking_reference import (
    WalkingReference,
    build_walking_reference,
    cached_walking_reference,
    post_impact_start,
)
from biped9.model import Robot, RobotParameters, other_side

#: The build's convergence tolerance on the touchdown rate [rad/s].
TOLERANCE = 1e-3


def touchdown_rates(walking: WalkingReference) -> np.ndarray:
    """Support metatarsal rate at touchdown of every synthesized step [rad/s]."""
    return np.array([s.evaluate(s.t_start + s.duration)[1][0] for s in walking.steps])


def test_first_step_from_upright_at_rest(walking: WalkingReference) -> None:
    j, jd = walking.start_state(0)
    np.testing.assert_array_equal(j, np.zeros(8))
    np.testing.assert_array_equal(jd, np.zeros(8))
    assert walking.first is walking.steps[0]
    assert walking.steady is walking.steps[-1]


def test_supports_alternate(walking: WalkingReference) -> None:
    supports = [walking.step(k).support for k in range(2 * len(walking.steps) + 1)]
    assert supports[0] == "left"
    assert all(other_side(a) == b for a, b in itertools.pairwise(supports))
    # beyond the synthesized steps the steady step's curves are reused
    assert walking.step(len(walking.steps) + 3).curves is walking.steady.curves


def test_negative_step_index_raises(walking: WalkingReference) -> None:
    with pytest.raises(ParameterError, match=r"step index must be >= 0, got -1"):
        walking.step(-1)


def test_next_step_starts_from_the_relabelled_touchdown(
    robot: Robot, walking: WalkingReference
) -> None:
    """Start pose of step k+1 = touchdown pose of step k in the reversed chain, j' = -j[::-1];
    its start rates = the nominal post-impact rates (the walk's own exchange), relabelled the
    same way, for every pair of synthesized steps."""
    assert len(walking.steps) >= 3
    for k in range(len(walking.steps) - 1):
        _check_next_step_start(robot, walking, k)


def _check_next_step_start(robot: Robot, walking: WalkingReference, k: int) -> None:
    step, following = walking.step(k), walking.step(k + 1)
    j_end = step.evaluate(step.t_start + step.duration)[0]
    j_next, jd_next = walking.start_state(k + 1)
    np.testing.assert_allclose(j_next, -j_end[::-1], atol=1e-14)
    j_post, jd_post = post_impact_start(robot, step, "flat")
    np.testing.assert_allclose(j_post, -j_end[::-1], atol=1e-14)
    np.testing.assert_allclose(jd_next, jd_post, atol=1e-13)
    assert following.support == other_side(step.support)


def test_reused_steady_step_is_continuous_to_the_convergence_residual(
    robot: Robot, walking: WalkingReference
) -> None:
    """After the synthesized steps the steady one repeats: its start was made from the step
    before it, so the seam is continuous only up to how far the steps have converged
    (measured 3.5e-5 rad, 4.0e-3 rad/s)."""
    n = len(walking.steps)
    step = walking.step(n - 1)
    j_end = step.evaluate(step.t_start + step.duration)[0]
    j_next, jd_next = walking.start_state(n)
    _, jd_post = post_impact_start(robot, step, "flat")
    np.testing.assert_allclose(j_next, -j_end[::-1], atol=1e-4)
    np.testing.assert_allclose(jd_next, jd_post, atol=1e-2)


def test_the_flat_landing_leaves_the_new_sole_at_rest(
    robot: Robot, walking: WalkingReference
) -> None:
    """ "flat" stops the landing sole's A, M and B together: the new support starts at rest on
    the ground (its metatarsal and ankle rates are the shin's only). "paper" stops them one
    after the other, toe, heel, metatarsal (eqs. 4, 6): the toe bounces off again, the new
    support's metatarsal turning at -3.3 rad/s, so the walk's references use "flat"."""
    for step in walking.steps[:3]:
        flat = post_impact_start(robot, step, "flat")
        paper = post_impact_start(robot, step, "paper")
        np.testing.assert_allclose(flat[0], paper[0], atol=1e-15)  # the pose does not jump
        assert abs(flat[1][0]) < 1e-9
        assert paper[1][0] < -2.0


def test_steady_steps_agree(walking: WalkingReference) -> None:
    """The later steps repeat one another (condition 8): touchdown rates within 0.6 %, durations
    within 10 ms (measured: rates 0.8686-0.8728 rad/s over the last three, durations
    1.9498 and 1.9444 s for the last two)."""
    rates = touchdown_rates(walking)[-3:]
    durations = np.array([s.duration for s in walking.steps[-2:]])
    assert np.ptp(rates) < 6e-3
    assert np.ptp(durations) < 1e-2
    assert rates.mean() == pytest.approx(0.871, abs=0.01)


def test_steps_converged_to_the_build_tolerance(walking: WalkingReference) -> None:
    rates = touchdown_rates(walking)
    assert abs(rates[-1] - rates[-2]) < TOLERANCE
    assert walking.converged


def test_cached_reference_is_built_once(
    nominal: RobotParameters, walking: WalkingReference
) -> None:
    assert cached_walking_reference(nominal, GaitPattern()) is walking
    assert cached_walking_reference(nominal, GaitPattern(), "left", "flat") is walking


def test_at_least_one_step_after_the_first(robot: Robot) -> None:
    with pytest.raises(ParameterError, match="max_steps must be >= 1, got 0"):
        build_walking_reference(robot, max_steps=0)
