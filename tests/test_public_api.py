"""Every name in the public ``__all__`` lists imports."""

from __future__ import annotations

import importlib

import pytest

PUBLIC_MODULES = ["biped9", "biped9.model", "biped9.mujoco", "biped9.plots"]


@pytest.mark.parametrize("module_name", PUBLIC_MODULES)
def test_every_name_in_all_imports(module_name: str) -> None:
    module = importlib.import_module(module_name)
    assert module.__all__, module_name
    assert len(set(module.__all__)) == len(module.__all__)
    for name in module.__all__:
        assert getattr(module, name) is not None, f"{module_name}.{name}"
    namespace: dict[str, object] = {}
    exec(f"from {module_name} import *", namespace)
    assert set(module.__all__) <= set(namespace)
