"""The registry: controllers by name, built from settings."""

from __future__ import annotations

import numpy as np
import pytest

from biped9.control import (
    CONTROLLER_NAMES,
    ComputedTorqueController,
    Controller,
    ControllerSettings,
    PDController,
    Reference,
    SlidingModeController,
    make_controller,
)
from biped9.errors import UnknownNameError
from biped9.model import ParameterErrors, RigidBodyDynamics


def test_registry_names() -> None:
    assert CONTROLLER_NAMES == ("smc", "smc-sign", "computed-torque", "pd")
    smc = make_controller("smc")
    assert isinstance(smc, SlidingModeController) and smc.switching == "sat"
    sign = make_controller("smc-sign")
    assert isinstance(sign, SlidingModeController) and sign.switching == "sign"
    assert isinstance(make_controller("computed-torque"), ComputedTorqueController)
    assert isinstance(make_controller("pd"), PDController)


def test_unknown_controller_lists_the_names() -> None:
    with pytest.raises(
        UnknownNameError,
        match="unknown controller 'lqr'; controllers are: smc, smc-sign, computed-torque, pd",
    ):
        make_controller("lqr")


def test_settings_reach_the_controller() -> None:
    bounds = ParameterErrors(mass=2.0)
    settings = ControllerSettings(lambda_=50.0, phi=0.02, eta=(0.1, 0.2), bounds=bounds)
    smc = make_controller("smc", settings, lambda_=60.0)
    assert isinstance(smc, SlidingModeController)
    assert (smc.lambda_, smc.phi, smc.eta, smc.bounds) == (60.0, 0.02, (0.1, 0.2), bounds)
    ct = make_controller("computed-torque", settings)
    assert isinstance(ct, ComputedTorqueController) and ct.lambda_ == 50.0


@pytest.mark.parametrize("name", CONTROLLER_NAMES)
def test_every_controller_has_the_settings_default_bandwidth(name: str) -> None:
    """One default: a controller built by name or by its class has the settings' lambda."""
    default = ControllerSettings().lambda_
    controller = make_controller(name)
    assert controller.lambda_ == default  # type: ignore[attr-defined]
    assert type(controller)().lambda_ == default  # type: ignore[attr-defined, call-arg]


def test_unknown_setting_lists_the_settings() -> None:
    with pytest.raises(
        UnknownNameError,
        match="unknown controller setting 'lam'; controller settings are: lambda_, phi, eta, b",
    ):
        make_controller("smc", lam=3.0)


@pytest.mark.parametrize("name", CONTROLLER_NAMES)
@pytest.mark.parametrize("phase", ["kick", "foot_flat"])
def test_controllers_run_on_the_biped(
    request: pytest.FixtureRequest, name: str, phase: str
) -> None:
    model: RigidBodyDynamics = request.getfixturevalue(phase)
    n = model.nv
    controller: Controller = make_controller(name)
    rng = np.random.default_rng(0)
    # a random state and reference, with a walking step's rates
    q = rng.normal(0, 0.3, n)
    v = rng.normal(0, 1.0, n)
    ref = Reference(q + rng.normal(0, 0.02, n), v + rng.normal(0, 0.1, n), rng.normal(0, 5, n))
    for k in range(3):
        tau = controller.torque(0.002 * k, model, q, v, ref)
        assert tau.shape == (n,)
        assert np.isfinite(tau).all()
