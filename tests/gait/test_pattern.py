"""The walking pattern's numbers: the paper's defaults, and every refusal naming its field."""

from __future__ import annotations

from dataclasses import fields, replace

import pytest

from biped9.errors import ParameterError
from biped9.gait.pattern import STEP_FRACTIONS, GaitPattern


def test_the_paper_s_numbers() -> None:
    pattern = GaitPattern()
    assert (pattern.first_step_duration, pattern.step_duration) == (1.3, 2.0)
    assert pattern.swing_hip_touchdown == pattern.swing_knee_touchdown == 0.471  # 27 deg
    assert pattern.swing_mid_knee > 0.471  # more than 27 deg at mid-swing, for clearance
    assert hash(pattern) == hash(GaitPattern())  # a value: the references are cached by it


@pytest.mark.parametrize(
    "name",
    ["first_step_duration", "step_duration", "swing_mid_knee", "ankle_return_time", "capture_gain"],
)
@pytest.mark.parametrize("value", [0.0, -1.0, float("nan")])
def test_durations_and_the_mid_swing_knee_must_be_positive(name: str, value: float) -> None:
    with pytest.raises(ParameterError, match=rf"gait pattern, field '{name}': must be > 0, got"):
        GaitPattern(**{name: value})


@pytest.mark.parametrize("name", STEP_FRACTIONS)
@pytest.mark.parametrize("value", [0.0, 1.0, 1.5, -0.1, float("nan")])
def test_times_in_a_step_are_fractions_of_it(name: str, value: float) -> None:
    with pytest.raises(
        ParameterError, match=rf"field '{name}': must be a fraction of the step in \(0, 1\)"
    ):
        GaitPattern(**{name: value})


@pytest.mark.parametrize(
    ("name", "value"),
    [("kick_cop", -0.1), ("kick_cop", 1.0), ("cop_margin", 0.5), ("cop_margin", -0.01)],
)
def test_where_the_cop_may_go(name: str, value: float) -> None:
    with pytest.raises(ParameterError, match=rf"field '{name}': must be in \[0, "):
        GaitPattern(**{name: value})


def test_the_swing_times_are_in_order() -> None:
    with pytest.raises(ParameterError, match="swing_lift_time < swing_mid_time < swing_hold_time"):
        GaitPattern(swing_lift_time=0.5, swing_mid_time=0.4)
    with pytest.raises(ParameterError, match="swing_lift_time < swing_mid_time"):
        GaitPattern(swing_mid_time=0.8, swing_hold_time=0.7)
    replace(GaitPattern(), swing_lift_time=0.1, swing_mid_time=0.5, swing_hold_time=0.9)


def test_every_fraction_is_checked() -> None:
    """STEP_FRACTIONS is every fraction of a step named ``*_time`` (a new one is checked too);
    ankle_return_time is in seconds."""
    times = {f.name for f in fields(GaitPattern) if f.name.endswith("_time")}
    times.discard("ankle_return_time")
    assert times == set(STEP_FRACTIONS)
