"""Computed torque with the nominal model: exact linearization, no robustness."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from biped9.control import ComputedTorqueController, ControllerSettings, Reference
from biped9.errors import ShapeError
from biped9.model import RigidBodyDynamics


def test_exact_model_gives_the_linear_error_dynamics(kick: RigidBodyDynamics) -> None:
    # with D^ = D: q~'' + 2 lambda q~' + lambda^2 q~ = 0 (continuous time)
    lam = np.linspace(5.0, 40.0, 8)
    ct = ComputedTorqueController(ControllerSettings(lambda_=lam))
    rng = np.random.default_rng(1)
    q, v = rng.normal(0, 0.5, 8), rng.normal(0, 1, 8)
    ref = Reference(q + rng.normal(0, 0.1, 8), v + rng.normal(0, 0.5, 8), rng.normal(0, 3, 8))
    a = kick.forward_dynamics(q, v, ct.torque(0.0, kick, q, v, ref))
    q_err, v_err, a_err = q - ref.q, v - ref.qd, a - ref.qdd
    np.testing.assert_allclose(a_err + 2 * lam * v_err + lam**2 * q_err, 0.0, atol=1e-8)


@pytest.mark.slow
def test_wrong_model_degrades_tracking(
    double_pendulum: RigidBodyDynamics,
    pendulum_in_the_box: RigidBodyDynamics,
    closed_loop: Callable[..., Any],
    pendulum_reference: Callable[[float], Reference],
) -> None:
    ct = ComputedTorqueController(ControllerSettings(lambda_=20.0))
    exact = closed_loop(double_pendulum, double_pendulum, ct, pendulum_reference, 3.0)
    wrong = closed_loop(pendulum_in_the_box, double_pendulum, ct, pendulum_reference, 3.0)
    assert exact.max_error < 3e-3  # the 2 ms hold's error only
    assert wrong.max_error > 0.1  # rad


def test_bad_inputs(kick: RigidBodyDynamics) -> None:
    with pytest.raises(ShapeError, match=r"expected q of shape \(8,\), got \(7,\)"):
        ComputedTorqueController().torque(
            0.0, kick, np.zeros(7), np.zeros(8), Reference.hold(np.zeros(8))
        )
