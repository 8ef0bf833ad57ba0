"""Import the optional dependencies of `biped9.viz`, or say what to install."""

from __future__ import annotations

import importlib
from types import ModuleType

from biped9.errors import MissingDependencyError


def require(module: str, extra: str) -> ModuleType:
    """Import ``module``, or raise `MissingDependencyError` naming the extra that provides it.

    Args:
        module: the module to import ("meshcat", "playwright.sync_api").
        extra: the biped9 extra that installs it ("viz", "dev").

    Raises:
        MissingDependencyError: "meshcat is not installed: pip install biped9[viz]".
    """
    try:
        return importlib.import_module(module)
    except ImportError as err:
        package = module.split(".")[0]
        raise MissingDependencyError(
            f"{package} is not installed: pip install biped9[{extra}]"
        ) from err
