"""Fixtures of the viz tests: the robot and the synthetic trajectory."""

from __future__ import annotations

import pytest
from viz_helpers import Trajectory

from biped9.model import Robot
from biped9.viz import demo_trajectory


@pytest.fixture(scope="session")
def robot() -> Robot:
    return Robot()


@pytest.fixture(scope="session")
def demo(robot: Robot) -> Trajectory:
    """The synthetic 2 s motion: (t, q_world, support), left support then right."""
    return demo_trajectory(robot)
