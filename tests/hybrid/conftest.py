"""Fixtures of the hybrid system's tests: the references' touchdowns, robots drawn in the box."""

from __future__ import annotations

import numpy as np
import pytest

from biped9.gait.pattern import GaitPattern
from biped9.gait.walking_reference import cached_walking_reference
from biped9.model import RobotParameters, air_state


@pytest.fixture(scope="session")
def touchdowns(nominal: RobotParameters) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(old support, q_air, v_air) at the touchdown of the first three reference steps."""
    walking = cached_walking_reference(nominal, GaitPattern(), "left", "flat")
    out = []
    for index in range(3):
        step = walking.step(index)
        j, jd, _ = step.evaluate(step.t_start + step.duration)
        out.append((step.support, *air_state(np.zeros(3), j, np.zeros(3), jd)))
    return out
