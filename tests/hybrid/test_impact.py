"""Impacts (eqs. 3-6): plastic, unilateral, with the points already on the ground.

A single touching point with nothing else on the ground is the paper's map, Pinocchio's impulse
dynamics; with points on the ground the impulse solves the unilateral problem: the ground only
pushes, a point it pushes on stops, one it does not moves away.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.errors import ShapeError, UnknownNameError
from biped9.hybrid.contacts import ContactSet, constraint_rows
from biped9.hybrid.impact import REST_SPEED, plastic_impact, touchdown_impact
from biped9.model import PhaseModel, Robot, other_side

seeds = st.integers(min_value=0, max_value=2**32 - 1)
#: Pre-impact states stored once (scripts/make_impact_states.py): the nominal references' first
#: three touchdowns, with the energy each impact mode took there when they were stored.
STORED_STATES = Path(__file__).resolve().parents[1] / "data" / "impact_states.npz"


def vz(air: PhaseModel, q: np.ndarray, v: np.ndarray, point: str) -> float:
    return float(air.frame_velocity(q, v, point)[1])


def vx(air: PhaseModel, q: np.ndarray, v: np.ndarray, point: str) -> float:
    return float(air.frame_velocity(q, v, point)[0])


def test_one_point_alone_is_the_paper_s_map_and_pinocchio_s(robot: Robot, touchdowns: list) -> None:
    """Eq. (4): B alone, nothing else on the ground: v+ = v- + D^-1 J^T (J D^-1 J^T)^-1 (-J v-),
    Pinocchio's impulseDynamics with the same Jacobian, to 1e-10."""
    support, q, v = touchdowns[0]
    air = robot.model(support, "air")
    swing = other_side(support)
    v_post, stage = plastic_impact(air, q, v, ContactSet(), ContactSet.of(f"{swing}_B"), (swing,))
    J = air.contact_jacobian(q, f"{swing}_B")
    D = air.mass_matrix(q)
    closed = v + np.linalg.solve(D, J.T) @ np.linalg.solve(J @ np.linalg.solve(D, J.T), -J @ v)
    data = air.model.createData()
    pinocchio = pin.impulseDynamics(air.model, data, q, v, J, 0.0, 0.0)
    np.testing.assert_allclose(v_post, closed, atol=1e-10)
    np.testing.assert_allclose(v_post, pinocchio, atol=1e-10)
    np.testing.assert_allclose(J @ v_post, 0.0, atol=1e-10)
    assert stage.kinetic_energy[1] <= stage.kinetic_energy[0]


def test_landing_flat_with_the_old_toe_on_the_ground(robot: Robot, touchdowns: list) -> None:
    """The references' touchdown: the swing sole lands flat while the support's toe rests on the
    ground. The landing foot stops (x and z, it sticks), the old toe's points do not sink, the
    ground only pushes, and the impulses are Newton's: D (v+ - v-) = J^T Lambda."""
    for support, q, v in touchdowns:
        air = robot.model(support, "air")
        swing = other_side(support)
        toe = ContactSet.of(f"{support}_M", f"{support}_B")
        result = touchdown_impact(air, q, v, toe, ContactSet.flat(swing), (swing,), "flat")
        v_post = result.v_post
        for p in "AMB":
            assert abs(vz(air, q, v_post, f"{swing}_{p}")) < 1e-10
            assert abs(vx(air, q, v_post, f"{swing}_{p}")) < 1e-10
        for p in "MB":
            assert vz(air, q, v_post, f"{support}_{p}") > -1e-10
        assert all(i[1] >= -1e-10 for i in result.stages[0].impulses.values())
        generalized = sum(
            air.contact_jacobian(q, point).T @ impulse
            for stage in result.stages
            for point, impulse in stage.impulses.items()
        )
        np.testing.assert_allclose(air.mass_matrix(q) @ (v_post - v), generalized, atol=1e-8)
        assert 0.5 < result.energy_loss < 5.0  # measured 1.1-1.2 J of ~25 J


def test_a_resting_point_moving_away_slowly_is_stopped(robot: Robot, touchdowns: list) -> None:
    """A point the impact leaves moving up slower than REST_SPEED stays on the ground (the
    last stage settles it): no micro-bounce."""
    support, q, v = touchdowns[1]
    air = robot.model(support, "air")
    swing = other_side(support)
    toe = ContactSet.of(f"{support}_M", f"{support}_B")
    result = touchdown_impact(air, q, v, toe, ContactSet.flat(swing), (swing,), "flat")
    for point in result.contacts_after.points:
        assert abs(vz(air, q, result.v_post, point)) < 1e-10
    for point in toe.points:
        if point not in result.contacts_after:
            assert vz(air, q, result.v_post, point) > REST_SPEED


def test_paper_mode_stops_the_points_one_after_the_other(robot: Robot, touchdowns: list) -> None:
    """ "paper": B (eq. 4), then A (eq. 6), then M; each stage stops its point, and no stage
    gains energy. The sequence leaves the sole folding at M (its toe comes off the ground)
    where "flat" leaves it at rest."""
    support, q, v = touchdowns[0]
    air = robot.model(support, "air")
    swing = other_side(support)
    toe = ContactSet.of(f"{support}_M", f"{support}_B")
    result = touchdown_impact(air, q, v, toe, ContactSet.flat(swing), (swing,), "paper")
    touched = [stage.touching for stage in result.stages if stage.touching]
    assert touched == [(f"{swing}_B",), (f"{swing}_A",), (f"{swing}_M",)]
    energies = [e for stage in result.stages for e in stage.kinetic_energy]
    assert all(b <= a + 1e-12 for a, b in itertools.pairwise(energies))
    assert not result.contacts_after.is_flat(swing)


@settings(max_examples=20, deadline=None)
@given(seed=seeds)
def test_impact_laws_for_any_approach(robot: Robot, touchdowns: list, seed: int) -> None:
    """For random approach velocities: no energy gained, the touching points stopped or moving
    away, the points on the ground never sinking, the ground never pulling."""
    rng = np.random.default_rng(seed)
    support, q, _ = touchdowns[seed % len(touchdowns)]
    v = rng.uniform(-2.0, 2.0, 11)
    air = robot.model(support, "air")
    swing = other_side(support)
    toe = ContactSet.of(f"{support}_M", f"{support}_B")
    touching = ContactSet.of(f"{swing}_{rng.choice(list('AMB'))}")
    result = touchdown_impact(air, q, v, toe, touching, (swing,), "flat")
    assert result.energy_loss >= -1e-9
    for point in (toe | touching).points:
        assert vz(air, q, result.v_post, point) > -1e-9
    for stage in result.stages:
        if stage.touching:
            assert all(impulse[1] >= -1e-9 for impulse in stage.impulses.values())


def test_unknown_mode_and_bad_shapes_raise(robot: Robot, touchdowns: list) -> None:
    support, q, v = touchdowns[0]
    air = robot.model(support, "air")
    args = (ContactSet(), ContactSet.of("right_B"), ("right",))
    with pytest.raises(UnknownNameError, match="impact mode 'soft'; impact modes are"):
        touchdown_impact(air, q, v, *args, "soft")
    with pytest.raises(ShapeError, match=r"expected q of shape \(11,\)"):
        touchdown_impact(air, q[3:], v, *args)
    with pytest.raises(ShapeError, match=r"expected v of shape \(11,\)"):
        touchdown_impact(air, q, v[1:], *args)


# --- the map on stored states ---------------------------------------------------------------
@pytest.fixture(scope="module")
def stored() -> dict[str, np.ndarray]:
    """The stored pre-impact states: support (3,), q_air and v_air (3, 11), energy losses (3,)."""
    with np.load(STORED_STATES) as data:
        return {name: data[name] for name in data.files}


@pytest.mark.parametrize("mode", ["flat", "paper"])
@pytest.mark.parametrize("index", [0, 1, 2])
def test_the_map_on_a_stored_state(
    robot: Robot, stored: dict[str, np.ndarray], index: int, mode: str
) -> None:
    """A landing flat with the old toe down, from a state stored once (not from today's gait).

    Newton's law of impulses D (v+ - v-) = J^T Lambda (eq. 3) to 1e-10, every contact row of
    the points at rest afterwards at zero velocity (the landing foot sticks: eq. 4), and a loss
    of kinetic energy >= 0, equal to the one stored with the state to 1e-9 J.
    """
    support = str(stored["support"][index])
    q, v = stored["q_air"][index], stored["v_air"][index]
    air, swing = robot.model(support, "air"), other_side(support)
    toe = ContactSet.of(f"{support}_M", f"{support}_B")
    result = touchdown_impact(air, q, v, toe, ContactSet.flat(swing), (swing,), mode)
    generalized = sum(
        air.contact_jacobian(q, point).T @ impulse
        for stage in result.stages
        for point, impulse in stage.impulses.items()
    )
    D = air.mass_matrix(q)
    np.testing.assert_allclose(D @ (result.v_post - v), generalized, rtol=0, atol=1e-10)
    assert f"{swing}_B" in result.contacts_after  # the landing sole's toe tip stays down
    _, J = constraint_rows(air, q, result.contacts_after.points, (swing,))
    np.testing.assert_allclose(J @ result.v_post, 0.0, rtol=0, atol=1e-10)
    loss = 0.5 * v @ D @ v - 0.5 * result.v_post @ D @ result.v_post
    assert result.energy_loss == pytest.approx(loss, abs=1e-9)
    assert result.energy_loss >= 0.0
    assert result.energy_loss == pytest.approx(stored[f"energy_loss_{mode}_j"][index], abs=1e-9)


def test_the_stored_states_are_touchdowns_of_the_references(
    robot: Robot, stored: dict[str, np.ndarray]
) -> None:
    """The states alternate supports from the left, and each swing sole is about to land."""
    assert stored["support"].tolist() == ["left", "right", "left"]
    assert stored["q_air"].shape == stored["v_air"].shape == (3, 11)
    for support, q, v in zip(stored["support"], stored["q_air"], stored["v_air"], strict=True):
        air, swing = robot.model(str(support), "air"), other_side(str(support))
        for p in "AB":
            assert abs(air.frame_position(q, f"{swing}_{p}")[1]) < 1e-6  # on the ground
        assert vz(air, q, v, f"{swing}_B") < 0.0  # coming down
