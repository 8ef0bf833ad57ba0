"""The swing sole's leveling: pitches the controller can measure on any robot, and an integral
action that brings them to the reference's."""

from __future__ import annotations

import numpy as np
import pytest
from drawn_robots import drawn_robot
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.control.sole_leveling import (
    LEVELING_GAIN,
    SWING_FOOT_JOINTS,
    SoleLeveling,
    sole_pitches,
)
from biped9.model import Robot

seeds = st.integers(0, 2**31 - 1)


@settings(max_examples=10, deadline=None)
@given(seed=seeds, symmetric=st.booleans(), support=st.sampled_from(["left", "right"]))
def test_the_pitches_are_the_same_on_every_robot(
    robot: Robot, seed: int, symmetric: bool, support: str
) -> None:
    """The nominal model measures the pitches of a robot drawn across the box exactly: they
    are sums of joint angles and of the foot's shape, not of lengths, masses or inertias."""
    j = np.random.default_rng(seed).uniform(-0.4, 0.4, 8)
    np.testing.assert_allclose(
        sole_pitches(robot, support, j),
        sole_pitches(drawn_robot(seed, symmetric), support, j),
        atol=1e-12,
    )


def test_each_pitch_moves_one_to_one_with_the_swing_foot_joints(robot: Robot) -> None:
    """d(pitch)/d(ankle, mtp) by central differences is a matrix of integers (the module's G)."""
    j = np.random.default_rng(3).uniform(-0.4, 0.4, 8)
    G = np.empty((2, 2))
    for col, joint in enumerate(SWING_FOOT_JOINTS):
        e = np.zeros(8)
        e[joint] = 1e-6
        G[:, col] = (sole_pitches(robot, "left", j + e) - sole_pitches(robot, "left", j - e)) / 2e-6
    np.testing.assert_allclose(G, np.round(G), atol=1e-8)
    assert abs(np.linalg.det(np.round(G))) == pytest.approx(1.0)


def test_with_exact_tracking_the_pitch_error_decays_at_the_integral_gain(robot: Robot) -> None:
    """Tracking j_ref + o exactly (o moves at its rate o' between ticks), each 2 ms tick
    multiplies the error by (1 - k_i dt)."""
    rng = np.random.default_rng(5)
    ref = rng.uniform(-0.3, 0.3, 8)
    start = ref.copy()
    start[list(SWING_FOOT_JOINTS)] += (0.02, -0.015)  # the sole 1-2 degrees off
    leveling = SoleLeveling(robot)
    leveling.reset(0.0)
    error0 = sole_pitches(robot, "left", start) - sole_pitches(robot, "left", ref)
    j, dt, ticks = start, 0.002, 50
    for k in range(ticks):
        offset, rate = leveling.offset(k * dt, "left", j, ref, swinging=True)
        j = start + offset + rate * dt  # the joints keep the start's error and follow ref + o
    error = sole_pitches(robot, "left", j) - sole_pitches(robot, "left", ref)
    np.testing.assert_allclose(error, error0 * (1 - LEVELING_GAIN * dt) ** ticks, rtol=1e-6)


def test_the_offset_is_held_on_the_ground_and_cleared_at_a_step_start(robot: Robot) -> None:
    ref = np.zeros(8)
    j = ref.copy()
    j[6] = 0.02
    leveling = SoleLeveling(robot)
    leveling.reset(1.0)
    leveling.offset(1.0, "left", j, ref, swinging=True)
    held, rate = leveling.offset(1.01, "left", j, ref, swinging=False)
    assert np.abs(held).max() > 0.0 and not rate.any()
    again, _ = leveling.offset(1.05, "left", j, ref, swinging=False)
    np.testing.assert_array_equal(again, held)
    leveling.reset(2.0)
    cleared, _ = leveling.offset(2.0, "left", j, ref, swinging=False)
    assert not cleared.any()
    off, _ = SoleLeveling(robot, gain=0.0).offset(0.5, "left", j, ref, swinging=True)
    assert not off.any()  # gain 0: the paper's references
