"""The contact points, their heights, sets of them and their constraint rows."""

from __future__ import annotations

import numpy as np
import pytest

from biped9.errors import UnknownNameError
from biped9.hybrid.contacts import (
    CONTACT_POINTS,
    ContactSet,
    X,
    Z,
    constraint_rows,
    held_both_ways,
    point_side,
    sole_height,
    sole_heights,
)
from biped9.model import Robot


def test_the_six_points_and_their_feet() -> None:
    assert CONTACT_POINTS == ("left_A", "left_M", "left_B", "right_A", "right_M", "right_B")
    assert point_side("right_M") == "right"
    with pytest.raises(UnknownNameError, match="unknown contact point 'left_K'"):
        point_side("left_K")


def test_a_set_is_ordered_and_answers_what_it_holds() -> None:
    contacts = ContactSet.of("right_B", "left_M", "left_B")
    assert contacts.points == ("left_M", "left_B", "right_B")
    assert contacts.holds_toe("left") and not contacts.holds_toe("right")
    assert not contacts.is_flat("left") and ContactSet.flat("right").is_flat("right")
    assert contacts.on("right") == ("right_B",)
    assert (contacts | ContactSet.of("left_A")).is_flat("left")
    assert contacts.without("left_M").points == ("left_B", "right_B")
    assert contacts.describe() == "left M B, right B" and ContactSet().describe() == "air"
    with pytest.raises(UnknownNameError):
        ContactSet.of("left_X")


def test_sole_heights_in_the_upright_pose(robot: Robot) -> None:
    """Standing upright both soles lie on the ground: A, M and B at z = 0 (to rounding)."""
    kick = robot.model("left", "kick")
    np.testing.assert_allclose(sole_heights(kick, np.zeros(8), "right"), 0.0, atol=1e-15)
    raised = np.zeros(8)
    raised[4], raised[5], raised[6] = -0.1, 0.2, -0.1  # the swing leg bent, its foot flat
    assert sole_height(kick, raised, "right") == pytest.approx(0.00466, abs=1e-5)


def test_rows_are_every_z_and_one_x_per_sticking_foot(robot: Robot) -> None:
    air = robot.model("left", "air")
    points = (*ContactSet.flat("left").points, "right_B")
    rows, J = constraint_rows(air, np.zeros(11), points, ("left",))
    assert rows == [(p, Z) for p in points] + [("left_A", X)]
    assert J.shape == (5, 11)
    # the x row of a flat sole stands for all its points: A, M and B have one x-velocity
    v = np.random.default_rng(0).normal(size=11)
    vx = [air.frame_velocity(np.zeros(11), v, p)[0] for p in ContactSet.flat("left").points]
    np.testing.assert_allclose(vx, vx[0], atol=1e-12)
    rows, _ = constraint_rows(air, np.zeros(11), points, ("left", "right"))
    assert rows[-2:] == [("left_A", X), ("right_B", X)]


def test_m_is_held_both_ways_only_with_its_heel_and_toe_down() -> None:
    flat = ContactSet.flat("left").points
    assert held_both_ways("left_M", flat)
    assert not held_both_ways("left_M", ("left_M", "left_B"))
    assert not held_both_ways("left_A", flat) and not held_both_ways("right_M", flat)
