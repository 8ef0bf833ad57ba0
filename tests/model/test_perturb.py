"""Perturbed parameters: seeded draws in the box, symmetric or not, the mismatch, corners."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from biped9.errors import ParameterError
from biped9.model import (
    LINK_NAMES,
    PAPER_ERRORS,
    SYMMETRIC_LINKS,
    ParameterErrors,
    Robot,
    RobotParameters,
    UncertaintyModel,
    draw_factors,
    draw_parameters,
    foot_geometry,
    load_parameters,
    save_parameters,
    scale_parameters,
)
from biped9.model.parameters import LEG_SEGMENTS, LINK_FIELDS

seeds = st.integers(min_value=0, max_value=2**32 - 1)
#: The paper's box, drawn uniformly: symmetric (the default) and every link on its own.
SYMMETRIC = UncertaintyModel(PAPER_ERRORS)
INDEPENDENT = UncertaintyModel(PAPER_ERRORS, symmetric=False)


def ratios(perturbed: RobotParameters, nominal: RobotParameters) -> dict[str, np.ndarray]:
    """Per field, the (9,) ratios perturbed / nominal over the links."""
    return {
        f: np.array(
            [getattr(perturbed.link(n), f) / getattr(nominal.link(n), f) for n in LINK_NAMES]
        )
        for f in LINK_FIELDS
    }


def table(factors: dict[str, dict[str, float]], links: tuple[str, ...] = LINK_NAMES) -> np.ndarray:
    """(links, 4) factors, fields in `LINK_FIELDS` order."""
    return np.array([[factors[n][f] for f in LINK_FIELDS] for n in links])


def in_box(r: np.ndarray, e: float) -> bool:
    return bool(np.all((1.0 - e <= r) & (r <= 1.0 + e)))


@settings(max_examples=20, deadline=None)
@given(seed=seeds)
def test_symmetric_draw_gives_equal_legs_inside_the_box(
    nominal: RobotParameters, seed: int
) -> None:
    true = draw_parameters(nominal, SYMMETRIC, seed)
    for segment in LEG_SEGMENTS:
        assert true.link(f"left_{segment}") == true.link(f"right_{segment}"), segment
    for field, r in ratios(true, nominal).items():
        assert in_box(r, PAPER_ERRORS.of(field)), field
        assert np.ptp(r[:5]) > 0.0  # the pairs and the trunk are drawn on their own
    assert true.heel.alpha == nominal.heel.alpha  # the heel's shape is not perturbed
    # a symmetric robot stands on both feet at j = 0: its legs are equally long
    kick = Robot(true).model("left", "kick")
    assert kick.frame_position(np.zeros(8), "right_B")[1] == pytest.approx(0.0, abs=1e-12)


@settings(max_examples=15, deadline=None)
@given(seed=seeds)
def test_independent_draw_is_inside_the_box_with_legs_that_differ(
    nominal: RobotParameters, seed: int
) -> None:
    true = draw_parameters(nominal, INDEPENDENT, seed)
    for field, r in ratios(true, nominal).items():
        assert in_box(r, PAPER_ERRORS.of(field)), field
    assert all(true.link(f"left_{s}") != true.link(f"right_{s}") for s in LEG_SEGMENTS)


@settings(max_examples=15, deadline=None)
@given(seed=seeds, model=st.sampled_from([SYMMETRIC, INDEPENDENT]))
def test_a_seed_reproduces_its_robot(
    nominal: RobotParameters, seed: int, model: UncertaintyModel
) -> None:
    first = draw_parameters(nominal, model, seed)
    assert draw_parameters(nominal, model, seed) == first
    assert draw_parameters(nominal, model, seed + 1) != first


def test_the_numbers_a_seed_gives() -> None:
    """The layout the docstring states, against numpy's generator directly."""
    e = np.array([PAPER_ERRORS.of(f) for f in LINK_FIELDS])
    independent = 1.0 + e * np.random.default_rng(1).uniform(-1.0, 1.0, (9, 4))
    np.testing.assert_array_equal(table(draw_factors(INDEPENDENT, 1)), independent)
    # symmetric: the left links and the trunk take the independent draw's first five rows
    factors = draw_factors(SYMMETRIC, 1)
    assert list(factors) == list(LINK_NAMES)
    assert all(list(f) == list(LINK_FIELDS) for f in factors.values())
    assert SYMMETRIC_LINKS == ("left_toe", "left_heel", "left_shin", "left_thigh", "trunk")
    np.testing.assert_array_equal(table(factors, SYMMETRIC_LINKS), independent[:5])
    # with a mismatch, the next (4, 4) numbers split each pair
    mismatch = UncertaintyModel(PAPER_ERRORS, mismatch=0.1)
    rng = np.random.default_rng(1)
    pair = 1.0 + e * rng.uniform(-1.0, 1.0, (5, 4))[:4]
    u = 0.1 * rng.uniform(-1.0, 1.0, (4, 4))
    split = draw_factors(mismatch, 1)
    left = tuple(f"left_{s}" for s in LEG_SEGMENTS)
    right = tuple(f"right_{s}" for s in LEG_SEGMENTS)
    np.testing.assert_array_equal(table(split, left), pair * (1.0 + u / 2.0))
    np.testing.assert_array_equal(table(split, right), pair * (1.0 - u / 2.0))
    assert split["trunk"] == factors["trunk"]


@settings(max_examples=20, deadline=None)
@given(
    seed=seeds,
    mismatch=st.floats(min_value=0.0, max_value=1.0),
    draw=st.sampled_from(["uniform", "log-uniform", "upper"]),
)
@example(seed=0, mismatch=8.426423090612074e-16, draw="uniform")  # found by CI: a few ulps
def test_mismatch_respects_its_bound_around_the_symmetric_robot(
    seed: int, mismatch: float, draw: str
) -> None:
    errors = PAPER_ERRORS if draw != "log-uniform" else ParameterErrors(2.0, 2.0, 0.1, 0.2)
    split = draw_factors(UncertaintyModel(errors, draw, mismatch=mismatch), seed)
    pairs = draw_factors(UncertaintyModel(errors, draw), seed)
    for segment in LEG_SEGMENTS:
        left = table(split, (f"left_{segment}",))
        right = table(split, (f"right_{segment}",))
        # the relative difference of a link and its counterpart, to their mean, is <= mismatch,
        # to the rounding of the factors (pair (1 +- u/2): a few ulps of each)
        relative = np.abs(left - right) / ((left + right) / 2)
        assert np.all(relative <= mismatch * (1 + 1e-12) + 8 * np.finfo(float).eps)
        # and the pair's mean is the symmetric robot's factor (common random numbers)
        np.testing.assert_allclose((left + right) / 2, table(pairs, (f"left_{segment}",)))
    assert split["trunk"] == pairs["trunk"]


def test_mismatch_fills_its_bound() -> None:
    model = UncertaintyModel(ParameterErrors(), mismatch=0.1)
    differences = []
    for seed in range(50):
        f = draw_factors(model, seed)
        left = table(f, tuple(f"left_{s}" for s in LEG_SEGMENTS))
        right = table(f, tuple(f"right_{s}" for s in LEG_SEGMENTS))
        differences.append(np.abs(left - right) / ((left + right) / 2))
    d = np.concatenate(differences).ravel()
    assert d.max() > 0.098 and d.max() <= 0.1 and np.median(d) > 0.03  # uniform |u| in [0, 0.1]


def test_uniform_draw_fills_the_box(nominal: RobotParameters) -> None:
    r = np.concatenate(
        [ratios(draw_parameters(nominal, SYMMETRIC, s), nominal)["mass"] for s in range(40)]
    )
    assert r.min() < 0.6 and r.max() > 1.4  # e = 0.45


@settings(max_examples=10, deadline=None)
@given(seed=seeds, symmetric=st.booleans())
def test_log_uniform_draw_stays_physical_beyond_100_percent(
    nominal: RobotParameters, seed: int, symmetric: bool
) -> None:
    errors = ParameterErrors(mass=2.0, inertia=2.0, length=0.1, com=0.2)
    model = UncertaintyModel(errors, "log-uniform", symmetric)
    perturbed = draw_parameters(nominal, model, seed)
    for field, r in ratios(perturbed, nominal).items():
        e = errors.of(field)
        assert np.all((1.0 / (1.0 + e) <= r * (1 + 1e-12)) & (r <= (1.0 + e) * (1 + 1e-12)))
    assert Robot(perturbed).model("left", "kick").total_mass == pytest.approx(perturbed.total_mass)


@pytest.mark.parametrize("symmetric", [True, False])
def test_upper_and_lower_corners(nominal: RobotParameters, symmetric: bool) -> None:
    upper = draw_parameters(nominal, UncertaintyModel(PAPER_ERRORS, "upper", symmetric), None)
    lower = draw_parameters(nominal, UncertaintyModel(PAPER_ERRORS, "lower", symmetric), None)
    for field in LINK_FIELDS:
        e = PAPER_ERRORS.of(field)
        np.testing.assert_allclose(ratios(upper, nominal)[field], 1.0 + e, rtol=1e-14)
        np.testing.assert_allclose(ratios(lower, nominal)[field], 1.0 - e, rtol=1e-14)
    assert upper.total_mass == pytest.approx(1.45 * 75.76)


def test_paper_second_experiment_masses_three_times(nominal: RobotParameters) -> None:
    """Section 5: masses and inertias 200 % off, the controller still assuming 45 %."""
    model = UncertaintyModel(ParameterErrors(mass=2.0, inertia=2.0), "upper")
    true = draw_parameters(nominal, model, seed=0)
    assert true.total_mass == pytest.approx(3 * 75.76)
    assert true.link("trunk").length == nominal.link("trunk").length


def test_zero_errors_give_the_nominal_robot(nominal: RobotParameters) -> None:
    for draw in ("uniform", "log-uniform", "upper", "lower"):
        assert draw_parameters(nominal, UncertaintyModel(ParameterErrors(), draw), 5) == nominal


def test_scale_parameters(nominal: RobotParameters) -> None:
    scaled = scale_parameters(nominal, {"left_shin": {"mass": 1.5, "length": 0.9}})
    assert scaled.link("left_shin").mass == pytest.approx(1.5 * 4.55)
    assert scaled.link("left_shin").length == pytest.approx(0.9 * 0.502)
    assert scaled.link("left_shin").com == nominal.link("left_shin").com
    assert scaled.link("right_shin") == nominal.link("right_shin")
    assert scale_parameters(nominal, {}) == nominal
    assert nominal.link("left_shin").mass == 4.55  # the input is not changed


@pytest.mark.parametrize(
    ("factors", "message"),
    [
        ({"tail": {"mass": 1.1}}, "factors: unknown link 'tail'; links are: left_toe"),
        ({"trunk": {"density": 1.1}}, "factors, link 'trunk', field 'density': unknown field"),
        ({"trunk": {"mass": 0.0}}, "factors, link 'trunk', field 'mass': expected a finite factor"),
        ({"trunk": {"mass": -2.0}}, "field 'mass': expected a finite factor > 0, got -2.0"),
        ({"trunk": {"mass": math.nan}}, "field 'mass': expected a finite factor > 0, got nan"),
        ({"trunk": {"mass": "2"}}, "field 'mass': expected a number, got '2'"),
        ({"trunk": 1.2}, "factors, link 'trunk': expected a mapping"),
    ],
)
def test_scale_parameters_refuses_bad_factors(
    nominal: RobotParameters, factors: dict, message: str
) -> None:
    with pytest.raises(ParameterError, match=message):
        scale_parameters(nominal, factors)


def test_heel_cog_keeps_its_direction(nominal: RobotParameters) -> None:
    scaled = scale_parameters(nominal, {"left_heel": {"com": 1.2, "length": 0.9}})
    before, after = foot_geometry(nominal, "left"), foot_geometry(scaled, "left")
    np.testing.assert_allclose(after.heel_com, 1.2 * before.heel_com, rtol=1e-12)
    # d' follows, so the heel shape stays consistent with the left heel's d
    assert np.linalg.norm(after.heel_com - after.A) == pytest.approx(
        scaled.heel.com_from_heel_point
    )


@settings(max_examples=10, deadline=None)
@given(seed=seeds, draw=st.sampled_from(["uniform", "log-uniform"]), symmetric=st.booleans())
def test_perturbed_parameters_save_and_load_identically(
    tmp_path_factory: pytest.TempPathFactory,
    nominal: RobotParameters,
    seed: int,
    draw: str,
    symmetric: bool,
) -> None:
    perturbed = draw_parameters(nominal, UncertaintyModel(PAPER_ERRORS, draw, symmetric), seed)
    path = save_parameters(perturbed, tmp_path_factory.mktemp("true") / "true.toml")
    assert load_parameters(path) == perturbed


def test_perturbed_robot_has_its_own_models(nominal: RobotParameters, robot: Robot) -> None:
    perturbed = Robot(draw_parameters(nominal, INDEPENDENT, seed=3))
    assert perturbed.urdf("left") != robot.urdf("left")
    q = np.zeros(8)
    kick, nominal_kick = perturbed.model("left", "kick"), robot.model("left", "kick")
    assert kick.total_mass == pytest.approx(perturbed.total_mass)
    assert not np.allclose(kick.mass_matrix(q), nominal_kick.mass_matrix(q))
    # at j = 0 the support foot is flat on the ground; the swing foot is flat too, but off the
    # ground by the difference of the legs' heights (ankle height + shin + thigh)
    p = perturbed.params
    assert kick.frame_position(q, "left_B")[1] == pytest.approx(0.0, abs=1e-12)
    height = {
        side: foot_geometry(p, side).ankle_height
        + p.link(f"{side}_shin").length
        + p.link(f"{side}_thigh").length
        for side in ("left", "right")
    }
    swing_B = kick.frame_position(q, "right_B")[1]
    assert swing_B == pytest.approx(height["left"] - height["right"], abs=1e-12)
    assert kick.frame_pitch(q, "right_B") == pytest.approx(0.0, abs=1e-12)


def test_save_writes_a_file_for_the_cli(tmp_path: Path, nominal: RobotParameters) -> None:
    path = save_parameters(draw_parameters(nominal, SYMMETRIC, 5), tmp_path / "p.toml")
    assert path.read_text().startswith("# biped9 robot parameters")
