"""Fixtures of the gait tests: the nominal walking reference, synthesized once per session."""

from __future__ import annotations

import pytest

from biped9.gait.pattern import GaitPattern
from biped9.gait.walking_reference import WalkingReference, cached_walking_reference
from biped9.model import RobotParameters


@pytest.fixture(scope="session")
def walking(nominal: RobotParameters) -> WalkingReference:
    """The nominal references of a walk (Table I robot, default pattern, left support first)."""
    return cached_walking_reference(nominal, GaitPattern())
