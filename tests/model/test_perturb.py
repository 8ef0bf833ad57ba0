"""Perturbed parameters: seeded draws in the box, its corners, refusals, and their robots."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.errors import ParameterError, UnknownNameError
from biped9.model import (
    DRAWS,
    LINK_NAMES,
    PAPER_ERRORS,
    ParameterErrors,
    Robot,
    RobotParameters,
    draw_factors,
    draw_parameters,
    foot_geometry,
    load_parameters,
    save_parameters,
    scale_parameters,
)
from biped9.model.parameters import LINK_FIELDS

seeds = st.integers(min_value=0, max_value=2**32 - 1)


def ratios(perturbed: RobotParameters, nominal: RobotParameters) -> dict[str, np.ndarray]:
    """Per field, the (9,) ratios perturbed / nominal over the links."""
    return {
        f: np.array(
            [getattr(perturbed.link(n), f) / getattr(nominal.link(n), f) for n in LINK_NAMES]
        )
        for f in LINK_FIELDS
    }


def test_paper_errors() -> None:
    assert ParameterErrors(mass=0.45, inertia=0.45, length=0.10, com=0.20) == PAPER_ERRORS


@settings(max_examples=15, deadline=None)
@given(seed=seeds)
def test_uniform_draw_is_reproducible_and_inside_the_box(
    nominal: RobotParameters, seed: int
) -> None:
    first = draw_parameters(nominal, PAPER_ERRORS, seed)
    assert draw_parameters(nominal, PAPER_ERRORS, seed) == first
    assert draw_parameters(nominal, PAPER_ERRORS, seed + 1) != first
    for field, r in ratios(first, nominal).items():
        e = PAPER_ERRORS.of(field)
        assert np.all((1.0 - e <= r) & (r <= 1.0 + e)), field
        assert np.ptp(r) > 0.0  # each link drawn on its own
    assert first.heel.alpha == nominal.heel.alpha  # the heel's shape is not perturbed


def test_uniform_draw_fills_the_box(nominal: RobotParameters) -> None:
    r = np.concatenate(
        [ratios(draw_parameters(nominal, PAPER_ERRORS, s), nominal)["mass"] for s in range(40)]
    )
    assert r.min() < 0.6 and r.max() > 1.4  # e = 0.45


@settings(max_examples=10, deadline=None)
@given(seed=seeds)
def test_log_uniform_draw_stays_physical_beyond_100_percent(
    nominal: RobotParameters, seed: int
) -> None:
    errors = ParameterErrors(mass=2.0, inertia=2.0, length=0.1, com=0.2)
    perturbed = draw_parameters(nominal, errors, seed, draw="log-uniform")
    assert perturbed == draw_parameters(nominal, errors, seed, draw="log-uniform")
    for field, r in ratios(perturbed, nominal).items():
        e = errors.of(field)
        assert np.all((1.0 / (1.0 + e) <= r * (1 + 1e-12)) & (r <= (1.0 + e) * (1 + 1e-12)))
    assert Robot(perturbed).model("left", "kick").total_mass == pytest.approx(perturbed.total_mass)


def test_upper_and_lower_corners(nominal: RobotParameters) -> None:
    upper = draw_parameters(nominal, PAPER_ERRORS, seed=None, draw="upper")
    lower = draw_parameters(nominal, PAPER_ERRORS, seed=None, draw="lower")
    for field in LINK_FIELDS:
        e = PAPER_ERRORS.of(field)
        np.testing.assert_allclose(ratios(upper, nominal)[field], 1.0 + e, rtol=1e-14)
        np.testing.assert_allclose(ratios(lower, nominal)[field], 1.0 - e, rtol=1e-14)
    assert upper.total_mass == pytest.approx(1.45 * 75.76)


def test_paper_second_experiment_masses_three_times(nominal: RobotParameters) -> None:
    """Section 5: masses and inertias 200 % off, the controller still assuming 45 %."""
    true = draw_parameters(nominal, ParameterErrors(mass=2.0, inertia=2.0), seed=0, draw="upper")
    assert true.total_mass == pytest.approx(3 * 75.76)
    assert true.link("trunk").length == nominal.link("trunk").length


@pytest.mark.parametrize("draw", ["lower", "uniform"])
@pytest.mark.parametrize("field", LINK_FIELDS)
def test_lower_and_uniform_refused_at_100_percent(
    nominal: RobotParameters, draw: str, field: str
) -> None:
    errors = ParameterErrors(**{field: 1.0})
    with pytest.raises(ParameterError, match=rf"field '{field}': draw '{draw}' at e = 1 makes"):
        draw_parameters(nominal, errors, seed=0, draw=draw)
    errors = ParameterErrors(**{field: 2.0})
    with pytest.raises(ParameterError, match="use draw='log-uniform'"):
        draw_parameters(nominal, errors, seed=0, draw=draw)
    draw_parameters(nominal, errors, seed=0, draw="upper")  # fine


def test_unknown_draw(nominal: RobotParameters) -> None:
    with pytest.raises(UnknownNameError, match="unknown draw 'gauss'; draws are: uniform"):
        draw_parameters(nominal, PAPER_ERRORS, 0, draw="gauss")
    assert DRAWS == ("uniform", "log-uniform", "upper", "lower")


@pytest.mark.parametrize("value", [-0.1, math.nan, math.inf, "0.4", True])
def test_parameter_errors_validated(value: object) -> None:
    with pytest.raises(
        ParameterError, match="parameter errors, field 'inertia': expected a finite"
    ):
        ParameterErrors(inertia=value)  # type: ignore[arg-type]


def test_parameter_errors_field_lookup() -> None:
    with pytest.raises(UnknownNameError, match="unknown field 'density'"):
        PAPER_ERRORS.of("density")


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
@given(seed=seeds, draw=st.sampled_from(["uniform", "log-uniform"]))
def test_perturbed_parameters_save_and_load_identically(
    tmp_path_factory: pytest.TempPathFactory, nominal: RobotParameters, seed: int, draw: str
) -> None:
    perturbed = draw_parameters(nominal, PAPER_ERRORS, seed, draw=draw)
    path = save_parameters(perturbed, tmp_path_factory.mktemp("true") / "true.toml")
    assert load_parameters(path) == perturbed


def test_perturbed_robot_has_its_own_models(nominal: RobotParameters, robot: Robot) -> None:
    perturbed = Robot(draw_parameters(nominal, PAPER_ERRORS, seed=3))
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


def test_draw_factors_layout() -> None:
    factors = draw_factors(PAPER_ERRORS, seed=1)
    assert list(factors) == list(LINK_NAMES)
    assert all(list(f) == list(LINK_FIELDS) for f in factors.values())
    e = np.array([PAPER_ERRORS.of(f) for f in LINK_FIELDS])
    table = 1.0 + e * np.random.default_rng(1).uniform(-1.0, 1.0, (9, 4))
    np.testing.assert_allclose([[factors[n][f] for f in LINK_FIELDS] for n in LINK_NAMES], table)


def test_save_writes_a_file_for_the_cli(tmp_path: Path, nominal: RobotParameters) -> None:
    path = save_parameters(draw_parameters(nominal, PAPER_ERRORS, 5), tmp_path / "p.toml")
    assert path.read_text().startswith("# biped9 robot parameters")
