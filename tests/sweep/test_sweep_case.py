from __future__ import annotations

import dataclasses
import json
import pickle

import numpy as np
import pytest

from biped9.errors import ParameterError, UnknownNameError
from biped9.model import LINK_NAMES, nominal_parameters
from biped9.sweep import SweepCase, SweepError


def case(**changes: object) -> SweepCase:
    fields = {"case_id": "c1", "level": 0.45, "controller": "smc", "sample": 0, "seed": 7}
    fields.update(changes)
    return SweepCase(**fields)  # type: ignore[arg-type]


def factors(params, nominal) -> np.ndarray:
    return np.array(
        [
            [getattr(params.link(n), f) / getattr(nominal.link(n), f) for f in ("mass", "length")]
            for n in LINK_NAMES
        ]
    )


def test_true_parameters_are_drawn_from_the_seed_alone() -> None:
    a, b = case().true_parameters(), case().true_parameters()
    assert a == b
    assert case(seed=8).true_parameters() != a
    # a copy that went through pickle (as to a worker) draws the same robot
    assert pickle.loads(pickle.dumps(case())).true_parameters() == a


def test_the_level_applies_only_to_the_groups_in_vary(nominal) -> None:
    only_mass = case(vary=("mass",))
    assert only_mass.errors.mass == 0.45 and only_mass.errors.length == 0.0
    f = factors(only_mass.true_parameters(), nominal)
    assert np.all(np.abs(f[:, 0] - 1) <= 0.45) and np.any(f[:, 0] != 1)
    np.testing.assert_allclose(f[:, 1], 1.0)


def test_log_uniform_stays_physical_at_200_percent(nominal) -> None:
    for seed in range(5):
        f = factors(case(level=2.0, draw="log-uniform", seed=seed).true_parameters(), nominal)
        assert np.all(f >= 1 / 3 - 1e-12) and np.all(f <= 3 + 1e-12)


def test_the_walk_config_carries_the_case() -> None:
    c = case(steps=3, controller="pd", dt_control=0.001)
    config = c.walk_config()
    assert (config.steps, config.controller, config.dt_control, config.record) == (
        3,
        "pd",
        0.001,
        False,
    )
    assert config.true_params == c.true_parameters()
    assert config.nominal_params is None  # the controller keeps Table I
    assert c.true_parameters() != nominal_parameters()


def test_to_dict_is_json() -> None:
    data = json.loads(json.dumps(case().to_dict()))
    assert data["vary"] == ["mass", "inertia", "length", "com"]
    assert data["settings"]["bounds"]["mass"] == 0.45


@pytest.mark.parametrize(
    ("changes", "error", "match"),
    [
        ({"case_id": "a/b"}, SweepError, "case id must be letters"),
        ({"case_id": ""}, SweepError, "case id"),
        ({"level": -0.1}, SweepError, r"level must be >= 0"),
        ({"level": float("nan")}, SweepError, "finite"),
        ({"controller": "lqr"}, UnknownNameError, "unknown controller 'lqr'; controllers are"),
        ({"seed": -1}, SweepError, "seed must be an integer >= 0"),
        ({"steps": 0}, ParameterError, "steps must be a positive integer"),
        ({"dt_control": 1.0}, ParameterError, "control period"),
        ({"vary": ("mass", "colour")}, UnknownNameError, "parameter groups are: mass"),
        ({"vary": ()}, SweepError, "at least one"),
        ({"draw": "normal"}, UnknownNameError, "draws are"),
        ({"level": 1.0, "draw": "uniform"}, SweepError, "use draw 'log-uniform'"),
        ({"level": 2.0, "draw": "lower"}, SweepError, "masses or lengths <= 0"),
    ],
)
def test_invalid_cases_are_refused(changes: dict, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        case(**changes)


def test_vary_is_normalized_to_the_group_order() -> None:
    assert case(vary=("com", "mass")).vary == ("mass", "com")
    assert dataclasses.replace(case(), vary=["inertia"]).vary == ("inertia",)
