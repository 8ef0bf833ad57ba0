"""The controllers' settings: validated once, hashable values."""

from __future__ import annotations

import numpy as np
import pytest

from biped9.control import ControllerSettings
from biped9.errors import ParameterError


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"lambda_": -5.0}, "lambda must be finite and > 0"),
        ({"lambda_": 0.0}, "lambda must be finite and > 0"),
        ({"lambda_": "fast"}, "lambda must be a number or a 1-D array"),
        ({"phi": 0.0}, "phi must be finite and > 0"),
        ({"phi": [[0.1]]}, r"phi must be a number or a 1-D array, got shape \(1, 1\)"),
        ({"phi": "wide"}, "phi must be a number > 0 or 'balanced', got 'wide'"),
        ({"eta": -1e-3}, "eta must be finite and >= 0"),
        ({"eta": float("inf")}, "eta must be finite and >= 0"),
        ({"eta": [0.1, float("nan")]}, "eta must be finite and >= 0"),
        ({"bounds": 0.45}, "bounds must be ParameterErrors"),
    ],
)
def test_settings_are_validated(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ParameterError, match=message):
        ControllerSettings(**kwargs)  # type: ignore[arg-type]


def test_settings_are_hashable_values() -> None:
    a = ControllerSettings(lambda_=np.array([1.0, 2.0]))
    b = ControllerSettings(lambda_=[1.0, 2.0])
    assert a == b and hash(a) == hash(b)
    assert a.lambda_ == (1.0, 2.0)


def test_settings_from_their_dict() -> None:
    import json

    from biped9.model import ParameterErrors

    settings = ControllerSettings(lambda_=(1.0, 2.0), phi=0.3, eta=0.0, bounds=ParameterErrors(2.0))
    assert ControllerSettings.from_dict(json.loads(json.dumps(settings.to_dict()))) == settings
    with pytest.raises(ParameterError, match="not controller settings"):
        ControllerSettings.from_dict({"lambda_": 1.0})
