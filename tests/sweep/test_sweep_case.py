from __future__ import annotations

import json
import pickle

import numpy as np
import pytest

from biped9.errors import ParameterError, UnknownNameError
from biped9.model import (
    LINK_NAMES,
    PAPER_ERRORS,
    ParameterErrors,
    UncertaintyModel,
    draw_factors,
    nominal_parameters,
)
from biped9.model.parameters import LEG_SEGMENTS
from biped9.sweep import EVERY_GROUP, CaseOptions, SweepCase, SweepError, SweepSpec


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


def test_the_level_scales_the_box(nominal) -> None:
    assert case().uncertainty == UncertaintyModel(ParameterErrors(0.45, 0.45, 0.45, 0.45))
    only_mass = case(box=ParameterErrors(mass=1.0))
    assert only_mass.uncertainty.errors == ParameterErrors(mass=0.45)
    f = factors(only_mass.true_parameters(), nominal)
    assert np.all(np.abs(f[:, 0] - 1) <= 0.45) and np.any(f[:, 0] != 1)
    np.testing.assert_allclose(f[:, 1], 1.0)
    # with the paper's box, level 1 is the paper's 45/45/10/20 %
    assert case(level=1.0, box=PAPER_ERRORS).uncertainty.errors == PAPER_ERRORS
    assert case(level=2.0, box=PAPER_ERRORS).uncertainty.errors == PAPER_ERRORS.scaled(2.0)


def test_robots_are_symmetric_unless_asked_otherwise() -> None:
    symmetric, independent = case().true_parameters(), case(symmetric=False).true_parameters()
    for segment in LEG_SEGMENTS:
        assert symmetric.link(f"left_{segment}") == symmetric.link(f"right_{segment}")
        assert independent.link(f"left_{segment}") != independent.link(f"right_{segment}")


def test_the_mismatch_is_the_same_at_every_level() -> None:
    for level in (0.0, 0.45):
        c = case(level=level, mismatch=0.05)
        assert c.uncertainty.mismatch == 0.05
        assert c.factors() == draw_factors(c.uncertainty, c.seed)
    assert case(level=0.0, mismatch=0.05).true_parameters() != nominal_parameters()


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
    assert data["box"] == {"mass": 1.0, "inertia": 1.0, "length": 1.0, "com": 1.0}
    assert (data["symmetric"], data["mismatch"]) == (True, 0.0)
    assert data["settings"]["bounds"]["mass"] == 0.45
    assert ParameterErrors(1.0, 1.0, 1.0, 1.0) == EVERY_GROUP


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
        ({"box": 0.45}, SweepError, "box must be ParameterErrors, got 0.45"),
        ({"draw": "normal"}, UnknownNameError, "draws are"),
        ({"level": 1.0, "draw": "uniform"}, SweepError, "level 1: .* use draw 'log-uniform'"),
        ({"level": 2.0, "draw": "lower"}, SweepError, "level 2: .*draw 'lower' at e = 2 makes"),
        ({"mismatch": -0.1}, SweepError, "mismatch: expected a finite fraction >= 0"),
        ({"mismatch": 0.1, "symmetric": False}, SweepError, "mismatch: needs a symmetric"),
    ],
)
def test_invalid_cases_are_refused(changes: dict, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        case(**changes)


def test_the_options_are_one_type_that_a_spec_hands_its_cases() -> None:
    spec = SweepSpec(levels=(0.45,), controllers=("pd",), samples=1, steps=2, mismatch=0.01)
    (only,) = spec.cases()
    assert isinstance(only, CaseOptions) and isinstance(spec, CaseOptions)
    assert spec.options() == {**only.options(), "draw": "auto"}
    assert only.draw == "uniform"  # the spec's "auto" resolved at 0.45
    assert list(only.options()) == [
        "steps", "settings", "draw", "box", "symmetric", "mismatch", "dt_control", "stability",
        "basin_directions", "plant",
    ]  # fmt: skip
    # a case's own fields come first in its data, then the options
    assert list(only.to_dict())[:6] == ["case_id", "level", "controller", "sample", "seed", "steps"]
    assert list(spec.to_dict())[:5] == ["levels", "controllers", "samples", "seed", "steps"]
    with pytest.raises(TypeError, match="positional"):
        SweepCase("c1", 0.45, "smc", 0, 7, 5)  # type: ignore[misc]
