from __future__ import annotations

import numpy as np
import pytest

from biped9.stability import StabilityError, StabilitySettings


def test_the_defaults_meet_issue_13s_residual() -> None:
    settings = StabilitySettings()
    assert settings.tol <= 1e-8
    assert len(settings.multiplier_steps) >= 2


def test_numbers_are_normalised() -> None:
    settings = StabilitySettings(tol=np.float64(1e-10), max_steps=np.int64(7))
    assert type(settings.tol) is float and type(settings.max_steps) is int
    assert StabilitySettings(multiplier_steps=[1e-4, 1e-3]).multiplier_steps == (1e-4, 1e-3)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"tol": 0.0}, "tol must be finite and > 0"),
        ({"newton_step": np.nan}, "newton_step must be finite and > 0"),
        ({"converge_tol": -1.0}, "converge_tol must be finite and > 0"),
        ({"max_iterations": 0}, "max_iterations must be an integer >= 1"),
        ({"max_steps": 2.5}, "max_steps must be an integer >= 1"),
        ({"max_steps": True}, "max_steps must be an integer >= 1"),
        ({"multiplier_steps": (1e-5,)}, "two or more distinct multiplier steps"),
        ({"multiplier_steps": (1e-5, 1e-5)}, "two or more distinct multiplier steps"),
        ({"multiplier_steps": (1e-5, -1.0)}, "multiplier step must be finite and > 0"),
    ],
)
def test_bad_settings_are_rejected(kwargs: dict, match: str) -> None:
    with pytest.raises(StabilityError, match=match):
        StabilitySettings(**kwargs)
