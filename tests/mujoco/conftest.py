"""The nominal robot in MuJoCo, loaded once per session."""

from __future__ import annotations

import pytest

from biped9.mujoco import MujocoBiped


@pytest.fixture(scope="session")
def biped() -> MujocoBiped:
    """The paper's Table I robot's MJCF in MuJoCo, with the default settings."""
    return MujocoBiped()
