"""WalkConfig: the defaults are the paper's set-up; a bad value is refused naming its field."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from biped9.errors import Biped9Error, ParameterError, UnknownNameError
from biped9.sim.config import CONTACT_MODES, KICK_TRIGGERS, WalkConfig


def test_defaults() -> None:
    config = WalkConfig()
    assert (config.steps, config.controller) == (5, "smc")
    assert config.dt_control == 0.002  # the paper's 2 ms sampling
    assert config.dt_control / config.substeps == pytest.approx(1e-3)  # plant finer than control
    assert (config.impact, config.contact, config.kick_trigger) == ("flat", "report", "reference")
    assert config.friction == 0.8
    assert config.true_params is None and config.nominal_params is None


def test_config_is_a_hashable_value() -> None:
    """A sweep keys cases by their config: equal configs are equal and hash alike."""
    assert WalkConfig(steps=3) == WalkConfig(steps=3)
    assert hash(WalkConfig(steps=3)) == hash(WalkConfig(steps=3))
    assert replace(WalkConfig(), steps=3) == WalkConfig(steps=3)
    with pytest.raises(AttributeError):
        WalkConfig().steps = 3  # type: ignore[misc]


def test_numpy_integers_are_counts() -> None:
    """Counts read from a table (numpy integers) are accepted and kept as int."""
    config = WalkConfig(steps=np.int64(3), substeps=np.int32(8))
    assert config.steps == 3 and type(config.steps) is int
    assert config.substeps == 8 and type(config.substeps) is int
    assert config == WalkConfig(steps=3, substeps=8)


@pytest.mark.parametrize(
    ("field", "value", "match"),
    [
        ("steps", 0, r"steps must be a positive integer, got 0"),
        ("steps", -2, r"steps must be a positive integer, got -2"),
        ("steps", 2.0, r"steps must be a positive integer, got 2\.0"),
        ("steps", "5", r"steps must be a positive integer, got '5'"),
        ("steps", True, r"steps must be a positive integer, got True"),
        ("substeps", 0, r"substeps must be a positive integer, got 0"),
        ("substeps", 1.5, r"substeps must be a positive integer, got 1\.5"),
        ("dt_control", 0.0, r"the control period must be in \(0, 0\.05\] s, got 0\.0"),
        ("dt_control", -0.002, r"the control period must be in \(0, 0\.05\] s, got -0\.002"),
        ("dt_control", 0.1, r"the control period must be in \(0, 0\.05\] s, got 0\.1"),
        ("dt_control", float("nan"), r"the control period must be in \(0, 0\.05\] s, got nan"),
        ("friction", 0.0, r"friction must be > 0, got 0\.0"),
        ("friction", -0.5, r"friction must be > 0, got -0\.5"),
        ("friction", float("nan"), r"friction must be > 0, got nan"),
    ],
)
def test_bad_numbers_raise(field: str, value: object, match: str) -> None:
    with pytest.raises(ParameterError, match=match):
        WalkConfig(**{field: value})


@pytest.mark.parametrize(
    ("field", "value", "match"),
    [
        (
            "controller",
            "lqr",
            r"unknown controller 'lqr'; controllers are: smc, smc-sign, computed-torque, pd",
        ),
        ("impact", "soft", r"unknown impact mode 'soft'; impact modes are: flat, paper"),
        ("contact", "lax", r"unknown contact mode 'lax'; contact modes are: report, strict"),
        (
            "kick_trigger",
            "now",
            r"unknown kick trigger 'now'; kick triggers are: reference, swing-ahead",
        ),
    ],
)
def test_unknown_names_raise_listing_the_choices(field: str, value: str, match: str) -> None:
    with pytest.raises(UnknownNameError, match=match) as caught:
        WalkConfig(**{field: value})
    assert caught.value.name == value
    assert isinstance(caught.value, Biped9Error)


def test_every_listed_choice_is_accepted() -> None:
    for contact in CONTACT_MODES:
        assert WalkConfig(contact=contact).contact == contact
    for trigger in KICK_TRIGGERS:
        assert WalkConfig(kick_trigger=trigger).kick_trigger == trigger
    for impact in ("paper", "flat"):
        assert WalkConfig(impact=impact).impact == impact
    assert WalkConfig(dt_control=0.05).dt_control == 0.05  # the bound is inclusive
