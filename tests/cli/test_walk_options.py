"""The walk's uncertainty options: parsing, one-line refusals (exit 2), and the run's record."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from biped9.cli.main import build_parser, main
from biped9.cli.walk_options import errors_text, parse_errors, true_robot, uncertainty_model
from biped9.errors import ParameterError
from biped9.model import (
    PAPER_ERRORS,
    ParameterErrors,
    UncertaintyModel,
    draw_factors,
    load_parameters,
    nominal_parameters,
    scale_parameters,
)
from biped9.model.parameters import LEG_SEGMENTS

fractions = st.floats(min_value=0.0, max_value=10.0, allow_nan=False)


def walk_args(*args: str) -> object:
    return build_parser().parse_args(["walk", *args])


@given(values=st.tuples(fractions, fractions, fractions, fractions))
def test_errors_read_back_exactly(values: tuple[float, float, float, float]) -> None:
    errors = ParameterErrors(*values)
    assert parse_errors("--errors", ",".join(repr(v) for v in values)) == errors
    assert parse_errors("--errors", errors_text(PAPER_ERRORS)) == PAPER_ERRORS


def test_errors_in_the_papers_order_or_by_name() -> None:
    assert parse_errors("--errors", "0.45,0.45,0.10,0.20") == PAPER_ERRORS
    assert parse_errors("--errors", " 0.45, 0.45 ,0.1,0.2 ") == PAPER_ERRORS
    assert parse_errors("--errors", "paper") is PAPER_ERRORS
    assert parse_errors("--errors", "2,2,0,0") == ParameterErrors(mass=2.0, inertia=2.0)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("0.45,0.45,0.1", "--errors: expected 4 fractions mass,inertia,length,com (e.g. "),
        ("0.45,0.45,0.1,0.2,0", "--errors: expected 4 fractions mass,inertia,length,com"),
        ("", "--errors: expected 4 fractions"),
        ("0.45,lots,0.1,0.2", "--errors: inertia error: expected a number, got 'lots'"),
        ("0.45,0.45,,0.2", "--errors: length error: expected a number, got ''"),
        ("-0.1,0,0,0", "--errors: parameter errors, field 'mass': expected a finite fraction"),
        ("0,0,0,nan", "--errors: parameter errors, field 'com': expected a finite fraction"),
        ("0,inf,0,0", "--errors: parameter errors, field 'inertia': expected a finite fraction"),
    ],
)
def test_bad_errors_are_refused_naming_the_option(text: str, message: str) -> None:
    with pytest.raises(ParameterError, match="^" + re.escape(message)):
        parse_errors("--errors", text)


def test_the_options_state_the_uncertainty_model() -> None:
    assert uncertainty_model(walk_args()) == UncertaintyModel(ParameterErrors())
    model = uncertainty_model(
        walk_args("--errors", "paper", "--draw", "upper", "--mismatch", "0.05")
    )
    assert model == UncertaintyModel(PAPER_ERRORS, "upper", symmetric=True, mismatch=0.05)
    assert not uncertainty_model(walk_args("--errors", "paper", "--independent-links")).symmetric


def test_the_true_robot_and_its_record(nominal) -> None:
    args = walk_args("--errors", "paper", "--seed", "4", "--mismatch", "0.02")
    true, record = true_robot(args, nominal)
    model = UncertaintyModel(PAPER_ERRORS, mismatch=0.02)
    assert record == {**model.to_dict(), "seed": 4, "factors": draw_factors(model, 4)}
    assert true == scale_parameters(nominal, draw_factors(model, 4))
    left, right = true.link("left_shin"), true.link("right_shin")
    assert left != right and abs(left.length - right.length) <= 0.02 * (left.length + right.length)
    symmetric, _ = true_robot(walk_args("--errors", "paper", "--seed", "4"), nominal)
    assert all(symmetric.link(f"left_{s}") == symmetric.link(f"right_{s}") for s in LEG_SEGMENTS)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--errors", "0.45,0.45"], "--errors: expected 4 fractions mass,inertia,length,com"),
        (["--errors=-0.45,0,0,0"], "--errors: parameter errors, field 'mass': expected a finite"),
        (["--errors", "a,b,c,d"], "--errors: mass error: expected a number, got 'a'"),
        (["--errors", "1,0,0,0"], "field 'mass': draw 'uniform' at e = 1 makes mass 1 - e = 0"),
        (["--mismatch", "x"], "--mismatch: expected a number, got 'x'"),
        (["--mismatch=-0.02"], "mismatch: expected a finite fraction >= 0, got -0.02"),
        (["--mismatch", "0.05", "--independent-links"], "mismatch: needs a symmetric draw"),
        (["--assumed-errors", "0.45,0.45,0.1,-1"], "--assumed-errors: parameter errors, field"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(
    capsys: pytest.CaptureFixture[str], args: list[str], message: str
) -> None:
    assert main(["walk", "--steps", "1", *args]) == 2
    captured = capsys.readouterr()
    assert captured.err.count("\n") == 1 and captured.err.startswith("biped9: error: ")
    assert message in captured.err
    assert captured.out == ""


@pytest.mark.slow
def test_a_walk_records_how_its_robot_was_drawn(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    argv = ["walk", "--steps", "1", "--errors", "paper", "--seed", "5", "--mismatch", "0.03"]
    main([*argv, "--json", "--out", str(out)])
    printed = json.loads(capsys.readouterr().out)
    saved = json.loads((out / "metrics.json").read_text())
    model = UncertaintyModel(PAPER_ERRORS, mismatch=0.03)
    expected = {**model.to_dict(), "seed": 5, "factors": draw_factors(model, 5)}
    assert printed["extra"]["true_robot"] == saved["extra"]["true_robot"] == expected
    # the saved true robot is the nominal one times the recorded factors, exactly
    true = load_parameters(out / "true_params.toml")
    assert true == scale_parameters(nominal_parameters(), expected["factors"])
