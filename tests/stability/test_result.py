from __future__ import annotations

import json

import numpy as np

from biped9.stability import StabilityResult


def make_result(**changes: object) -> StabilityResult:
    fields: dict = {
        "fixed_point_found": True,
        "fixed_point": np.array([1.0, 2.0]),
        "fixed_point_residual": 1e-12,
        "newton_iterations": 3,
        "multipliers": np.array([0.5 + 0.25j, 0.5 - 0.25j]),
        "multiplier_steps": (1e-5, 1e-4),
        "multiplier_agreement": 2e-10,
        "max_abs_multiplier": float(np.hypot(0.5, 0.25)),
        "stable": True,
        "steps_to_converge": 7,
        "map_evaluations": 30,
        "reason": "",
    }
    fields.update(changes)
    return StabilityResult(**fields)


def test_to_dict_is_plain_json() -> None:
    data = make_result().to_dict()
    assert json.loads(json.dumps(data, allow_nan=False)) == data
    assert data["multipliers"] == [[0.5, 0.25], [0.5, -0.25]]
    assert data["fixed_point"] == [1.0, 2.0] and data["multiplier_steps"] == [1e-5, 1e-4]
    assert data["steps_to_converge"] == 7 and data["stable"] is True


def test_what_was_not_computed_is_none_in_json() -> None:
    result = make_result(
        fixed_point_found=False,
        fixed_point_residual=float("inf"),
        multipliers=np.zeros(0, dtype=complex),
        multiplier_agreement=float("nan"),
        max_abs_multiplier=float("nan"),
        stable=False,
        steps_to_converge=None,
        reason="the map failed at the start: fell",
    )
    data = json.loads(json.dumps(result.to_dict(), allow_nan=False))
    assert data["fixed_point_residual"] is None
    assert data["multiplier_agreement"] is None and data["max_abs_multiplier"] is None
    assert data["multipliers"] == [] and data["steps_to_converge"] is None
    assert data["reason"] == "the map failed at the start: fell"
