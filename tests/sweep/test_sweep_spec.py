from __future__ import annotations

import json

import pytest

from biped9.errors import ParameterError, UnknownNameError
from biped9.model import PAPER_ERRORS, ParameterErrors
from biped9.sweep import SweepError, SweepSpec, resolve_draw, sample_seed


def test_the_grid_is_levels_x_samples_x_controllers() -> None:
    spec = SweepSpec(levels=(0.2, 0.45), controllers=("smc", "pd"), samples=3, steps=1)
    cases = spec.cases()
    assert len(cases) == 2 * 3 * 2
    assert len({c.case_id for c in cases}) == len(cases)
    assert cases[0].case_id == "e0.2-smc-0000"
    assert cases[-1].case_id == "e0.45-pd-0002"


def test_level_zero_and_deterministic_draws_run_one_robot() -> None:
    spec = SweepSpec(levels=(0.0, 0.45), controllers=("smc", "pd"), samples=4)
    assert [c.case_id for c in spec.cases()][:2] == ["e0-smc-0000", "e0-pd-0000"]
    assert len(spec.cases()) == 2 + 4 * 2
    upper = SweepSpec(levels=(0.45, 2.0), controllers=("smc",), samples=4, draw="upper")
    assert [c.case_id for c in upper.cases()] == ["e0.45-smc-0000", "e2-smc-0000"]
    # a mismatch makes every level random, level 0 and the corners too
    mismatched = SweepSpec(levels=(0.0, 0.45), controllers=("smc",), samples=4, mismatch=0.02)
    assert len(mismatched.cases()) == 8
    upper = SweepSpec(levels=(0.45,), controllers=("smc",), samples=4, draw="upper", mismatch=0.02)
    assert len(upper.cases()) == 4
    assert all(c.mismatch == 0.02 and c.symmetric for c in upper.cases())


def test_controllers_and_levels_share_the_robots_of_a_sample() -> None:
    cases = SweepSpec(levels=(0.2, 0.45), controllers=("smc", "pd"), samples=2).cases()
    seeds = {(c.level, c.sample, c.controller): c.seed for c in cases}
    for sample in range(2):
        assert len({s for (_, k, _), s in seeds.items() if k == sample}) == 1
    assert seeds[(0.2, 0, "smc")] != seeds[(0.2, 1, "smc")]
    smc, pd = cases[0], cases[1]
    assert smc.true_parameters() == pd.true_parameters()


def test_sample_seeds_depend_on_the_sweep_seed() -> None:
    assert sample_seed(0, 1) == sample_seed(0, 1)
    assert len({sample_seed(s, k) for s in range(3) for k in range(3)}) == 9


def test_auto_draw_switches_to_log_uniform_where_an_error_reaches_one() -> None:
    assert resolve_draw("auto", PAPER_ERRORS) == "uniform"
    assert resolve_draw("auto", ParameterErrors(com=1.0)) == "log-uniform"
    assert resolve_draw("log-uniform", PAPER_ERRORS) == "log-uniform"
    draws = {c.level: c.draw for c in SweepSpec(levels=(0.45, 1.0, 2.0), samples=1).cases()}
    assert draws == {0.45: "uniform", 1.0: "log-uniform", 2.0: "log-uniform"}
    # with the paper's box a level is a multiple of it: level 2 is still inside e < 1
    paper = SweepSpec(levels=(1.0, 2.0, 3.0), samples=1, box=PAPER_ERRORS)
    draws = {c.level: c.draw for c in paper.cases()}
    assert draws == {1.0: "uniform", 2.0: "uniform", 3.0: "log-uniform"}


def test_the_cases_carry_the_box_and_the_symmetry() -> None:
    spec = SweepSpec(levels=(1.0,), samples=2, box=PAPER_ERRORS, symmetric=False)
    for c in spec.cases():
        assert (c.box, c.symmetric, c.mismatch) == (PAPER_ERRORS, False, 0.0)
        assert c.uncertainty.errors == PAPER_ERRORS


def test_to_dict_is_json_and_complete() -> None:
    data = json.loads(json.dumps(SweepSpec().to_dict()))
    assert set(data) == {
        "levels",
        "controllers",
        "samples",
        "seed",
        "steps",
        "settings",
        "draw",
        "box",
        "symmetric",
        "mismatch",
        "dt_control",
        "stability",
        "basin_directions",
        "plant",
    }
    assert SweepSpec.from_dict(data) == SweepSpec()


@pytest.mark.parametrize(
    ("fields", "error", "match"),
    [
        ({"samples": -3}, SweepError, "samples must be an integer >= 1, got -3"),
        ({"samples": 0}, SweepError, "samples must be an integer >= 1"),
        ({"levels": (0.45, -0.1)}, SweepError, "level must be >= 0"),
        ({"levels": ()}, SweepError, "at least one level"),
        ({"levels": (0.45, 0.45)}, SweepError, "repeated"),
        ({"controllers": ("smc", "lqr")}, UnknownNameError, "controllers are: smc"),
        ({"controllers": ()}, SweepError, "at least one controller"),
        ({"draw": "uniform", "levels": (2.0,)}, SweepError, "level 2: .*log-uniform"),
        ({"box": (0.45, 0.45, 0.1, 0.2)}, SweepError, "box must be ParameterErrors"),
        ({"mismatch": 2.0}, SweepError, "mismatch: expected a fraction < 2"),
        ({"draw": "gauss"}, UnknownNameError, "draws are: auto"),
        ({"steps": 0}, ParameterError, "steps"),
        ({"dt_control": -1.0}, ParameterError, "control period"),
    ],
)
def test_invalid_specs_are_refused(fields: dict, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        SweepSpec(**fields)


def test_the_manifest_s_definition_gives_the_spec_back() -> None:
    from biped9.control import ControllerSettings

    spec = SweepSpec(
        levels=(0.45, 2.0),
        controllers=("smc", "pd"),
        samples=3,
        seed=7,
        settings=ControllerSettings(lambda_=(10.0, 20.0), phi=0.1),
        box=ParameterErrors(1.0, 1.0, 0.0, 0.0),
        symmetric=False,
        mismatch=0.0,
    )
    back = SweepSpec.from_dict(json.loads(json.dumps(spec.to_dict())))
    assert back == spec and back.cases() == spec.cases()
    with pytest.raises(SweepError, match="not a sweep definition"):
        SweepSpec.from_dict({"levels": [0.45]})
