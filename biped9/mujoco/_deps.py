"""Import MuJoCo on first use, or say what to install (``import biped9`` works without it)."""

from __future__ import annotations

import importlib
from types import ModuleType

from biped9.errors import MissingDependencyError


def import_mujoco() -> ModuleType:
    """The ``mujoco`` module.

    Raises:
        MissingDependencyError: "mujoco is not installed: pip install biped9[mujoco]".
    """
    try:
        return importlib.import_module("mujoco")
    except ImportError as err:
        raise MissingDependencyError("mujoco is not installed: pip install biped9[mujoco]") from err
