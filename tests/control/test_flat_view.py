"""The foot-flat model's view of a support foot turning down: every link above the ankle keeps
its pitch and pitch rate over the ground, the foot lies flat."""

from __future__ import annotations

import numpy as np
from drawn_robots import drawn_robot
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.control.flat_view import FlatView
from biped9.model import Robot

ABOVE_THE_ANKLE = ("shin", "thigh", "trunk", "trunk_top", "other_shin", "other_toe")


def frame(support: str, name: str) -> str:
    other = "right" if support == "left" else "left"
    if name.startswith("other_"):
        return f"{other}_{name.removeprefix('other_')}"
    return name if name.startswith("trunk") else f"{support}_{name}"


@settings(max_examples=10, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    symmetric=st.booleans(),
    support=st.sampled_from(["left", "right"]),
)
def test_the_view_keeps_every_link_above_the_ankle_and_lays_the_foot_flat(
    robot: Robot, seed: int, symmetric: bool, support: str
) -> None:
    """A robot drawn across the box, its support toe segment pitched and turning over the
    ground, seen by the nominal model through its joints and the trunk's inertial sensor: in
    the view each link keeps its pitch over the ground, the sole lies flat, and the view's rates
    are its angles' time derivative."""
    true = drawn_robot(seed, symmetric)
    rng = np.random.default_rng(seed)
    j, jd = rng.uniform(-0.3, 0.3, 8), rng.uniform(-3.0, 3.0, 8)
    toe, toe_rate = rng.uniform(-0.2, 0.2), rng.uniform(-20.0, 20.0)
    kick = true.model(support, "kick")
    h = 1e-6

    def trunk(j: np.ndarray, toe: float) -> tuple[float, float]:
        pitch = toe + kick.frame_pitch(j, "trunk")
        ahead = toe + toe_rate * h + kick.frame_pitch(j + h * jd, "trunk")
        return pitch, (ahead - pitch) / h

    view = FlatView(robot)
    j_flat, jd_flat = view.as_if_flat(support, j, jd, *trunk(j, toe))
    for name in ABOVE_THE_ANKLE:
        over_ground = toe + kick.frame_pitch(j, frame(support, name))
        assert abs(kick.frame_pitch(j_flat, frame(support, name)) - over_ground) < 1e-9
    assert abs(kick.frame_pitch(j_flat, f"{support}_A")) < 1e-12  # heel segment flat
    assert jd_flat[0] == 0.0
    ahead, _ = view.as_if_flat(support, j + h * jd, jd, *trunk(j + h * jd, toe + toe_rate * h))
    np.testing.assert_allclose((ahead - j_flat) / h, jd_flat, atol=1e-4 * np.abs(jd).max())
    np.testing.assert_array_equal(j_flat[2:], j[2:])
    np.testing.assert_array_equal(jd_flat[2:], jd[2:])
