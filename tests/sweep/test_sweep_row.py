from __future__ import annotations

import json

import pyarrow as pa
import pytest

from biped9.model import nominal_parameters
from biped9.sweep import SweepSpec, row_schema, run_case
from biped9.sweep.row import execute_case, parameter_columns, row_table


@pytest.fixture
def one_case():
    return SweepSpec(levels=(0.45,), controllers=("pd",), samples=1, steps=3).cases()[0]


def test_a_row_holds_the_case_its_robot_and_its_figures(fake_walk, one_case) -> None:
    row = run_case(one_case)
    true = one_case.true_parameters()
    assert row["case_id"] == "e0.45-pd-0000"
    assert (row["level"], row["controller"], row["seed"], row["draw"]) == (
        0.45,
        "pd",
        one_case.seed,
        "uniform",
    )
    # how the robot was drawn: the box at this level, the draw, symmetric, mismatch, factors
    assert [row[f"{g}_error"] for g in ("mass", "inertia", "length", "com")] == [0.45] * 4
    assert (row["symmetric"], row["mismatch"]) == (True, 0.0)
    assert json.loads(row["factors"]) == one_case.factors()
    ratio = true.link("left_shin").mass / nominal_parameters().link("left_shin").mass
    assert json.loads(row["factors"])["left_shin"]["mass"] == pytest.approx(ratio, rel=1e-15)
    assert row["left_shin.mass"] == true.link("left_shin").mass
    assert row["trunk.inertia"] == true.link("trunk").inertia
    assert row["status"] == "ok" and row["steps_completed"] == 3
    error = true.total_mass / 1e4
    assert row["step0_mean_abs_error_rad"] == pytest.approx(error)
    assert row["step2_mean_abs_error_rad"] == pytest.approx(3 * error)
    assert row["mean_abs_error_rad"] == pytest.approx(2 * error)  # equal step durations
    assert row["step1_sliding_violation_ticks"] == 1
    assert row["assumed_mass_error"] == 0.45
    assert json.loads(row["settings"])["bounds"]["length"] == 0.1
    assert row["wall_time_s"] >= 0 and ":" in row["worker"]


def test_every_row_fits_the_schema(fake_walk, one_case) -> None:
    schema = row_schema(3)
    table = row_table(run_case(one_case), schema)
    assert table.schema == schema and table.num_rows == 1
    assert set(parameter_columns()) <= set(schema.names)
    assert schema.field("step2_touchdown").type == pa.bool_()
    assert schema.field("status").type == pa.string()


def test_a_case_that_raises_gives_an_error_row(fake_walk, one_case) -> None:
    fake_walk.fail = lambda config: FloatingPointError("NaN in the state")
    row = run_case(one_case)
    assert row["status"] == "error"
    assert row["reason"].startswith("FloatingPointError: NaN in the state (at sweep_helpers.py:")
    assert row["left_shin.mass"] == one_case.true_parameters().link("left_shin").mass
    table = row_table(row, row_schema(3))  # the same columns, figures empty
    assert table.column("step0_mean_abs_error_rad").null_count == 1


def test_record_returns_the_trajectory(fake_walk, one_case) -> None:
    assert execute_case(one_case).trajectory is None
    assert execute_case(one_case, record=True).trajectory is not None
