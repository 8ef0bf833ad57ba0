"""Touchdown impact maps (eqs. 3-6): plastic impulses in the air model.

Each impulse stops its contact point, keeps the angular momentum about that point, takes away
exactly the kinetic energy of the velocity jump, and equals Pinocchio's impulse dynamics.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.errors import ShapeError, UnknownNameError
from biped9.model import PhaseModel, Robot, other_side
from biped9.phases.impact import ImpactResult, impulse_map, touchdown_impact

seeds = st.integers(min_value=0, max_value=2**32 - 1)
#: Measured at the reference's touchdowns: kinetic energy before [J] and what the impact takes.
ENERGY_BEFORE_J = (26.15, 24.25, 24.48)
ENERGY_LOSS_J = (1.288, 1.195, 1.206)


def point(air: PhaseModel, q: np.ndarray, v: np.ndarray, name: str) -> np.ndarray:
    """(x', z') of a frame's origin."""
    return air.frame_velocity(q, v, name)[:2]


def angular_momentum_about(air: PhaseModel, q: np.ndarray, v: np.ndarray, p: np.ndarray) -> float:
    """The robot's angular momentum about the fixed point p = (x, z), y component [kg m^2/s]."""
    h = pin.computeCentroidalMomentum(air.model, air.data, q, v)
    com, mass = air.data.com[0], air.total_mass
    r = com[[0, 2]] - p
    v_com = h.linear[[0, 2]] / mass
    return float(h.angular[1] + mass * (r[1] * v_com[0] - r[0] * v_com[1]))


def linear_momentum(air: PhaseModel, q: np.ndarray, v: np.ndarray) -> np.ndarray:
    return pin.computeCentroidalMomentum(air.model, air.data, q, v).linear[[0, 2]].copy()


def pinocchio_impulse(
    air: PhaseModel, q: np.ndarray, v_before: np.ndarray, J: np.ndarray
) -> np.ndarray:
    """Pinocchio's plastic impact (restitution 0, no damping) with constraint Jacobian J."""
    data = air.model.createData()
    return pin.impulseDynamics(air.model, data, q, v_before, J, 0.0, 0.0).copy()


def random_touchdown_state(touchdowns: list, seed: int) -> tuple[str, np.ndarray, np.ndarray]:
    """A touchdown state of the references, its velocity replaced by a random one."""
    rng = np.random.default_rng(seed)
    support, q, _ = touchdowns[seed % len(touchdowns)]
    q = q.copy()
    q[3:] += rng.uniform(-0.05, 0.05, 8)
    return support, q, rng.uniform(-2.0, 2.0, 11)


@pytest.fixture(scope="module")
def impacts(robot: Robot, touchdowns: list) -> dict[str, list[ImpactResult]]:
    return {
        mode: [touchdown_impact(robot, s, q, v, mode) for s, q, v in touchdowns]
        for mode in ("paper", "flat")
    }


def test_each_impulse_stops_its_contact_point(
    robot: Robot, touchdowns: list, impacts: dict
) -> None:
    for (support, q, _), paper, flat in zip(
        touchdowns, impacts["paper"], impacts["flat"], strict=True
    ):
        air = robot.model(support, "air")
        new = other_side(support)
        np.testing.assert_allclose(point(air, q, paper.v_after_toe, f"{new}_B"), 0, atol=1e-12)
        np.testing.assert_allclose(point(air, q, paper.v_after_heel, f"{new}_A"), 0, atol=1e-12)
        for result in (paper, flat):
            for p in "ABMK":  # the whole foot at rest
                np.testing.assert_allclose(
                    point(air, q, result.v_post, f"{new}_{p}"), 0, atol=1e-12
                )
            assert air.frame_velocity(q, result.v_post, f"{new}_heel")[2] == pytest.approx(
                0.0, abs=1e-12
            )
        # before: the whole swing foot slides forward and down (measured ~0.85 and -0.28 m/s)
        v_foot = point(air, q, paper.v_pre, f"{new}_B")
        assert v_foot[0] > 0.5 and v_foot[1] < -0.1


def test_eq4_and_eq6_leave_the_foot_folding_about_M(
    robot: Robot, touchdowns: list, impacts: dict
) -> None:
    """After B and A have stopped the heel still turns about A and M sinks: the residual that
    the sole's settling removes (measured 0.40-0.44 m/s and 4.1-4.4 rad/s)."""
    for (support, q, _), paper in zip(touchdowns, impacts["paper"], strict=True):
        air = robot.model(support, "air")
        new = other_side(support)
        M = air.frame_velocity(q, paper.v_after_heel, f"{new}_M")
        heel_rate = air.frame_velocity(q, paper.v_after_heel, f"{new}_heel")[2]
        np.testing.assert_allclose(
            paper.residual_foot_velocity, [M[0], M[1], heel_rate], atol=1e-15
        )
        assert M[0] == pytest.approx(0.0, abs=1e-12)  # A stopped: the sole's x is the heel's
        assert -0.45 < M[1] < -0.35
        # M sinks because the heel turns about the stopped A: z'_M = -|AM| * pitch rate
        assert M[1] == pytest.approx(-heel_rate * float(-robot.foot(new).A[0]), rel=1e-9)
        np.testing.assert_array_equal(impacts["flat"][0].residual_foot_velocity, np.zeros(3))


def test_impulse_keeps_angular_momentum_about_its_point(
    robot: Robot, touchdowns: list, impacts: dict
) -> None:
    """An impulse at P has no moment about P; about another point it does."""
    for (support, q, _), paper in zip(touchdowns, impacts["paper"], strict=True):
        air = robot.model(support, "air")
        new = other_side(support)
        A, B = (air.frame_position(q, f"{new}_{p}") for p in "AB")
        before_B = angular_momentum_about(air, q, paper.v_pre, B)
        assert angular_momentum_about(air, q, paper.v_after_toe, B) == pytest.approx(
            before_B, rel=1e-12, abs=1e-12
        )
        before_A = angular_momentum_about(air, q, paper.v_after_toe, A)
        assert angular_momentum_about(air, q, paper.v_after_heel, A) == pytest.approx(
            before_A, rel=1e-12, abs=1e-12
        )
        # about a point off the ground line the toe impulse (mostly horizontal) does change it
        above = np.array([0.0, 1.0])
        changed = angular_momentum_about(air, q, paper.v_after_toe, above)
        assert abs(changed - angular_momentum_about(air, q, paper.v_pre, above)) > 0.5


def test_impulses_are_newtons_law(robot: Robot, touchdowns: list, impacts: dict) -> None:
    """The momentum change is the impulse: m dv_cog = sum of impulses; D dv = J^T impulse."""
    for (support, q, _), paper in zip(touchdowns, impacts["paper"], strict=True):
        air = robot.model(support, "air")
        new = other_side(support)
        D = air.mass_matrix(q)
        J_A, J_B = (air.contact_jacobian(q, f"{new}_{p}") for p in "AB")
        p_pre, p_toe, p_heel = (
            linear_momentum(air, q, v) for v in (paper.v_pre, paper.v_after_toe, paper.v_after_heel)
        )
        np.testing.assert_allclose(p_toe - p_pre, paper.impulse_toe, atol=1e-10)
        np.testing.assert_allclose(p_heel - p_toe, paper.impulse_heel, atol=1e-10)
        np.testing.assert_allclose(
            D @ (paper.v_after_toe - paper.v_pre), J_B.T @ paper.impulse_toe, atol=1e-10
        )
        np.testing.assert_allclose(
            D @ (paper.v_after_heel - paper.v_after_toe), J_A.T @ paper.impulse_heel, atol=1e-10
        )
        # the ground pushes the sliding foot back and the toe up
        assert paper.impulse_toe[0] < 0.0 and paper.impulse_toe[1] > 0.0


def test_flat_foot_impulse_is_one_the_ground_can_give(
    robot: Robot, touchdowns: list, impacts: dict
) -> None:
    """Stopping the whole sole at once takes only pushing impulses (A, B, M), inside the
    friction cone (measured |F_x| / F_z = 0.50)."""
    for (support, q, v), flat in zip(touchdowns, impacts["flat"], strict=True):
        air = robot.model(support, "air")
        new = other_side(support)
        J_A, J_B, J_M = (air.contact_jacobian(q, f"{new}_{p}") for p in "ABM")
        v_post, impulse = impulse_map(air.mass_matrix(q), np.vstack((J_A, J_B[1:], J_M[1:])), v)
        np.testing.assert_allclose(v_post, flat.v_post, atol=1e-14)
        np.testing.assert_allclose(impulse[:2], flat.impulse_heel, atol=1e-14)
        assert impulse[3] > 0.0 and impulse[1] > 0.0 and impulse[2] > 0.0  # M, A, B push up
        friction = abs(impulse[0]) / impulse[1:].sum()
        assert 0.45 < friction < 0.55
        # the total impulse is the momentum change (M's share is not in the ImpactResult)
        total = np.array([impulse[0], impulse[1:].sum()])
        np.testing.assert_allclose(
            linear_momentum(air, q, flat.v_post) - linear_momentum(air, q, v), total, atol=1e-10
        )


def test_paper_sequence_needs_impulses_the_ground_cannot_give(
    robot: Robot, touchdowns: list, impacts: dict
) -> None:
    """A finding, not a law: the sole lands flat and sliding (~0.85 m/s), so stopping the toe
    tip alone (eq. 4) takes a tangential impulse ~20 times the normal one, which whips the light
    heel up (A rises ~1.1 m/s); eq. 6 then has to pull the heel down (negative normal impulse).
    Only the end velocity, equal to the flat-foot impact's, is physical."""
    for (support, q, _), paper in zip(touchdowns, impacts["paper"], strict=True):
        heel = point(robot.model(support, "air"), q, paper.v_after_toe, f"{other_side(support)}_A")
        assert heel[1] > 1.0
        toe_x, toe_z = paper.impulse_toe
        assert 0.0 < toe_z < 0.05
        assert abs(toe_x) / toe_z > 15.0
        assert -0.75 < paper.impulse_heel[1] < -0.6


def test_kinetic_energy_is_not_gained(impacts: dict, touchdowns: list, robot: Robot) -> None:
    for k, ((support, q, _), paper, flat) in enumerate(
        zip(touchdowns, impacts["paper"], impacts["flat"], strict=True)
    ):
        energies = np.array(paper.kinetic_energy)
        assert np.all(np.diff(energies) < 0.0)
        assert energies[0] == pytest.approx(ENERGY_BEFORE_J[k], abs=0.01)
        assert paper.energy_loss == pytest.approx(ENERGY_LOSS_J[k], abs=1e-3)
        assert flat.energy_loss == pytest.approx(paper.energy_loss, rel=1e-10)
        # plastic: what is lost is the kinetic energy of the velocity jump, 1/2 dv^T D dv
        D = robot.model(support, "air").mass_matrix(q)
        dv = flat.v_post - flat.v_pre
        assert flat.energy_loss == pytest.approx(0.5 * dv @ D @ dv, rel=1e-9)
        assert energies[0] == pytest.approx(0.5 * paper.v_pre @ D @ paper.v_pre, rel=1e-12)


def test_paper_and_flat_modes_end_at_the_same_velocity(impacts: dict) -> None:
    """Toe, heel, then the settling sole end where stopping the whole foot at once does: each
    map is the inertia-weighted projection onto the velocities its contacts allow, and the
    flat foot's set lies inside the toe's and the heel's, so the last projection decides."""
    for paper, flat in zip(impacts["paper"], impacts["flat"], strict=True):
        np.testing.assert_allclose(paper.v_post, flat.v_post, atol=1e-12)
        np.testing.assert_array_equal(flat.v_after_toe, flat.v_pre)
        np.testing.assert_array_equal(flat.v_after_heel, flat.v_post)


def test_old_support_toe_is_pressed_into_the_ground(
    robot: Robot, touchdowns: list, impacts: dict
) -> None:
    """After the impact the old support's M rises (~+9 mm/s) but its toe tip B moves down
    (~-2.2 mm/s): the toe segment turns forward about M, so the old support does not leave the
    ground cleanly, and the report says so."""
    for (support, q, _), result in zip(touchdowns, impacts["paper"], strict=True):
        air = robot.model(support, "air")
        expected = [air.frame_velocity(q, result.v_post, f"{support}_{p}")[1] for p in "MB"]
        np.testing.assert_allclose(result.old_toe_velocity_z, expected, atol=1e-15)
        z_M, z_B = result.old_toe_velocity_z
        assert 0.008 < z_M < 0.010
        assert -0.0025 < z_B < -0.0020
        assert not result.old_support_lifts_off
    lifting = replace(impacts["paper"][0], old_toe_velocity_z=np.array([0.01, 0.0]))
    assert lifting.old_support_lifts_off


@pytest.mark.parametrize("mode", ["paper", "flat"])
def test_equals_pinocchio_impulse_dynamics(
    robot: Robot, touchdowns: list, impacts: dict, mode: str
) -> None:
    """pin.impulseDynamics (Jacobian form, restitution 0, no damping) on the air model, whose
    root body carries the toe's mass (DESIGN's pitfall: NaN with a massless root body)."""
    for (support, q, v), result in zip(touchdowns, impacts[mode], strict=True):
        air = robot.model(support, "air")
        new = other_side(support)
        J_A, J_B, J_M = (air.contact_jacobian(q, f"{new}_{p}").copy() for p in "ABM")
        J_foot = np.vstack((J_A, J_B[1:], J_M[1:]))
        if mode == "paper":
            v_toe = pinocchio_impulse(air, q, v, J_B)
            np.testing.assert_allclose(v_toe, result.v_after_toe, atol=1e-11)
            v_heel = pinocchio_impulse(air, q, result.v_after_toe, J_A)
            np.testing.assert_allclose(v_heel, result.v_after_heel, atol=1e-11)
            v_post = pinocchio_impulse(air, q, result.v_after_heel, J_foot)
        else:
            v_post = pinocchio_impulse(air, q, v, J_foot)
        np.testing.assert_allclose(v_post, result.v_post, atol=1e-11)
        assert np.all(np.isfinite(v_post))


@settings(max_examples=15, deadline=None)
@given(seed=seeds)
def test_impact_laws_for_any_approach_velocity(robot: Robot, touchdowns: list, seed: int) -> None:
    support, q, v = random_touchdown_state(touchdowns, seed)
    air = robot.model(support, "air")
    new = other_side(support)
    result = touchdown_impact(robot, support, q, v, "paper")
    B = air.frame_position(q, f"{new}_B")
    A = air.frame_position(q, f"{new}_A")
    np.testing.assert_allclose(point(air, q, result.v_after_toe, f"{new}_B"), 0, atol=1e-11)
    np.testing.assert_allclose(point(air, q, result.v_after_heel, f"{new}_A"), 0, atol=1e-11)
    np.testing.assert_allclose(point(air, q, result.v_post, f"{new}_M"), 0, atol=1e-11)
    scale = 1.0 + abs(angular_momentum_about(air, q, v, B))
    assert angular_momentum_about(air, q, result.v_after_toe, B) == pytest.approx(
        angular_momentum_about(air, q, v, B), abs=1e-11 * scale
    )
    assert angular_momentum_about(air, q, result.v_after_heel, A) == pytest.approx(
        angular_momentum_about(air, q, result.v_after_toe, A), abs=1e-11 * scale
    )
    assert np.all(np.diff(result.kinetic_energy) <= 1e-12 * result.kinetic_energy[0])
    v_flat = touchdown_impact(robot, support, q, v, "flat").v_post
    np.testing.assert_allclose(result.v_post, v_flat, atol=1e-10)


def test_impulse_map_handles_dependent_rows(robot: Robot, touchdowns: list) -> None:
    """The x-velocities of A, M and B of a flat sole are one and the same row: stacking all six
    rows makes J D^-1 J^T singular, and the least-squares inverse still stops the foot."""
    support, q, v = touchdowns[0]
    air = robot.model(support, "air")
    new = other_side(support)
    D = air.mass_matrix(q)
    J_A, J_B, J_M = (air.contact_jacobian(q, f"{new}_{p}").copy() for p in "ABM")
    J_all = np.vstack((J_A, J_B, J_M))
    np.testing.assert_allclose(J_A[0], J_B[0], atol=1e-12)
    np.testing.assert_allclose(J_A[0], J_M[0], atol=1e-12)
    assert np.linalg.matrix_rank(J_all) == 4
    assert np.linalg.cond(J_all @ np.linalg.solve(D, J_all.T)) > 1e12
    v_post, impulse = impulse_map(D, J_all, v)
    np.testing.assert_allclose(J_all @ v_post, 0.0, atol=1e-12)
    independent, _ = impulse_map(D, np.vstack((J_A, J_B[1:], J_M[1:])), v)
    np.testing.assert_allclose(v_post, independent, atol=1e-11)
    # the least-squares impulse is the one of least norm: the three x rows share the x impulse
    assert impulse[0] == pytest.approx(impulse[2], rel=1e-8)
    assert impulse[0] == pytest.approx(impulse[4], rel=1e-8)


def test_unknown_mode_and_bad_shapes_raise(robot: Robot, touchdowns: list) -> None:
    support, q, v = touchdowns[0]
    with pytest.raises(
        UnknownNameError, match=r"unknown impact mode 'soft'; impact modes are: paper, flat"
    ):
        touchdown_impact(robot, support, q, v, "soft")
    with pytest.raises(ShapeError, match=r"expected q_air of shape \(11,\), got \(8,\)"):
        touchdown_impact(robot, support, q[3:], v)
    with pytest.raises(ShapeError, match=r"expected v_air of shape \(11,\), got \(10,\)"):
        touchdown_impact(robot, support, q, v[1:])
