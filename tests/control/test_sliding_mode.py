"""The sliding-mode controller of Section 4: its laws, the sliding condition, and tracking."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.control import (
    ComputedTorqueController,
    ControllerSettings,
    ModelErrorBound,
    Reference,
    SlidingModeController,
    SlidingModeState,
    model_error,
    premise_violations,
)
from biped9.control.gains import effective_inertia
from biped9.control.sliding_mode import LIGHT_JOINT_INERTIA, LIGHT_JOINT_LAYER_FACTOR
from biped9.errors import ShapeError, UnknownNameError
from biped9.model import PAPER_ERRORS, ParameterErrors, RigidBodyDynamics

NO_UNCERTAINTY = ParameterErrors()


def _random_call(model: RigidBodyDynamics, seed: int) -> tuple[np.ndarray, np.ndarray, Reference]:
    rng = np.random.default_rng(seed)
    n = model.nv
    q = rng.uniform(-1, 1, n)
    v = rng.normal(0, 1, n)
    ref = Reference(q + rng.normal(0, 0.05, n), v + rng.normal(0, 0.3, n), rng.normal(0, 2, n))
    return q, v, ref


# --- the laws ---------------------------------------------------------------------------------
def test_state_follows_eqs_11_to_13(double_pendulum: RigidBodyDynamics) -> None:
    lam = np.array([15.0, 30.0])
    smc = SlidingModeController(ControllerSettings(lambda_=lam))
    assert smc.state is None
    q, v, ref = _random_call(double_pendulum, 0)
    smc.torque(0.0, double_pendulum, q, v, ref)
    state = smc.state
    assert state is not None
    q_err, v_err = q - ref.q, v - ref.qd
    np.testing.assert_allclose(state.s, v_err + lam * q_err)  # eq. (11)
    np.testing.assert_allclose(state.qd_r, ref.qd - lam * q_err)  # eq. (13)
    np.testing.assert_allclose(state.s, v - state.qd_r)  # eq. (12)
    np.testing.assert_allclose(state.qdd_r, ref.qdd - lam * v_err)
    smc.reset()
    assert smc.state is None


@pytest.mark.parametrize("switching", ["sat", "sign"])
def test_torque_is_eq_17_minus_the_switching_term(
    double_pendulum: RigidBodyDynamics, switching: str
) -> None:
    phi = np.array([0.05, 0.5])
    smc = SlidingModeController(
        ControllerSettings(lambda_=20.0, phi=phi, eta=0.2), switching=switching
    )
    q, v, ref = _random_call(double_pendulum, 1)
    tau = smc.torque(0.0, double_pendulum, q, v, ref)
    state = smc.state
    assert state is not None
    m = double_pendulum
    tau_hat = m.mass_matrix(q) @ state.qdd_r + m.coriolis_matrix(q, v) @ state.qd_r + m.gravity(q)
    if switching == "sign":  # eq. (16)
        expected = tau_hat - state.K * np.sign(state.s)
    else:  # eqs. (21), (22)
        K_bar = np.maximum(state.K - phi, 0.0)
        assert K_bar[0] > 0.0 == K_bar[1]  # one joint with K > Phi, one clamped
        expected = tau_hat - K_bar * np.clip(state.s / phi, -1, 1)
    np.testing.assert_allclose(tau, expected, rtol=1e-12, atol=1e-12)


def test_gain_is_the_bound_plus_eta(double_pendulum: RigidBodyDynamics) -> None:
    smc = SlidingModeController(ControllerSettings(lambda_=20.0, eta=[0.1, 0.3]))
    q, v, ref = _random_call(double_pendulum, 2)
    smc.torque(0.0, double_pendulum, q, v, ref)
    state = smc.state
    assert state is not None
    bound = ModelErrorBound(double_pendulum.model).torque_error(q, v, state.qd_r, state.qdd_r)
    np.testing.assert_allclose(state.K, bound + np.array([0.1, 0.3]))  # eq. (18)


def test_k_bar_is_clamped_at_zero(double_pendulum: RigidBodyDynamics) -> None:
    # K - Phi < 0 (no uncertainty, Phi > eta): no switching term at all, only eq. (17)
    smc = SlidingModeController(
        ControllerSettings(lambda_=20.0, phi=1.0, eta=0.1, bounds=NO_UNCERTAINTY)
    )
    q, v, ref = _random_call(double_pendulum, 3)
    tau = smc.torque(0.0, double_pendulum, q, v, ref)
    state = smc.state
    assert state is not None
    expected = double_pendulum.inverse_dynamics(q, v, state.qdd_r) - (
        double_pendulum.coriolis_matrix(q, v) @ state.s
    )
    np.testing.assert_allclose(tau, expected, rtol=1e-12, atol=1e-14)


# --- the sliding condition (eqs. 19, 20) holds for any plant in the box --------------------------
@pytest.fixture(scope="module", params=["double_pendulum", "kick"])
def chain(
    chains: dict[str, RigidBodyDynamics], request: pytest.FixtureRequest
) -> RigidBodyDynamics:
    """The nominal model of each sliding-condition test in turn."""
    return chains[request.param]


def _unit_vectors(n: int) -> st.SearchStrategy[np.ndarray]:
    """(n,) vectors with every entry in [-1, 1]."""
    return st.lists(st.floats(-1, 1), min_size=n, max_size=n).map(np.array)


def _plant_in_the_box(
    nominal: RigidBodyDynamics, perturb: Callable[..., RigidBodyDynamics], data: st.DataObject
) -> RigidBodyDynamics:
    """A true plant with every link's mass, inertia, length and c.o.g. drawn in the paper's box."""
    b = PAPER_ERRORS
    unit = _unit_vectors(nominal.nv)
    return perturb(
        nominal.model,
        mass=1 + b.mass * data.draw(unit),
        inertia=1 + b.inertia * data.draw(unit),
        length=1 + b.length * data.draw(unit),
        com=1 + b.com * data.draw(unit),
    )


def _lyapunov_rate(
    true: RigidBodyDynamics, q: np.ndarray, v: np.ndarray, tau: np.ndarray, state: SlidingModeState
) -> tuple[float, float]:
    """d/dt (1/2 s^T D s) = s^T D s' + s^T C s on the true plant (D, C true), and its rounding."""
    s = state.s
    s_dot = true.forward_dynamics(q, v, tau) - state.qdd_r  # s = q' - q_r'
    V_dot = s @ true.mass_matrix(q) @ s_dot + s @ true.coriolis_matrix(q, v) @ s
    return float(V_dot), 1e-9 * (1 + np.abs(tau).max()) * (1 + np.abs(s).max())


@pytest.mark.slow
@settings(max_examples=40, deadline=None)
@given(data=st.data())
def test_sliding_condition(
    chain: RigidBodyDynamics,
    perturb: Callable[..., RigidBodyDynamics],
    data: st.DataObject,
) -> None:
    """d/dt (1/2 s^T D s) = s^T D s' + s^T C s <= -sum eta |s| (eq. 19, sgn law; D, C true);
    with the boundary layer, outside it: <= sum (Phi - eta) |s| (eq. 20, K_bar = K - Phi)."""
    unit = _unit_vectors(chain.nv)
    true = _plant_in_the_box(chain, perturb, data)
    q = data.draw(unit) * np.pi
    v = data.draw(unit) * 3
    ref = Reference(q - 0.2 * data.draw(unit), v - data.draw(unit), 5 * data.draw(unit))
    eta, phi = 0.05, 1e-3
    for switching in ("sign", "sat"):
        smc = SlidingModeController(
            ControllerSettings(lambda_=20.0, phi=phi, eta=eta, bounds=PAPER_ERRORS),
            switching=switching,
        )
        tau = smc.torque(0.0, chain, q, v, ref)
        state = smc.state
        assert state is not None
        s = state.s
        V_dot, slack = _lyapunov_rate(true, q, v, tau, state)
        if switching == "sign":
            assert V_dot <= -eta * np.abs(s).sum() + slack
        elif (np.abs(s) >= phi).all():
            assert V_dot <= (phi - eta) * np.abs(s).sum() + slack


@pytest.mark.slow
@settings(max_examples=40, deadline=None)
@given(data=st.data())
def test_sliding_condition_with_the_balanced_layer(
    chain: RigidBodyDynamics,
    perturb: Callable[..., RigidBodyDynamics],
    data: st.DataObject,
) -> None:
    """The default layer (phi="balanced", Phi_i = K_i / (lambda_i m_i), 3 lambda on the light
    joints): outside it on every joint the switching term is K sgn(s), so eq. (19) holds for any
    plant in the box, d/dt (1/2 s^T D s) <= -sum eta |s|; inside, the term is bounded by K.

    The state is drawn at rest with q~ = 0 and q_r'' = 0, so that K is the gravity's error bound
    plus eta and does not grow with s, and |s| of 20-60 rad/s puts every joint outside."""
    unit = _unit_vectors(chain.nv)
    true = _plant_in_the_box(chain, perturb, data)
    q, v = data.draw(unit) * np.pi, np.zeros(chain.nv)
    lam, eta = 20.0, 0.05
    smc = SlidingModeController(ControllerSettings(lambda_=lam, eta=eta, bounds=PAPER_ERRORS))
    assert smc.phi == "balanced"
    inertia = effective_inertia(chain, q)
    bandwidth = np.where(inertia < LIGHT_JOINT_INERTIA, LIGHT_JOINT_LAYER_FACTOR * lam, lam)

    def call(s: np.ndarray) -> np.ndarray:
        # s = q~' + lam q~ with q~ = 0, and q_r'' = q_d'' - lam q~' = 0
        return smc.torque(0.0, chain, q, v, Reference(q.copy(), v - s, lam * s))

    sign = np.where(data.draw(unit) >= 0.0, 1.0, -1.0)
    inside = sign * 1e-3 * (1.5 + data.draw(unit))
    tau = call(inside)
    state = smc.state
    assert state is not None
    np.testing.assert_allclose(state.qdd_r, 0.0, atol=1e-9)
    layer = state.K / (bandwidth * inertia)  # Phi: K does not depend on s at rest
    # inside the layer the term is the linear feedback, bounded by K
    switching = state.tau_hat - tau
    in_layer = np.abs(inside) < layer
    np.testing.assert_allclose(
        switching[in_layer], (bandwidth * inertia * inside)[in_layer], rtol=1e-9
    )
    assert np.all(np.abs(switching) <= state.K * (1 + 1e-12))
    # out of it on every joint: the sgn law, and eq. (19)
    K = state.K
    tau = call(sign * layer * (1.5 + 0.5 * data.draw(unit)))
    state = smc.state
    assert state is not None
    np.testing.assert_allclose(state.K, K, rtol=1e-12)
    switching = state.tau_hat - tau
    np.testing.assert_allclose(switching, state.K * np.sign(state.s), rtol=1e-12)
    V_dot, slack = _lyapunov_rate(true, q, v, tau, state)
    assert V_dot <= -eta * np.abs(state.s).sum() + slack


# --- derivatives by finite differences ---------------------------------------------------------
def test_reference_velocity_and_acceleration_by_finite_differences(
    double_pendulum: RigidBodyDynamics,
) -> None:
    # along a smooth state trajectory and a smooth reference, q_r'' = d/dt q_r' and
    # s = d/dt q~ + Lambda q~
    lam = np.array([10.0, 25.0])
    smc = SlidingModeController(ControllerSettings(lambda_=lam))

    def q_of(t: float) -> tuple[np.ndarray, np.ndarray]:
        return np.array([np.sin(1.3 * t), t**2]), np.array([1.3 * np.cos(1.3 * t), 2 * t])

    def ref_of(t: float) -> Reference:
        return Reference(
            q=np.array([np.cos(t), 0.5 * t**3]),
            qd=np.array([-np.sin(t), 1.5 * t**2]),
            qdd=np.array([-np.cos(t), 3.0 * t]),
        )

    def call(t: float) -> SlidingModeState:
        q, v = q_of(t)
        smc.torque(t, double_pendulum, q, v, ref_of(t))
        assert smc.state is not None
        return smc.state

    h = 1e-5
    for t in (0.1, 0.7, 1.5):
        now, before, after = call(t), call(t - h), call(t + h)
        np.testing.assert_allclose(now.qdd_r, (after.qd_r - before.qd_r) / (2 * h), atol=1e-6)
        q_err = lambda tt: q_of(tt)[0] - ref_of(tt).q  # noqa: E731
        q_err_dot = (q_err(t + h) - q_err(t - h)) / (2 * h)
        np.testing.assert_allclose(now.s, q_err_dot + lam * q_err(t), atol=1e-6)


# --- closed loop on the double pendulum --------------------------------------------------------
@pytest.mark.slow
def test_exact_model_tracks_to_the_sampling_error(
    double_pendulum: RigidBodyDynamics,
    closed_loop: Callable[..., Any],
    pendulum_reference: Callable[[float], Reference],
) -> None:
    # no uncertainty: K = eta; eta slightly above Phi keeps a small K_bar/Phi damping of s.
    # What remains is the zero-order hold's O(dt) error: < 1e-3 rad on a 0.5-0.7 rad swing at
    # 2 ms, about half of it at 1 ms.
    errors = []
    for dt in (2e-3, 1e-3):
        smc = SlidingModeController(
            ControllerSettings(lambda_=20.0, phi=0.05, eta=0.06, bounds=NO_UNCERTAINTY)
        )
        run = closed_loop(
            double_pendulum, double_pendulum, smc, pendulum_reference, 3.0, dt, substeps=4
        )
        errors.append(run.max_error)
    assert errors[0] < 1e-3
    assert errors[1] < 0.7 * errors[0]


@pytest.mark.slow
def test_robust_to_a_plant_in_the_box_where_computed_torque_is_not(
    double_pendulum: RigidBodyDynamics,
    pendulum_in_the_box: RigidBodyDynamics,
    closed_loop: Callable[..., Any],
    pendulum_reference: Callable[[float], Reference],
) -> None:
    # the controllers keep the nominal model
    smc = SlidingModeController(ControllerSettings(lambda_=20.0, phi=0.05, eta=0.05))
    smc_run = closed_loop(pendulum_in_the_box, double_pendulum, smc, pendulum_reference, 4.0)
    ct_run = closed_loop(
        pendulum_in_the_box,
        double_pendulum,
        ComputedTorqueController(ControllerSettings(lambda_=20.0)),
        pendulum_reference,
        4.0,
    )
    smc_error = smc_run.max_error
    ct_error = ct_run.max_error
    assert smc_error < 0.05  # rad
    assert ct_error > 4 * smc_error
    # the plant is in the box, so the premise of the sliding condition never failed
    assert smc_run.premise_violations == 0


def test_premise_fails_outside_the_box(
    double_pendulum: RigidBodyDynamics,
    perturb: Callable[..., RigidBodyDynamics],
) -> None:
    plant = perturb(double_pendulum.model, mass=3.0, inertia=3.0)  # the paper's 200 %
    smc = SlidingModeController(ControllerSettings(lambda_=20.0))
    q, v, ref = _random_call(double_pendulum, 4)
    smc.torque(0.0, double_pendulum, q, v, ref)
    state = smc.state
    assert state is not None
    error = model_error(plant, double_pendulum, q, v, state.qd_r, state.qdd_r)
    assert state.premise_violations(error) == premise_violations(error, state.K, 0.1) > 0


def test_diagnostics_count_the_premise_violations_of_the_last_call(
    double_pendulum: RigidBodyDynamics,
    perturb: Callable[..., RigidBodyDynamics],
) -> None:
    plant = perturb(double_pendulum.model, mass=3.0, inertia=3.0)
    smc = SlidingModeController(ControllerSettings(lambda_=20.0))
    q, v, ref = _random_call(double_pendulum, 4)
    assert smc.diagnostics(plant, q, v).sliding_violations == 0  # no call yet
    smc.torque(0.0, double_pendulum, q, v, ref)
    state = smc.state
    assert state is not None
    error = model_error(plant, double_pendulum, q, v, state.qd_r, state.qdd_r)
    expected = premise_violations(error, state.K, 0.1)
    assert smc.diagnostics(plant, q, v).sliding_violations == expected > 0
    # the exact plant breaks nothing
    assert smc.diagnostics(double_pendulum, q, v).sliding_violations == 0


def test_torque_and_diagnostics_are_torque_then_diagnostics(
    double_pendulum: RigidBodyDynamics,
    perturb: Callable[..., RigidBodyDynamics],
) -> None:
    plant = perturb(double_pendulum.model, mass=3.0, inertia=3.0)
    smc = SlidingModeController(ControllerSettings(lambda_=20.0))
    q, v, ref = _random_call(double_pendulum, 4)
    tau, diagnostics = smc.torque_and_diagnostics(0.0, double_pendulum, plant, q, v, ref)
    assert np.array_equal(tau, smc.torque(0.0, double_pendulum, q, v, ref))
    assert diagnostics == smc.diagnostics(plant, q, v)
    assert diagnostics.sliding_violations > 0


def test_diagnostics_at_another_state_take_the_model_error_there(
    double_pendulum: RigidBodyDynamics,
) -> None:
    """Not the call's tau^ minus the plant's torque there: with K = 0 any difference counts."""
    settings_ = ControllerSettings(lambda_=20.0, eta=0.0, bounds=NO_UNCERTAINTY)
    smc = SlidingModeController(settings_)
    q, v, ref = _random_call(double_pendulum, 4)
    smc.torque(0.0, double_pendulum, q, v, ref)
    assert smc.diagnostics(double_pendulum, q + 0.1, v).sliding_violations == 0
    assert smc.diagnostics(double_pendulum, q, v + 0.1).sliding_violations == 0


@pytest.mark.parametrize("phi", ["balanced", 0.05])
@pytest.mark.parametrize("switching", ["sat", "sign"])
def test_no_margin_and_no_uncertainty_gives_the_nominal_torque(
    double_pendulum: RigidBodyDynamics, phi: str | float, switching: str
) -> None:
    """eta = 0 and zero bounds make K = 0: no robust term, eq. (17) alone, never NaN."""
    settings_ = ControllerSettings(lambda_=20.0, phi=phi, eta=0.0, bounds=NO_UNCERTAINTY)
    smc = SlidingModeController(settings_, switching=switching)
    q, v, ref = _random_call(double_pendulum, 6)
    on_track = Reference(q, v, ref.qdd)  # s = 0: the balanced layer's 0 / 0
    for reference in (ref, on_track):
        tau = smc.torque(0.0, double_pendulum, q, v, reference)
        state = smc.state
        assert state is not None
        assert not state.K.any()
        m = double_pendulum
        tau_hat = (
            m.mass_matrix(q) @ state.qdd_r + m.coriolis_matrix(q, v) @ state.qd_r + m.gravity(q)
        )
        np.testing.assert_allclose(tau, tau_hat, rtol=1e-12, atol=1e-12)


# --- model_error and premise_violations ---------------------------------------------------------
def test_model_error_is_the_nominal_minus_the_true_torque(
    double_pendulum: RigidBodyDynamics, perturb: Callable[..., RigidBodyDynamics]
) -> None:
    plant = perturb(double_pendulum.model, mass=1.2, com=0.9)
    rng = np.random.default_rng(5)
    q, v, w, a = (rng.normal(size=2) for _ in range(4))
    error = model_error(plant, double_pendulum, q, v, w, a)
    expected = (
        double_pendulum.mass_matrix(q) @ a
        + double_pendulum.coriolis_matrix(q, v) @ w
        + double_pendulum.gravity(q)
        - (plant.mass_matrix(q) @ a + plant.coriolis_matrix(q, v) @ w + plant.gravity(q))
    )
    np.testing.assert_allclose(error, expected, rtol=1e-12)
    assert not model_error(double_pendulum, double_pendulum, q, v, w, a).any()


def test_premise_violations_count() -> None:
    K = np.array([1.0, 2.0, 3.0])
    assert premise_violations(np.array([0.95, -1.95, 2.0]), K, 0.1) == 2
    assert premise_violations(np.zeros(3), K, np.array([1.0, 2.0, 3.0])) == 0


def test_model_error_checks_sizes(
    double_pendulum: RigidBodyDynamics, kick: RigidBodyDynamics
) -> None:
    with pytest.raises(ShapeError, match="expected models of the same size"):
        model_error(kick, double_pendulum, np.zeros(2), np.zeros(2), np.zeros(2), np.zeros(2))
    with pytest.raises(ShapeError, match=r"expected qdd_r of shape \(8,\), got \(7,\)"):
        model_error(kick, kick, np.zeros(8), np.zeros(8), np.zeros(8), np.zeros(7))


# --- bad inputs ---------------------------------------------------------------------------------
def test_unknown_switching() -> None:
    with pytest.raises(UnknownNameError, match="unknown switching 'tanh'; switchings are: sat"):
        SlidingModeController(switching="tanh")


def test_shapes_are_checked(kick: RigidBodyDynamics) -> None:
    smc = SlidingModeController(ControllerSettings(lambda_=20.0))
    ref = Reference.hold(np.zeros(8))
    with pytest.raises(ShapeError, match=r"expected q of shape \(8,\), got \(7,\)"):
        smc.torque(0.0, kick, np.zeros(7), np.zeros(8), ref)
    with pytest.raises(ShapeError, match=r"expected v of shape \(8,\), got \(8, 1\)"):
        smc.torque(0.0, kick, np.zeros(8), np.zeros((8, 1)), ref)
    with pytest.raises(ShapeError, match=r"expected reference of shape \(8,\), got \(7,\)"):
        smc.torque(0.0, kick, np.zeros(8), np.zeros(8), Reference.hold(np.zeros(7)))
    with pytest.raises(ShapeError, match=r"expected lambda of shape \(8,\), got \(7,\)"):
        SlidingModeController(ControllerSettings(lambda_=np.full(7, 10.0))).torque(
            0.0, kick, np.zeros(8), np.zeros(8), ref
        )


def test_per_model_gains_follow_the_phase(
    kick: RigidBodyDynamics, foot_flat: RigidBodyDynamics
) -> None:
    # one controller, two phase models of different sizes, alternating
    smc = SlidingModeController(ControllerSettings(lambda_=20.0))
    for model in (kick, foot_flat, kick):
        q, v, ref = _random_call(model, model.nv)
        tau = smc.torque(0.0, model, q, v, ref)
        assert tau.shape == (model.nv,)
        assert np.isfinite(tau).all()
        assert smc.state is not None and smc.state.K.shape == (model.nv,)


def test_balanced_layer_gives_bandwidth_lambda_inside_the_layer(kick: RigidBodyDynamics) -> None:
    """Kbar_i / Phi_i = lambda m_i (m_i = 1 / (D^-1)_ii; 3 lambda m_i for the light joints):
    inside the layer the robust term is -lambda m s, whatever K is."""
    from biped9.control import SlidingModeController

    lam = 50.0
    smc = SlidingModeController(ControllerSettings(lambda_=lam))  # phi="balanced" by default
    q = np.linspace(-0.3, 0.3, 8)
    ref = Reference(q, np.zeros(8), np.zeros(8))
    tau0 = smc.torque(0.0, kick, q, np.zeros(8), ref)
    m = 1.0 / np.diag(np.linalg.inv(kick.mass_matrix(q)))
    v = np.full(8, 1e-6)  # a tiny s, well inside the layer
    tau = smc.torque(0.0, kick, q, v, ref)
    nominal_change = (
        kick.inverse_dynamics(q, v, np.zeros(8) - lam * v)
        - kick.coriolis_matrix(q, v) @ v
        - kick.inverse_dynamics(q, np.zeros(8), np.zeros(8))
    )
    robust = tau - tau0 - nominal_change
    # the light joints (the swing foot) are balanced at LIGHT_JOINT_LAYER_FACTOR x lambda
    from biped9.control.sliding_mode import LIGHT_JOINT_INERTIA, LIGHT_JOINT_LAYER_FACTOR

    factor = np.where(m < LIGHT_JOINT_INERTIA, LIGHT_JOINT_LAYER_FACTOR, 1.0)
    assert factor[-1] == LIGHT_JOINT_LAYER_FACTOR and factor[0] == 1.0
    np.testing.assert_allclose(robust, -lam * factor * m * smc.state.s, rtol=1e-3, atol=1e-12)
