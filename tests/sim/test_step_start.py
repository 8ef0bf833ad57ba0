"""The start of a step: the start pose on the true robot, the impact-recovery blend."""

from __future__ import annotations

import numpy as np
import pytest

from biped9.hybrid.contacts import sole_height
from biped9.model import Robot, nominal_parameters
from biped9.model.perturb import scale_parameters
from biped9.sim.step_start import (
    IMPACT_RECOVERY_S,
    START_CLEARANCE_M,
    Recovery,
    standing_pose,
)


@pytest.mark.parametrize("factor", [1.05, 1.0, 0.97])
def test_the_swing_sole_starts_just_clear_of_the_ground(factor: float) -> None:
    """Longer, equal or shorter swing leg: the swing sole starts START_CLEARANCE_M up (1 mm),
    so the walk starts in single support as the references do; a leg that clears it hangs."""
    longer = {f"right_{k}": {"length": factor} for k in ("shin", "thigh")}
    robot = Robot(scale_parameters(nominal_parameters(), longer))
    j = standing_pose(robot, "left", np.zeros(8))
    lowest = sole_height(robot.model("left", "kick"), j, "right")
    if factor < 1.0:
        assert np.array_equal(j, np.zeros(8))  # hanging, well clear
        assert lowest > START_CLEARANCE_M
        return
    assert lowest == pytest.approx(START_CLEARANCE_M, abs=1e-10)
    # the swing hip flexes by a (a negative pitch), the knee by 2a, the ankle by -a
    assert j[4] < 0.0 < j[5]
    np.testing.assert_allclose([j[5], j[6]], [-2.0 * j[4], j[4]])
    assert abs(np.sum(j[4:7])) < 1e-12  # the foot stays flat (pitch -a + 2a - a = 0)


def test_a_leg_no_bend_lifts_is_left_as_it_is() -> None:
    longer = {f"right_{k}": {"length": 2.5} for k in ("shin", "thigh")}
    robot = Robot(scale_parameters(nominal_parameters(), longer))
    assert np.array_equal(standing_pose(robot, "left", np.zeros(8)), np.zeros(8))


def test_recovery_starts_at_the_measured_state_and_rejoins_the_nominal() -> None:
    dj, djd = np.full(8, 0.01), np.full(8, -0.3)
    t0 = 1.234
    recovery = Recovery(dj, djd, t0)
    off, offd, _ = recovery.offset(t0)
    np.testing.assert_allclose(off, dj)
    np.testing.assert_allclose(offd, djd)
    # C2: the blend's derivatives are the finite differences of its values
    dt = 1e-4
    times = t0 + np.arange(0.0, IMPACT_RECOVERY_S, dt)
    values = np.array([recovery.offset(t) for t in times])  # (N, 3, 8)
    np.testing.assert_allclose(
        np.gradient(values[:, 0], dt, axis=0)[1:-1], values[1:-1, 1], atol=1e-5
    )
    np.testing.assert_allclose(
        np.gradient(values[:, 1], dt, axis=0)[1:-1], values[1:-1, 2], atol=2e-3
    )
    # past the blend nothing is added
    for part in recovery.offset(t0 + IMPACT_RECOVERY_S + 1e-9):
        np.testing.assert_array_equal(part, np.zeros(8))
