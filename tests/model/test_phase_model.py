"""Physical invariants of every phase model: D, C, G, energy, contact Jacobians."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.errors import ShapeError, UnknownNameError
from biped9.model import PhaseModel, RigidBodyDynamics, Robot

PHASE_MODELS = [(s, p) for s in ("left", "right") for p in ("foot_flat", "kick", "air")]
CONTACT_POINTS = ["left_A", "left_B", "right_A", "right_B"]
seeds = st.integers(min_value=0, max_value=2**32 - 1)


@pytest.fixture(scope="module", params=PHASE_MODELS, ids="-".join)
def model(robot: Robot, request: pytest.FixtureRequest) -> PhaseModel:
    """Each phase model of the nominal robot in turn: (support, phase) of `PHASE_MODELS`."""
    support, phase = request.param
    return robot.model(support, phase)


def random_state(model: RigidBodyDynamics, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """A generic state: joint angles in [-1, 1] rad, velocities in [-2, 2] (SI)."""
    rng = np.random.default_rng(seed)
    return rng.uniform(-1.0, 1.0, model.nq), rng.uniform(-2.0, 2.0, model.nv)


@settings(max_examples=8, deadline=None)
@given(seed=seeds)
def test_mass_matrix_symmetric_positive_definite(model: PhaseModel, seed: int) -> None:
    q, _ = random_state(model, seed)
    D = model.mass_matrix(q)
    assert D.shape == (model.nv, model.nv)
    np.testing.assert_allclose(D, D.T, rtol=0, atol=1e-12)
    assert np.linalg.eigvalsh(D).min() > 0.0


@settings(max_examples=8, deadline=None)
@given(seed=seeds)
def test_mass_matrix_derivative_minus_twice_coriolis_is_skew(model: PhaseModel, seed: int) -> None:
    """D' - 2C is skew-symmetric (paper eq. 9), D' by central differences along v."""
    q, v = random_state(model, seed)
    h = 1e-6
    D_dot = (model.mass_matrix(q + h * v) - model.mass_matrix(q - h * v)) / (2.0 * h)
    N = D_dot - 2.0 * model.coriolis_matrix(q, v)
    scale = 1.0 + np.abs(D_dot).max()
    assert np.abs(N + N.T).max() <= 1e-6 * scale
    # and C v + G is what the RNEA gives for zero acceleration
    np.testing.assert_allclose(
        model.coriolis_matrix(q, v) @ v + model.gravity(q),
        model.nonlinear_effects(q, v),
        atol=1e-9,
    )


def test_forward_and_inverse_dynamics_agree(model: PhaseModel) -> None:
    q, v = random_state(model, 3)
    tau = np.random.default_rng(4).uniform(-20.0, 20.0, model.nv)
    a = model.forward_dynamics(q, v, tau)
    np.testing.assert_allclose(model.inverse_dynamics(q, v, a), tau, atol=1e-8)
    D = model.mass_matrix(q)
    np.testing.assert_allclose(D @ a + model.nonlinear_effects(q, v), tau, atol=1e-8)


def _rk4_energy_drift(model: PhaseModel, q: np.ndarray, v: np.ndarray, dt: float) -> float:
    """Largest |E(t) - E(0)| [J] over 1 s of free motion (zero torque, gravity on), by RK4."""
    zero = np.zeros(model.nv)

    def f(q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return v, model.forward_dynamics(q, v, zero)

    e0 = sum(model.energy(q, v))
    drift = 0.0
    for _ in range(round(1.0 / dt)):
        k1 = f(q, v)
        k2 = f(q + 0.5 * dt * k1[0], v + 0.5 * dt * k1[1])
        k3 = f(q + 0.5 * dt * k2[0], v + 0.5 * dt * k2[1])
        k4 = f(q + dt * k3[0], v + dt * k3[1])
        q = q + dt / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0])
        v = v + dt / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])
        drift = max(drift, abs(sum(model.energy(q, v)) - e0))
    return drift


#: Energy tolerance [J] for RK4 at dt = 1e-4 s over 1 s: the robot falls and its light feet whip
#: (joint rates reach a few hundred rad/s), E(0) is about 700 J; the drift is about 0.02 J.
ENERGY_TOLERANCE_J = 0.1


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2])
def test_kick_model_conserves_energy_without_torque(robot: Robot, seed: int) -> None:
    kick = robot.model("left", "kick")
    rng = np.random.default_rng(seed)
    q0, v0 = rng.uniform(-0.3, 0.3, 8), rng.uniform(-0.5, 0.5, 8)
    drift_fine = _rk4_energy_drift(kick, q0, v0, dt=1e-4)
    assert drift_fine < ENERGY_TOLERANCE_J
    # the drift is the integrator's: RK4 at twice the step drifts ~2^4-2^5 times more
    drift_coarse = _rk4_energy_drift(kick, q0, v0, dt=2e-4)
    assert drift_coarse > 8.0 * drift_fine


@settings(max_examples=5, deadline=None)
@given(seed=seeds)
def test_contact_jacobians_are_derivatives_of_positions(model: PhaseModel, seed: int) -> None:
    q, v = random_state(model, seed)
    h = 1e-6
    for point in CONTACT_POINTS:
        J = model.contact_jacobian(q, point)
        assert J.shape == (2, model.nv)
        J_fd = np.column_stack(
            [
                (model.frame_position(q + h * e, point) - model.frame_position(q - h * e, point))
                / (2.0 * h)
                for e in np.eye(model.nv)
            ]
        )
        np.testing.assert_allclose(J, J_fd, atol=1e-8)
        np.testing.assert_allclose(model.frame_velocity(q, v, point)[:2], J @ v, atol=1e-10)


def test_frame_pitch_rate_is_derivative_of_pitch(model: PhaseModel) -> None:
    q, v = random_state(model, 11)
    h = 1e-6
    for frame in ("left_A", "right_B", "trunk_top"):
        rate = (model.frame_pitch(q + h * v, frame) - model.frame_pitch(q - h * v, frame)) / (2 * h)
        assert model.frame_velocity(q, v, frame)[2] == pytest.approx(rate, abs=1e-7)


def test_results_are_not_overwritten_by_the_next_call(robot: Robot) -> None:
    """Pinocchio keeps results in its Data; the wrappers must hand out copies."""
    kick = robot.model("left", "kick")
    q1, v1 = random_state(kick, 1)
    q2, v2 = random_state(kick, 2)
    results = [
        (lambda q, v: kick.mass_matrix(q)),
        (lambda q, v: kick.coriolis_matrix(q, v)),
        (lambda q, v: kick.gravity(q)),
        (lambda q, v: kick.forward_dynamics(q, v, v)),
        (lambda q, v: kick.contact_jacobian(q, "right_B")),
        (lambda q, v: kick.frame_position(q, "right_B")),
        (lambda q, v: kick.center_of_mass(q)),
    ]
    for f in results:
        first = f(q1, v1)
        kept = first.copy()
        f(q2, v2)
        np.testing.assert_array_equal(first, kept)


def test_wraps_any_pinocchio_model(robot: Robot) -> None:
    kick = robot.model("left", "kick")
    dynamics = RigidBodyDynamics(kick.model)
    q, _ = random_state(kick, 5)
    np.testing.assert_allclose(dynamics.mass_matrix(q), kick.mass_matrix(q))
    assert dynamics.frame_id("right_B") == kick.model.getFrameId("right_B")


def test_unknown_frame_lists_the_frames(robot: Robot) -> None:
    kick = robot.model("left", "kick")
    with pytest.raises(UnknownNameError, match=r"unknown frame 'left_C'; frames are: .*left_A"):
        kick.contact_jacobian(np.zeros(8), "left_C")
    with pytest.raises(UnknownNameError, match="unknown frame 'toe'"):
        kick.frame_position(np.zeros(8), "toe")


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda m: m.mass_matrix(np.zeros(7)), r"expected q of shape \(8,\), got \(7,\)"),
        (lambda m: m.gravity(np.zeros(11)), r"expected q of shape \(8,\), got \(11,\)"),
        (
            lambda m: m.coriolis_matrix(np.zeros(8), np.zeros(3)),
            r"expected v of shape \(8,\), got \(3,\)",
        ),
        (
            lambda m: m.forward_dynamics(np.zeros(8), np.zeros(8), np.zeros(2)),
            r"expected tau of shape \(8,\), got \(2,\)",
        ),
        (
            lambda m: m.inverse_dynamics(np.zeros(8), np.zeros(8), np.zeros((8, 2))),
            r"expected a of shape \(8,\), got \(8, 2\)",
        ),
        (
            lambda m: m.contact_jacobian(np.zeros(9), "left_A"),
            r"expected q of shape \(8,\), got \(9,\)",
        ),
        (
            lambda m: m.frame_velocity(np.zeros(8), np.zeros(1), "left_A"),
            r"expected v of shape \(8,\), got \(1,\)",
        ),
        (lambda m: m.center_of_mass(np.zeros(3)), r"expected q of shape \(8,\), got \(3,\)"),
        (lambda m: m.mass_matrix([0.0] * 8), r"expected q as a numpy array .*got list"),
    ],
)
def test_wrong_shapes_say_which_input(robot: Robot, call, message: str) -> None:
    with pytest.raises(ShapeError, match=message):
        call(robot.model("left", "kick"))


@pytest.mark.parametrize("phase", ["kick", "air"])
def test_one_pass_kinematics_give_the_per_frame_numbers(robot: Robot, phase: str) -> None:
    """`frame_positions`, `frame_points` and `frame_state` are `frame_position`, `frame_pitch`,
    `frame_velocity`."""
    model = robot.model("left", phase)
    rng = np.random.default_rng(3)
    names = ("right_A", "right_M", "right_toe", "trunk_top")
    for _ in range(5):
        q, v = rng.normal(0.0, 0.4, model.nq), rng.normal(0.0, 2.0, model.nv)
        expected = np.array([model.frame_position(q, name) for name in names])
        np.testing.assert_array_equal(model.frame_positions(q, names), expected)
        assert model.frame_points(q, names) == [(x, z) for x, z in expected.tolist()]
        pose, velocity = model.frame_state(q, v, "right_toe")
        np.testing.assert_array_equal(pose[:2], model.frame_position(q, "right_toe"))
        assert pose[2] == model.frame_pitch(q, "right_toe")
        np.testing.assert_array_equal(velocity, model.frame_velocity(q, v, "right_toe"))
