"""Decentralized PD: gains fixed from the nominal inertia at the first call."""

from __future__ import annotations

import numpy as np
import pytest

from biped9.control import ControllerSettings, PDController, Reference
from biped9.errors import ParameterError, ShapeError
from biped9.model import RigidBodyDynamics


def test_gains_are_fixed_at_the_first_call(kick: RigidBodyDynamics) -> None:
    pd = PDController(ControllerSettings(lambda_=10.0))
    q0 = np.linspace(-0.5, 0.5, 8)
    ref = Reference(np.zeros(8), np.zeros(8), np.ones(8))
    pd.torque(0.0, kick, q0, np.zeros(8), ref)
    # the inertia each joint drives with the others free
    inertia = 1.0 / np.diag(np.linalg.inv(kick.mass_matrix(q0)))
    assert np.all(inertia <= np.diag(kick.mass_matrix(q0)) + 1e-12)
    kp, kd = pd.gains(kick)
    np.testing.assert_allclose(kp, 100.0 * inertia)
    np.testing.assert_allclose(kd, 20.0 * inertia)
    # elsewhere, later: the same gains, and only feedback (q_d'' plays no part)
    q, v = np.full(8, 0.3), np.full(8, -1.0)
    tau = pd.torque(1.0, kick, q, v, ref)
    np.testing.assert_allclose(tau, -kp * q - kd * v)
    pd.reset()
    pd.torque(0.0, kick, q, v, ref)
    effective = 1.0 / np.diag(np.linalg.inv(kick.mass_matrix(q)))
    np.testing.assert_allclose(pd.gains(kick)[0], 100.0 * effective)


def test_explicit_gains(foot_flat: RigidBodyDynamics) -> None:
    pd = PDController(kp=50.0, kd=np.arange(7.0))
    q, v = np.full(7, 0.1), np.full(7, 1.0)
    tau = pd.torque(0.0, foot_flat, q, v, Reference.hold(np.zeros(7)))
    np.testing.assert_allclose(tau, -50.0 * q - np.arange(7.0) * v)


def test_gains_per_model(kick: RigidBodyDynamics, foot_flat: RigidBodyDynamics) -> None:
    pd = PDController()
    assert pd.gains(kick)[0].shape == (8,)
    assert pd.gains(foot_flat)[0].shape == (7,)


def test_bad_inputs(kick: RigidBodyDynamics) -> None:
    with pytest.raises(ParameterError, match="kp must be finite and >= 0"):
        PDController(kp=-1.0)
    with pytest.raises(ShapeError, match=r"expected kd of shape \(8,\), got \(2,\)"):
        PDController(kd=[1.0, 2.0]).gains(kick)
