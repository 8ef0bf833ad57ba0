"""The controller contract, its settings and the registry."""

from __future__ import annotations

import numpy as np
import pytest

from biped9.control import (
    CONTROLLER_NAMES,
    ComputedTorqueController,
    Controller,
    ControllerSettings,
    PDController,
    PerModel,
    Reference,
    SlidingModeController,
    check_gain,
    make_controller,
)
from biped9.errors import ParameterError, UnknownNameError
from biped9.model import PAPER_ERRORS, ParameterErrors, RigidBodyDynamics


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


def test_unknown_setting_lists_the_settings() -> None:
    with pytest.raises(
        UnknownNameError,
        match="unknown controller setting 'lam'; controller settings are: lambda_, phi, eta, b",
    ):
        make_controller("smc", lam=3.0)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"lambda_": -5.0}, "lambda_ must be finite and > 0"),
        ({"phi": 0.0}, "phi must be finite and > 0"),
        ({"eta": -1e-3}, "eta must be finite and >= 0"),
        ({"eta": float("inf")}, "eta must be finite and >= 0"),
        ({"bounds": 0.45}, "bounds must be ParameterErrors"),
    ],
)
def test_settings_are_validated(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ParameterError, match=message):
        ControllerSettings(**kwargs)  # type: ignore[arg-type]


def test_the_assumed_bounds_default_to_the_papers_box() -> None:
    assert ControllerSettings().bounds is PAPER_ERRORS
    assert make_controller("smc").bounds is PAPER_ERRORS  # type: ignore[attr-defined]


def test_settings_are_hashable_values() -> None:
    a = ControllerSettings(lambda_=np.array([1.0, 2.0]))
    b = ControllerSettings(lambda_=[1.0, 2.0])
    assert a == b and hash(a) == hash(b)
    assert a.lambda_ == (1.0, 2.0)


def test_check_gain() -> None:
    assert check_gain("eta", 0, strictly_positive=False) == 0.0
    assert check_gain("lambda_", [1, 2]) == (1.0, 2.0)
    with pytest.raises(
        ParameterError, match=r"lambda_ must be a number or a 1-D array, got shape \(0,\)"
    ):
        check_gain("lambda_", [])


def test_per_model_cache_is_keyed_by_the_model(
    kick: RigidBodyDynamics, foot_flat: RigidBodyDynamics
) -> None:
    built: list[int] = []
    cache: PerModel[int] = PerModel()

    def build(model: RigidBodyDynamics) -> int:
        built.append(model.nv)
        return model.nv

    assert cache.get(kick, build) == 8
    assert cache.get(foot_flat, build) == 7
    assert cache.get(kick, build) == 8
    assert cache.get(RigidBodyDynamics(kick.model), build) == 8  # same pin.Model: same entry
    assert built == [8, 7]
    cache.clear()
    cache.get(kick, build)
    assert built == [8, 7, 8]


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
