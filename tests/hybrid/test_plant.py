"""The plant: one physical state in every mode's coordinates, and one dynamics.

Property tests over robots drawn across the paper's box (both legs alike, and every link on
its own): relabelling the support or the tree never moves a point; a toe held by the tree's
fixed base and the same toe held by constraint rows give the same motion and the same forces.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from bits import same_bits
from drawn_robots import drawn_robot
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.hybrid.contacts import CONTACT_POINTS, ContactSet, X, Z, constraint_rows
from biped9.hybrid.plant import Plant, PlantMode, PlantState, PlantStateError
from biped9.model import Robot

seeds = st.integers(0, 2**32 - 1)
robots = st.tuples(seeds, st.booleans())


def kick_state(plant: Plant, seed: int):  # type: ignore[no-untyped-def]
    """A random state with the left toe held (M, B on the ground), in the left kick tree."""
    rng = np.random.default_rng(seed)
    j, jd = rng.uniform(-0.4, 0.4, 8), rng.uniform(-1.5, 1.5, 8)
    q_air = np.concatenate(([rng.uniform(-1, 1), 0.0, 0.0], j))
    v_air = np.concatenate((np.zeros(3), jd))
    toe = ContactSet.of("left_M", "left_B")
    mode = plant.mode_for(toe, ("left",), q_air, "left")
    return plant.from_air(mode, q_air, v_air, "left")


def world_points(robot: Robot, q_air: np.ndarray, v_air: np.ndarray, side: str) -> np.ndarray:
    air = robot.model(side, "air")
    frames = (*CONTACT_POINTS, "trunk_top", "left_K", "right_K")
    return np.array(
        [
            np.concatenate((air.frame_position(q_air, f), air.frame_velocity(q_air, v_air, f)[:2]))
            for f in frames
        ]
    )


@settings(max_examples=20, deadline=None)
@given(robot=robots, seed=seeds)
def test_relabelling_moves_no_point(robot: tuple[int, bool], seed: int) -> None:
    """The same state seen from either support, and in the air tree rooted at the other foot
    (the toe then held by rows), places and moves every point the same (1e-12)."""
    true = drawn_robot(*robot)
    plant = Plant(true)
    state = kick_state(plant, seed)
    left = world_points(true, *plant.to_air(state, "left"), "left")
    right = world_points(true, *plant.to_air(state, "right"), "right")
    np.testing.assert_allclose(left, right, atol=1e-12)
    q_air, v_air = plant.to_air(state, "left")
    air_mode = plant.mode_for(state.mode.contacts, ("left",), q_air, "left", prefer="right")
    assert air_mode.phase == "kick"  # the held, sticking toe roots the tree wherever preferred
    rows, _ = constraint_rows(
        true.model("right", "air"),
        plant.to_air(state, "right")[0],
        state.mode.contacts.points,
        ("left",),
    )
    by_rows = PlantMode(
        state.mode.contacts,
        "right",
        "air",
        ("left",),
        tuple(rows),
        tuple(
            float(true.model("right", "air").frame_position(plant.to_air(state, "right")[0], f)[0])
            if a == X
            else 0.0
            for f, a in rows
        ),
    )
    moved = plant.from_air(by_rows, q_air, v_air, "left")
    np.testing.assert_allclose(
        world_points(true, *plant.to_air(moved, "left"), "left"), left, atol=1e-12
    )
    back = plant.from_air(state.mode, *plant.to_air(moved, "left"), "left")
    np.testing.assert_allclose(back.q, state.q, atol=1e-12)
    np.testing.assert_allclose(back.v, state.v, atol=1e-12)
    assert back.snap < 1e-12


@settings(max_examples=15, deadline=None)
@given(robot=robots, seed=seeds)
def test_a_toe_held_by_the_base_or_by_rows_moves_alike(robot: tuple[int, bool], seed: int) -> None:
    """The kick tree (the toe the fixed base) and the air tree with the toe's rows (M z and x,
    B z) give the same joint accelerations (1e-6 of their size) and the same contact forces
    (1e-6 N per 1000 N), under random torques."""
    true = drawn_robot(*robot)
    plant = Plant(true)
    state = kick_state(plant, seed)
    tau = np.random.default_rng(seed + 1).uniform(-30, 30, 8)
    a_base = plant.acceleration(
        state.mode, state.q, state.v, plant.tree_torque(state.mode, tau, "left")
    )
    forces_base = plant.contact_forces(state, a_base, tau, "left")
    q_air, v_air = plant.to_air(state, "left")
    air = true.model("left", "air")
    rows, _ = constraint_rows(air, q_air, state.mode.contacts.points, ("left",))
    anchors = tuple(float(air.frame_position(q_air, f)[0]) if a == X else 0.0 for f, a in rows)
    held = PlantMode(state.mode.contacts, "left", "air", ("left",), tuple(rows), anchors)
    rows_state = plant.from_air(held, q_air, v_air, "left")
    a_rows = plant.acceleration(
        held, rows_state.q, rows_state.v, plant.tree_torque(held, tau, "left")
    )
    np.testing.assert_allclose(a_rows[:3], 0.0, atol=1e-6 * max(1.0, np.abs(a_base).max()))
    np.testing.assert_allclose(a_rows[3:], a_base, atol=1e-6 * max(1.0, np.abs(a_base).max()))
    forces_rows = plant.contact_forces(rows_state, a_rows, tau, "left")
    for point in forces_base:
        np.testing.assert_allclose(forces_rows[point], forces_base[point], atol=1e-3)


def test_forces_are_newton_s_in_every_mode(robot: Robot) -> None:
    """Static upright stance on the flat left sole under the gravity torques: the sole carries
    the robot's weight, 75.76 kg x 9.81 m/s^2 = 743.2 N, and no x force."""
    plant = Plant(robot)
    q_air = np.zeros(11)
    mode = plant.mode_for(ContactSet.flat("left"), ("left",), q_air, "left")
    state = plant.from_air(mode, q_air, np.zeros(11), "left")
    tau = np.concatenate(([0.0], robot.model("left", "foot_flat").gravity(np.zeros(7))))
    a = plant.acceleration(mode, state.q, state.v, plant.tree_torque(mode, tau, "left"))
    np.testing.assert_allclose(a, 0.0, atol=1e-9)
    forces = plant.contact_forces(state, a, tau, "left")
    assert sum(f[1] for f in forces.values()) == pytest.approx(75.76 * 9.81, rel=1e-9)
    assert sum(f[0] for f in forces.values()) == pytest.approx(0.0, abs=1e-9)
    assert all(f[1] > 0.0 for f in forces.values())


def test_a_fixed_tree_refuses_a_root_that_is_not_at_rest(robot: Robot) -> None:
    plant = Plant(robot)
    q_air, v_air = np.zeros(11), np.zeros(11)
    v_air[1] = 1e-3  # the toe moving up
    mode = plant.mode_for(ContactSet.flat("left"), ("left",), q_air, "left")
    with pytest.raises(PlantStateError, match="not at rest on the ground"):
        plant.from_air(mode, q_air, v_air, "left")


def test_projection_puts_the_rows_back(robot: Robot) -> None:
    """Rows drift with RK4; `project` puts them back on their anchors, their velocity to 0."""
    plant = Plant(robot)
    state = kick_state(plant, 3)
    q_air, v_air = plant.to_air(state, "right")
    rows, _ = constraint_rows(
        robot.model("right", "air"), q_air, state.mode.contacts.points, ("left",)
    )
    anchors = tuple(
        float(robot.model("right", "air").frame_position(q_air, f)[0]) if a == X else 0.0
        for f, a in rows
    )
    mode = PlantMode(state.mode.contacts, "right", "air", ("left",), tuple(rows), anchors)
    drifted = plant.from_air(mode, q_air + 1e-6, v_air + 1e-4, "right")
    assert plant.row_residual(drifted) > 1e-7
    projected = plant.project(drifted)
    assert plant.row_residual(projected) < 1e-13
    air = robot.model("right", "air")
    for point, axis in rows:
        assert (
            abs(air.frame_velocity(projected.q, projected.v, point)[0 if axis == X else 1]) < 1e-12
        )
    assert Z == 2


@pytest.mark.parametrize("contacts", [ContactSet.flat("left"), ContactSet.of("left_M", "left_B")])
def test_a_fixed_tree_s_contact_forces_balance_the_motion_at_any_state(
    robot: Robot, contacts: ContactSet
) -> None:
    """A fixed-base tree's force solver is computed once per mode: at every state of the mode
    its forces still satisfy J^T lambda = RNEA - tau (the air model's Newton-Euler balance)."""
    plant = Plant(robot)
    rng = np.random.default_rng(5)
    air = robot.model("left", "air")
    mode = plant.mode_for(contacts, ("left",), np.zeros(11), "left")  # one mode, many states
    for _ in range(6):
        q_air = np.concatenate(([rng.uniform(-1, 1), 0.0, 0.0], rng.uniform(-0.4, 0.4, 8)))
        v_air = np.concatenate((np.zeros(3), rng.uniform(-1.5, 1.5, 8)))
        if contacts.is_flat("left"):
            q_air[3] = v_air[3] = 0.0
        state = plant.from_air(mode, q_air, v_air, "left")
        tau = rng.uniform(-50, 50, 8)
        a = plant.acceleration(mode, state.q, state.v, plant.tree_torque(mode, tau, "left"))
        forces = plant.contact_forces(state, a, tau, "left")
        q, v = plant.to_air(state, "left")
        a_air = np.zeros(11)
        a_air[11 - len(a) :] = a
        residual = air.inverse_dynamics(q, v, a_air)
        residual[3:] -= tau
        rows, J = constraint_rows(air, q, contacts.points, ("left",))
        lam = np.array([forces[p][0 if axis == X else 1] for p, axis in rows])
        np.testing.assert_allclose(J.T @ lam, residual, atol=1e-9 * np.abs(residual).max())


@settings(max_examples=20, deadline=None)
@given(robot=robots, seed=seeds, flat=st.booleans())
def test_a_fixed_tree_s_force_solver_is_its_mode_s_constant_to_the_bit(
    robot: tuple[int, bool], seed: int, flat: bool
) -> None:
    """The solver a fixed-base mode computes once is the same bits at any of its states (its
    root and a flat foot's metatarsal are fixed; the other joints do not enter J): the compiled
    substep may take it at a substep's start, its twin at the end."""
    true = drawn_robot(*robot)
    rng = np.random.default_rng(seed)
    contacts = ContactSet.flat("left") if flat else ContactSet.of("left_M", "left_B")
    x_base = rng.uniform(-1, 1)
    mode = Plant(true).mode_for(contacts, ("left",), np.zeros(11), "left")
    solvers = []
    for _ in range(2):
        q_air = np.concatenate(([x_base, 0.0, 0.0], rng.uniform(-0.5, 0.5, 8)))
        v_air = np.concatenate((np.zeros(3), rng.uniform(-2.0, 2.0, 8)))
        if flat:
            q_air[3] = v_air[3] = 0.0
        plant = Plant(true)  # nothing remembered
        solvers.append(plant.force_solver(plant.from_air(mode, q_air, v_air, "left")))
    (slots, solver), (slots_again, solver_again) = solvers
    assert slots == slots_again
    assert same_bits(solver, solver_again)


def test_a_state_is_a_frozen_value_of_its_fields(robot: Robot) -> None:
    # PlantState writes its own __init__ (cheaper than the dataclass's): it must still set
    # every field, keep the defaults, and refuse assignment
    plant = Plant(robot)
    state = kick_state(plant, 0)
    fields = {f.name: getattr(state, f.name) for f in dataclasses.fields(state)}
    assert vars(state) == fields
    assert PlantState(state.mode, state.q, state.v).x_base == 0.0
    assert PlantState(state.mode, state.q, state.v).snap == 0.0
    assert dataclasses.replace(state, snap=1.0).snap == 1.0
    assert dataclasses.replace(state, snap=1.0).q is state.q
    with pytest.raises(dataclasses.FrozenInstanceError, match="snap"):
        state.snap = 1.0  # type: ignore[misc]
