"""The biped's section: its chart is exact on the constraints, and its states fit their modes."""

from __future__ import annotations

import numpy as np
import pytest

from biped9.hybrid.contacts import CONTACT_POINTS, ContactSet, constraint_rows
from biped9.hybrid.plant import Plant, PlantState
from biped9.model import Robot, nominal_parameters
from biped9.stability import ReturnMapFailedError
from biped9.stability.biped_section import BipedSection, full_coordinates, mirrored


@pytest.fixture(scope="module")
def plant() -> Plant:
    return Plant(Robot(nominal_parameters()))


def on_the_ground(plant: Plant, contacts: ContactSet, seed: int) -> PlantState:
    """A state of the left-rooted air model resting on ``contacts``, left foot sticking.

    A random bent pose with the other points 5 mm up or more, moved down until its resting
    points' lowest is at 0, rates with the rows' velocities removed.
    """
    rng = np.random.default_rng(seed)
    air = plant.robot.model("left", "air")
    while True:  # a pose whose other points are well clear of the ground
        q = np.concatenate(([0.0, 0.0, 0.0], rng.uniform(-0.3, 0.3, 8)))
        # the sole flat (toe level, mtp straight), or tipped onto its toe tip alone
        q[2], q[3] = (0.0, 0.0) if "left_M" in contacts else rng.uniform(-0.4, 0.4, 2)
        q[1] -= min(air.frame_position(q, p)[1] for p in contacts.points)
        others = [p for p in CONTACT_POINTS if p not in contacts]
        if min(air.frame_position(q, p)[1] for p in others) > 0.005:
            break
    v = rng.normal(0.0, 1.0, 11)
    _, J = constraint_rows(air, q, contacts.points, ("left",))
    v -= J.T @ np.linalg.solve(J @ J.T, J @ v)
    mode = plant.mode_for(contacts, ("left",), q, "left")
    return plant.from_air(mode, q, v, "left")


@pytest.mark.parametrize(
    ("points", "dimension", "curved"),
    [
        # the sole flat: z, pitch, mtp = 0, the rows fixed: the section is a plane
        (("left_A", "left_M", "left_B"), 21 - 3 - 4, False),
        # on the toe tip: its height and the rows' J(q) v bend the section
        (("left_B",), 21 - 1 - 2, True),
    ],
)
def test_the_chart_reads_back_states_that_keep_the_constraints(
    plant: Plant, points: tuple[str, ...], dimension: int, curved: bool
) -> None:
    contacts = ContactSet.of(*points)
    section = BipedSection.through(plant, "left", on_the_ground(plant, contacts, seed=3))
    assert section.dimension == dimension
    np.testing.assert_allclose(section.basis.T @ section.basis, np.eye(dimension), atol=1e-12)
    assert np.max(np.abs(section.chart(section.origin))) == 0.0
    y = np.random.default_rng(4).normal(0.0, 0.02, dimension)
    z = section.point(y)
    assert np.max(np.abs(section.constraints(z))) <= 1e-12
    np.testing.assert_allclose(section.chart(z), y, rtol=0, atol=1e-12)
    off_the_tangent_plane = np.max(np.abs(z - section.origin - section.basis @ y))
    assert off_the_tangent_plane > 1e-6 if curved else off_the_tangent_plane < 1e-12
    state = section.state(y)
    assert state.mode.contacts == contacts
    np.testing.assert_allclose(full_coordinates(plant, state, "left"), z, rtol=0, atol=1e-12)


def test_a_chart_point_too_far_out_is_a_failed_map_not_a_crash(plant: Plant) -> None:
    contacts = ContactSet.of("left_B")
    section = BipedSection.through(plant, "left", on_the_ground(plant, contacts, seed=3))
    with pytest.raises(ReturnMapFailedError, match="no state on the section"):
        section.point(np.full(section.dimension, 1e6))


def test_mirrored_contacts_swap_the_feet() -> None:
    assert mirrored(ContactSet.of("left_M", "left_B", "right_B")) == ContactSet.of(
        "left_B", "right_M", "right_B"
    )


def test_a_state_with_a_point_in_the_ground_is_a_failed_map(plant: Plant) -> None:
    """The rows hold the resting points; a chart point that sinks another is no state."""
    contacts = ContactSet.of("left_B")
    section = BipedSection.through(plant, "left", on_the_ground(plant, contacts, seed=3))
    sink = section.basis.T @ np.eye(21)[0]  # the root's height, down, within the section
    with pytest.raises(ReturnMapFailedError, match="um below the ground"):
        section.state(-0.3 * sink / np.linalg.norm(sink))
