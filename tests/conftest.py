"""Shared fixtures: the nominal robot (built once per session) and its parameters."""

from __future__ import annotations

import matplotlib
import pytest

from biped9.model import Robot, RobotParameters, nominal_parameters

matplotlib.use("Agg")  # tests never open a window

#: (support, phase) of every phase model.
PHASE_MODELS = [(s, p) for s in ("left", "right") for p in ("foot_flat", "kick", "air")]


@pytest.fixture(scope="session")
def robot() -> Robot:
    """The paper's Table I robot; its models are built on first use and shared."""
    return Robot()


@pytest.fixture(scope="session")
def nominal() -> RobotParameters:
    """The paper's Table I parameters."""
    return nominal_parameters()
