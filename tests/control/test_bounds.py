"""The model-error bounds of eq. (18) are bounds: checked against Pinocchio on perturbed models."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.control import ModelErrorBound, UnsupportedModelError
from biped9.errors import ShapeError
from biped9.model import PAPER_ERRORS, ParameterErrors, RigidBodyDynamics, Robot

CHAINS = ["kick", "foot_flat", "double_pendulum"]
#: Rounding slack of a bound check, relative to the size of the terms compared.
RTOL = 1e-9

unit = st.floats(-1.0, 1.0, allow_nan=False)
box = st.builds(
    ParameterErrors,
    mass=st.floats(0.0, 0.6),
    inertia=st.floats(0.0, 0.6),
    length=st.floats(0.0, 0.2),
    com=st.floats(0.0, 0.3),
)


@pytest.fixture(scope="module", params=CHAINS)
def chain(
    chains: dict[str, RigidBodyDynamics], request: pytest.FixtureRequest
) -> RigidBodyDynamics:
    """Each chain of `CHAINS` in turn: the nominal model whose bounds are checked."""
    return chains[request.param]


def _assert_bounded(error: np.ndarray, bound: np.ndarray, scale: float) -> None:
    excess = np.abs(error) - bound
    assert excess.max() <= RTOL * scale, f"bound exceeded by {excess.max():.3e}"


def _check(
    nominal: RigidBodyDynamics,
    true: RigidBodyDynamics,
    bound: ModelErrorBound,
    q: np.ndarray,
    v: np.ndarray,
    w: np.ndarray,
) -> None:
    D_hat, D = nominal.mass_matrix(q), true.mass_matrix(q)
    _assert_bounded(D_hat - D, bound.mass_matrix(q), np.abs(D).max())
    G_hat, G = nominal.gravity(q), true.gravity(q)
    _assert_bounded(G_hat - G, bound.gravity(q), np.abs(G).max() + 1.0)
    C_err_w = (nominal.coriolis_matrix(q, v) - true.coriolis_matrix(q, v)) @ w
    dC = bound.coriolis_matrix(q, v)
    _assert_bounded(C_err_w, dC @ np.abs(w), np.abs(D).max() * np.abs(v).max() * np.abs(w).max())


@settings(max_examples=60, deadline=None)
@given(data=st.data(), bounds=box)
def test_bounds_hold_for_every_model_in_the_box(
    chain: RigidBodyDynamics,
    perturb: Callable[..., RigidBodyDynamics],
    data: st.DataObject,
    bounds: ParameterErrors,
) -> None:
    n = chain.nv
    vector = st.lists(unit, min_size=n, max_size=n).map(np.array)
    true = perturb(
        chain.model,
        mass=1 + bounds.mass * data.draw(vector),
        inertia=1 + bounds.inertia * data.draw(vector),
        length=1 + bounds.length * data.draw(vector),
        com=1 + bounds.com * data.draw(vector),
    )
    q = np.pi * data.draw(vector)
    v = 5.0 * data.draw(vector)
    w = 5.0 * data.draw(vector)
    _check(chain, true, ModelErrorBound(chain.model, bounds), q, v, w)


def test_bounds_hold_at_the_corners_of_the_box(
    chain: RigidBodyDynamics, perturb: Callable[..., RigidBodyDynamics]
) -> None:
    # the errors are multilinear in the relative errors: their extremes are at the corners
    n = chain.nv
    b = PAPER_ERRORS
    bound = ModelErrorBound(chain.model, b)
    rng = np.random.default_rng(7)
    for _ in range(20):
        signs = rng.choice([-1.0, 1.0], size=(4, n))
        true = perturb(
            chain.model,
            mass=1 + b.mass * signs[0],
            inertia=1 + b.inertia * signs[1],
            length=1 + b.length * signs[2],
            com=1 + b.com * signs[3],
        )
        q, v, w = rng.uniform(-np.pi, np.pi, n), rng.normal(0, 3, n), rng.normal(0, 3, n)
        _check(chain, true, bound, q, v, w)


def test_derivative_bound_holds(
    chain: RigidBodyDynamics, perturb: Callable[..., RigidBodyDynamics]
) -> None:
    # |d D~_ij / d q_l| <= dD'_ij for every l, by central differences
    n = chain.nv
    true = perturb(chain.model, mass=1.45, inertia=0.55, length=0.9, com=1.2)
    bound = ModelErrorBound(chain.model)
    rng = np.random.default_rng(3)
    h = 1e-6
    for _ in range(5):
        q = rng.uniform(-np.pi, np.pi, n)
        dDp = bound.mass_matrix_derivative(q)
        for l in range(n):
            e = np.zeros(n)
            e[l] = h
            D_err_plus = chain.mass_matrix(q + e) - true.mass_matrix(q + e)
            D_err_minus = chain.mass_matrix(q - e) - true.mass_matrix(q - e)
            derivative = (D_err_plus - D_err_minus) / (2 * h)
            _assert_bounded(derivative, dDp, 1e3 * np.abs(chain.mass_matrix(q)).max())


def test_last_joint_matches_the_papers_formula(double_pendulum: RigidBodyDynamics) -> None:
    # the paper: |D~| <= eI I + m d^2 [(1 + em)(1 + ed)^2 - 1] for a joint carrying one body
    b = PAPER_ERRORS
    body = double_pendulum.model.inertias[2]
    I_axis = body.inertia[0, 0]  # the joints turn about x
    d2 = body.lever[1] ** 2 + body.lever[2] ** 2  # the lever in the plane of motion
    expected = b.inertia * I_axis + body.mass * d2 * ((1 + b.mass) * (1 + b.com) ** 2 - 1)
    bound = ModelErrorBound(double_pendulum.model, b)
    for q in ([0.0, 0.0], [0.3, -1.2]):
        assert bound.mass_matrix(np.array(q))[1, 1] == pytest.approx(expected, rel=1e-12)


def test_bound_of_the_last_joint_is_reached(
    chain: RigidBodyDynamics, perturb: Callable[..., RigidBodyDynamics]
) -> None:
    # every parameter at the top of the box: the last diagonal entry's error equals its bound
    b = PAPER_ERRORS
    true = perturb(
        chain.model, mass=1 + b.mass, inertia=1 + b.inertia, length=1 + b.length, com=1 + b.com
    )
    q = np.linspace(-1.0, 1.0, chain.nv)
    error = true.mass_matrix(q)[-1, -1] - chain.mass_matrix(q)[-1, -1]
    assert error == pytest.approx(ModelErrorBound(chain.model, b).mass_matrix(q)[-1, -1])


def test_no_uncertainty_no_bound(kick: RigidBodyDynamics) -> None:
    bound = ModelErrorBound(kick.model, ParameterErrors())
    q, v = np.full(8, 0.3), np.full(8, -2.0)
    assert not bound.mass_matrix(q).any()
    assert not bound.coriolis_matrix(q, v).any()
    assert not bound.gravity(q).any()
    assert not bound.torque_error(q, v, v, v).any()


def test_torque_error_combines_the_entry_bounds(kick: RigidBodyDynamics) -> None:
    bound = ModelErrorBound(kick.model)
    rng = np.random.default_rng(0)
    q, v, qd_r, qdd_r = (rng.normal(size=8) for _ in range(4))
    expected = (
        bound.mass_matrix(q) @ np.abs(qdd_r)
        + bound.coriolis_matrix(q, v) @ np.abs(qd_r)
        + bound.gravity(q)
    )
    np.testing.assert_allclose(bound.torque_error(q, v, qd_r, qdd_r), expected, rtol=1e-12)
    dC = bound.coriolis_matrix(q, v)
    np.testing.assert_allclose(dC, dC.T)


def test_bounds_are_symmetric_and_nonnegative(kick: RigidBodyDynamics) -> None:
    bound = ModelErrorBound(kick.model)
    q = np.linspace(-2, 2, 8)
    dD = bound.mass_matrix(q)
    np.testing.assert_allclose(dD, dD.T)
    assert (dD >= 0).all() and (bound.gravity(q) >= 0).all()


def test_the_default_bounds_are_the_papers_box(kick: RigidBodyDynamics) -> None:
    assert ModelErrorBound(kick.model).bounds is PAPER_ERRORS


def test_the_gain_of_the_papers_box_is_unchanged(kick: RigidBodyDynamics) -> None:
    """K - eta of eq. (18) for the paper's box, pinned to the values the controller's former
    bounds type, `UncertaintyBounds()`, gave (commit 6fcdff8) at a state of the left kick."""
    rng = np.random.default_rng(3)
    q, v = rng.uniform(-0.5, 0.5, 8), rng.uniform(-1, 1, 8)
    qd_r, qdd_r = rng.uniform(-1, 1, 8), rng.uniform(-5, 5, 8)
    pinned = [
        905.8824384571625,
        860.164517227619,
        494.77082465526087,
        242.84333649623073,
        104.52678248555772,
        47.52575658502294,
        14.905309404771788,
        13.86941619555495,
    ]
    bound = ModelErrorBound(kick.model, PAPER_ERRORS)
    np.testing.assert_allclose(bound.torque_error(q, v, qd_r, qdd_r), pinned, rtol=1e-12)


def test_shapes_are_checked(kick: RigidBodyDynamics) -> None:
    bound = ModelErrorBound(kick.model)
    with pytest.raises(ShapeError, match=r"expected q of shape \(8,\), got \(7,\)"):
        bound.mass_matrix(np.zeros(7))
    with pytest.raises(ShapeError, match=r"expected qd_r of shape \(8,\), got \(3,\)"):
        bound.torque_error(np.zeros(8), np.zeros(8), np.zeros(3), np.zeros(8))


def _model(*joints: tuple[pin.JointModel, int, np.ndarray]) -> pin.Model:
    model = pin.Model()
    for k, (joint, parent, offset) in enumerate(joints):
        jid = model.addJoint(parent, joint, pin.SE3(np.eye(3), offset), f"j{k}")
        model.appendBodyToJoint(jid, pin.Inertia.FromSphere(1.0, 0.1), pin.SE3.Identity())
    return model


def test_air_model_is_refused(robot: Robot) -> None:
    # the floating root of the flight phase: not a fixed-base chain
    with pytest.raises(UnsupportedModelError, match=r"root_x.* is not revolute"):
        ModelErrorBound(robot.model("left", "air").model)


def test_unsupported_models_are_refused() -> None:
    z = np.array([0.0, 0.0, 0.3])
    branching = _model(
        (pin.JointModelRY(), 0, z), (pin.JointModelRY(), 1, z), (pin.JointModelRY(), 1, z)
    )
    with pytest.raises(UnsupportedModelError, match="not a serial chain"):
        ModelErrorBound(branching)
    skew = _model((pin.JointModelRY(), 0, z), (pin.JointModelRX(), 1, z))
    with pytest.raises(UnsupportedModelError, match="joint axes are not parallel"):
        ModelErrorBound(skew)
    prismatic = _model((pin.JointModelRY(), 0, z), (pin.JointModelPZ(), 1, z))
    with pytest.raises(UnsupportedModelError, match=r"'j1' \(JointModelPZ\) is not revolute"):
        ModelErrorBound(prismatic)


def test_antiparallel_axes_are_accepted(perturb: Callable[..., RigidBodyDynamics]) -> None:
    z = np.array([0.0, 0.0, 0.3])
    model = _model(
        (pin.JointModelRY(), 0, z),
        (pin.JointModelRevoluteUnaligned(np.array([0.0, -1.0, 0.0])), 1, z),
        (pin.JointModelRY(), 2, z),
    )
    for k in range(1, 4):  # move the c.o.g.s off the joint axes
        model.inertias[k] = pin.Inertia(1.0 + k, np.array([0.05, 0.0, 0.2]), np.eye(3) * 0.01 * k)
    nominal = RigidBodyDynamics(model)
    true = perturb(model, mass=1.45, inertia=1.45, length=1.1, com=0.8)
    _check(
        nominal, true, ModelErrorBound(model), np.array([0.3, 1.0, -0.4]), np.ones(3), np.ones(3)
    )
