"""The parameter-error box and the uncertainty model: values, validation, refusals."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from biped9.errors import ParameterError, UnknownNameError
from biped9.model import DRAWS, PAPER_ERRORS, ParameterErrors, UncertaintyModel
from biped9.model.parameters import LINK_FIELDS


def test_paper_errors_are_the_papers_box() -> None:
    assert ParameterErrors(mass=0.45, inertia=0.45, length=0.10, com=0.20) == PAPER_ERRORS
    # positional order is the paper's em, eI, el, ed (and --errors M,I,L,C)
    assert ParameterErrors(0.45, 0.45, 0.10, 0.20) == PAPER_ERRORS
    assert PAPER_ERRORS.largest == 0.45


@pytest.mark.parametrize("value", [-0.1, math.nan, math.inf, "0.4", True, None])
def test_parameter_errors_validated(value: object) -> None:
    with pytest.raises(
        ParameterError, match="parameter errors, field 'inertia': expected a finite fraction"
    ):
        ParameterErrors(inertia=value)  # type: ignore[arg-type]


def test_integers_become_floats() -> None:
    errors = ParameterErrors(mass=2, inertia=2)
    assert isinstance(errors.mass, float) and errors == ParameterErrors(2.0, 2.0, 0.0, 0.0)


def test_field_lookup() -> None:
    assert [PAPER_ERRORS.of(f) for f in LINK_FIELDS] == [0.45, 0.45, 0.20, 0.10]
    with pytest.raises(UnknownNameError, match="unknown field 'density'"):
        PAPER_ERRORS.of("density")


@given(level=st.floats(min_value=0.0, max_value=10.0))
def test_scaled_multiplies_every_group(level: float) -> None:
    scaled = PAPER_ERRORS.scaled(level)
    for field in LINK_FIELDS:
        assert scaled.of(field) == level * PAPER_ERRORS.of(field)


def test_scaled_refuses_a_negative_level() -> None:
    with pytest.raises(ParameterError, match="level: expected a finite fraction >= 0"):
        PAPER_ERRORS.scaled(-1.0)


def test_the_default_model_is_a_symmetric_uniform_draw() -> None:
    model = UncertaintyModel(PAPER_ERRORS)
    assert (model.draw, model.symmetric, model.mismatch) == ("uniform", True, 0.0)
    assert model.to_dict() == {
        "errors": {"mass": 0.45, "inertia": 0.45, "length": 0.10, "com": 0.20},
        "draw": "uniform",
        "symmetric": True,
        "mismatch": 0.0,
    }


@pytest.mark.parametrize("draw", ["lower", "uniform"])
@pytest.mark.parametrize("field", LINK_FIELDS)
def test_lower_and_uniform_refused_from_100_percent(draw: str, field: str) -> None:
    with pytest.raises(ParameterError, match=rf"field '{field}': draw '{draw}' at e = 1 makes"):
        UncertaintyModel(ParameterErrors(**{field: 1.0}), draw)
    with pytest.raises(ParameterError, match="use draw 'log-uniform' or 'upper'"):
        UncertaintyModel(ParameterErrors(**{field: 2.0}), draw)
    UncertaintyModel(ParameterErrors(**{field: 2.0}), "upper")  # fine
    UncertaintyModel(ParameterErrors(**{field: 2.0}), "log-uniform")  # fine


@pytest.mark.parametrize(
    ("changes", "error", "match"),
    [
        ({"draw": "gauss"}, UnknownNameError, "unknown draw 'gauss'; draws are: uniform"),
        ({"errors": 0.45}, ParameterError, "errors must be ParameterErrors, got 0.45"),
        ({"symmetric": 1}, ParameterError, "symmetric must be True or False, got 1"),
        ({"mismatch": -0.01}, ParameterError, "mismatch: expected a finite fraction >= 0"),
        ({"mismatch": math.nan}, ParameterError, "mismatch: expected a finite fraction >= 0"),
        ({"mismatch": 2.0}, ParameterError, "mismatch: expected a fraction < 2"),
        (
            {"mismatch": 0.05, "symmetric": False},
            ParameterError,
            "mismatch: needs a symmetric draw",
        ),
    ],
)
def test_model_refusals(changes: dict, error: type[Exception], match: str) -> None:
    fields = {"errors": PAPER_ERRORS, **changes}
    with pytest.raises(error, match=match):
        UncertaintyModel(**fields)


def test_which_models_depend_on_the_seed() -> None:
    assert UncertaintyModel(PAPER_ERRORS).depends_on_seed
    assert UncertaintyModel(PAPER_ERRORS, "log-uniform").depends_on_seed
    assert not UncertaintyModel(ParameterErrors()).depends_on_seed  # the nominal robot
    assert not UncertaintyModel(PAPER_ERRORS, "upper").depends_on_seed
    assert UncertaintyModel(PAPER_ERRORS, "upper", mismatch=0.02).depends_on_seed
    assert DRAWS == ("uniform", "log-uniform", "upper", "lower")
