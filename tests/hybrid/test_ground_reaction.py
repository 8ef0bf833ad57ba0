"""The ground reaction at the support foot is Newton-Euler for the whole robot, and its checks."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.hybrid.ground_reaction import GroundReactionModel, support_interval
from biped9.model import SIDES, PhaseModel, Robot

G = 9.81
PAPER_MASS_KG = 75.76
seeds = st.integers(min_value=0, max_value=2**32 - 1)
#: The touchdown pose (kick 19.9 deg, swing leg 27/27 deg), trunk upright.
TOUCHDOWN = np.array([0.3469, 0.0, 0.0, -0.3469, -0.471, 0.471, 0.0, 0.0])


@pytest.fixture(scope="module", params=SIDES)
def ground(request: pytest.FixtureRequest, robot: Robot) -> tuple[str, GroundReactionModel]:
    return request.param, GroundReactionModel(robot, request.param)


def random_motion(seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.uniform(-0.5, 0.5, 8), rng.uniform(-2.0, 2.0, 8), rng.uniform(-10.0, 10.0, 8)


def centre_of_mass(air: PhaseModel, j: np.ndarray, jd: np.ndarray, jdd: np.ndarray):
    """(c, c', c'') of the robot in the sagittal plane, (x, z) each, root held at M."""
    q, v, a = (np.concatenate((np.zeros(3), x)) for x in (j, jd, jdd))
    data = air.model.createData()
    pin.centerOfMass(air.model, data, q, v, a)
    return data.com[0][[0, 2]], data.vcom[0][[0, 2]], data.acom[0][[0, 2]]


def angular_momentum_about_M(air: PhaseModel, j: np.ndarray, jd: np.ndarray) -> float:
    """The robot's angular momentum about the support M (fixed, at the origin) [kg m^2/s]."""
    q, v = np.concatenate((np.zeros(3), j)), np.concatenate((np.zeros(3), jd))
    data = air.model.createData()
    h = pin.computeCentroidalMomentum(air.model, data, q, v)
    c = data.com[0][[0, 2]]
    p = h.linear[[0, 2]]
    return float(h.angular[1] + c[1] * p[0] - c[0] * p[1])


def test_standing_still_carries_the_weight_under_the_cog(
    robot: Robot, ground: tuple[str, GroundReactionModel]
) -> None:
    support, model = ground
    zero = np.zeros(8)
    reaction = model.reaction(zero, zero, zero, "foot_flat")
    np.testing.assert_allclose(reaction.force, [0.0, PAPER_MASS_KG * G], atol=1e-9)
    cog = robot.model(support, "kick").center_of_mass(zero)
    assert reaction.cop == pytest.approx(cog[0], abs=1e-12)
    assert reaction.cop == pytest.approx(-0.0307, abs=1e-4)  # behind M, ahead of A
    assert reaction.friction_ratio == 0.0
    A, B = robot.foot(support).A[0], robot.foot(support).B[0]
    assert reaction.cop_margin == pytest.approx(min(cog[0] - A, B - cog[0]), abs=1e-12)
    assert reaction.feasible(mu=0.1)


@settings(max_examples=25, deadline=None)
@given(seed=seeds)
def test_force_is_mass_times_cog_acceleration_minus_gravity(
    robot: Robot, ground: tuple[str, GroundReactionModel], seed: int
) -> None:
    support, model = ground
    j, jd, jdd = random_motion(seed)
    _, _, acom = centre_of_mass(robot.model(support, "air"), j, jd, jdd)
    F_x, F_z, _ = model.wrench(j, jd, jdd)
    expected = robot.total_mass * (acom - np.array([0.0, -G]))
    np.testing.assert_allclose([F_x, F_z], expected, rtol=1e-10, atol=1e-9)


@settings(max_examples=25, deadline=None)
@given(seed=seeds)
def test_moment_is_the_rate_of_angular_momentum_about_M(
    robot: Robot, ground: tuple[str, GroundReactionModel], seed: int
) -> None:
    """Euler about the fixed M: dL_M/dt = M_ground + (c x m g)_y = M_ground + m g c_x; dL_M/dt by
    central differences along j(t) = j + j' t + j'' t^2 / 2."""
    support, model = ground
    air = robot.model(support, "air")
    j, jd, jdd = random_motion(seed)
    h = 1e-6
    L_plus = angular_momentum_about_M(air, j + jd * h + 0.5 * jdd * h * h, jd + jdd * h)
    L_minus = angular_momentum_about_M(air, j - jd * h + 0.5 * jdd * h * h, jd - jdd * h)
    dL = (L_plus - L_minus) / (2 * h)
    c, _, _ = centre_of_mass(air, j, jd, jdd)
    M_y = model.wrench(j, jd, jdd)[2]
    assert M_y == pytest.approx(dL - robot.total_mass * G * c[0], rel=1e-6, abs=1e-4)


def test_support_intervals(robot: Robot) -> None:
    for side in SIDES:
        foot = robot.foot(side)
        flat = support_interval(robot, side, "foot_flat")
        kick = support_interval(robot, side, "kick")
        assert (flat.low, flat.high) == (float(foot.A[0]), float(foot.B[0]))
        assert (kick.low, kick.high) == (0.0, float(foot.B[0]))
        assert flat.length == pytest.approx(0.2063, abs=1e-4)  # the whole sole, A to B
        assert kick.length == pytest.approx(0.1077, abs=1e-12)  # the toe segment, M to B
        model = GroundReactionModel(robot, side)
        assert model.intervals == {"foot_flat": flat, "kick": kick}


def test_cop_outside_the_foot_is_infeasible(ground: tuple[str, GroundReactionModel]) -> None:
    """Leaning forward 0.3 rad at the ankle, at rest: the c.o.g. (and CoP) is beyond the toe."""
    _, model = ground
    lean = np.array([0.0, 0.3, 0.0, -0.3, 0.0, 0.0, 0.0, 0.0])
    zero = np.zeros(8)
    reaction = model.reaction(lean, zero, zero, "foot_flat")
    assert reaction.cop == pytest.approx(0.2234, abs=1e-4)
    assert reaction.cop_margin == pytest.approx(0.1077 - reaction.cop, abs=1e-12)
    assert reaction.cop_margin < 0.0
    assert not reaction.feasible(mu=10.0)


def test_friction_limit(ground: tuple[str, GroundReactionModel]) -> None:
    """Accelerating the ankle forward from upright needs a forward push of the ground."""
    _, model = ground
    zero = np.zeros(8)
    accelerate = np.array([0.0, 0.5, 0.0, -0.5, 0.0, 0.0, 0.0, 0.0])
    reaction = model.reaction(zero, zero, accelerate, "foot_flat")
    assert reaction.force[0] > 0.0
    assert reaction.friction_ratio == pytest.approx(abs(reaction.force[0]) / reaction.force[1])
    assert reaction.friction_ratio == pytest.approx(0.0438, abs=1e-4)
    assert reaction.cop_margin > 0.0
    assert reaction.feasible(mu=0.05)
    assert not reaction.feasible(mu=0.04)


def test_ground_cannot_pull(ground: tuple[str, GroundReactionModel]) -> None:
    """Pitching the whole leg hard about M throws the c.o.g. down faster than g: F_z < 0."""
    _, model = ground
    throw = np.array([60.0, 0.0, 0.0, -60.0, 0.0, 0.0, 0.0, 0.0])
    reaction = model.reaction(TOUCHDOWN, np.zeros(8), throw, "kick")
    assert reaction.force[1] < 0.0
    assert np.isnan(reaction.cop)
    assert reaction.friction_ratio == np.inf
    assert reaction.cop_margin == -np.inf
    assert not reaction.feasible(mu=100.0)


def test_kick_cop_is_measured_from_M(ground: tuple[str, GroundReactionModel]) -> None:
    """At rest in the touchdown pose the c.o.g. is ~0.30 m ahead of M, far beyond the toe tip:
    a kick that comes to rest there cannot be held (DESIGN, "Is the gait physically possible")."""
    _, model = ground
    zero = np.zeros(8)
    reaction = model.reaction(TOUCHDOWN, zero, zero, "kick")
    assert reaction.cop == pytest.approx(0.30, abs=0.01)
    assert reaction.cop_margin == pytest.approx(0.1077 - reaction.cop, abs=1e-12)


def test_a_shrunk_interval_loses_the_fraction_at_each_end(robot: Robot) -> None:
    flat = support_interval(robot, "left", "foot_flat")
    shrunk = flat.shrunk(0.15)
    assert shrunk.low == pytest.approx(flat.low + 0.15 * flat.length)
    assert shrunk.high == pytest.approx(flat.high - 0.15 * flat.length)
    assert shrunk.length == pytest.approx(0.7 * flat.length)
