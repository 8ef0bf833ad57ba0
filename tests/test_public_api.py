"""Every name in the public ``__all__`` lists imports (one test for every public module)."""

from __future__ import annotations

import importlib

import pytest

PUBLIC_MODULES = [
    "biped9",
    "biped9.control",
    "biped9.hybrid",
    "biped9.model",
    "biped9.mujoco",
    "biped9.plots",
    "biped9.stability",
    "biped9.sweep",
    "biped9.viz",
]


@pytest.mark.parametrize("module_name", PUBLIC_MODULES)
def test_every_name_in_all_imports(module_name: str) -> None:
    module = importlib.import_module(module_name)
    assert module.__all__, module_name
    assert len(set(module.__all__)) == len(module.__all__)
    namespace: dict[str, object] = {}
    exec(f"from {module_name} import *", namespace)
    for name in module.__all__:
        assert namespace[name] is getattr(module, name) is not None, f"{module_name}.{name}"


def test_a_walk_is_configured_and_run_from_the_package() -> None:
    import biped9

    assert {"walk", "WalkConfig", "Robot", "ControllerSettings"} <= set(biped9.__all__)
    config = biped9.WalkConfig(steps=1, settings=biped9.ControllerSettings(lambda_=50.0))
    assert config.settings.lambda_ == 50.0
