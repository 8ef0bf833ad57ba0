"""MuJoCo's D(q), C q' + G and kinematics of the MJCF against Pinocchio's air model."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.errors import MissingDependencyError, ShapeError, UnknownNameError
from biped9.model import (
    LINK_NAMES,
    PAPER_ERRORS,
    Robot,
    RobotParameters,
    UncertaintyModel,
    draw_parameters,
    nominal_parameters,
)
from biped9.mujoco import AIR_JOINTS, MujocoBiped

#: What the MJCF must reproduce of Pinocchio's model (issue 12) [kg, kg m, kg m^2; N, N m].
TOLERANCE = 1e-8
POINTS = [f"{side}_{p}" for side in ("left", "right") for p in "KAMB"] + ["trunk_hip", "trunk_top"]
seeds = st.integers(min_value=0, max_value=2**32 - 1)


def random_state(seed: int) -> tuple[np.ndarray, np.ndarray]:
    """A state anywhere: root within 2 m, any angle, rates up to 10 m/s and 10 rad/s."""
    rng = np.random.default_rng(seed)
    q = np.concatenate((rng.uniform(-2.0, 2.0, 2), rng.uniform(-np.pi, np.pi, 9)))
    return q, rng.uniform(-10.0, 10.0, 11)


def assert_same_dynamics(params: RobotParameters, biped: MujocoBiped, seed: int) -> None:
    air = Robot(params).model("left", "air")
    q, v = random_state(seed)
    np.testing.assert_allclose(biped.mass_matrix(q), air.mass_matrix(q), rtol=0, atol=TOLERANCE)
    np.testing.assert_allclose(
        biped.bias(q, v), air.nonlinear_effects(q, v), rtol=0, atol=TOLERANCE
    )


def test_the_coordinates_are_the_air_models(biped: MujocoBiped) -> None:
    air = Robot().model("left", "air")
    assert tuple(air.model.names[1:]) == AIR_JOINTS
    assert biped.model.nq == biped.model.nv == 11
    assert biped.model.nu == 8
    kinds = biped.model.jnt_type[biped.model.jnt_qposadr.argsort()]
    assert list(kinds) == [2, 2] + [3] * 9  # mjJNT_SLIDE, mjJNT_SLIDE, then mjJNT_HINGE
    np.testing.assert_array_equal(
        biped.model.jnt_axis[:3], [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]
    )


@settings(max_examples=40, deadline=None)
@given(seed=seeds)
def test_nominal_mass_matrix_and_bias_agree_with_pinocchio(biped: MujocoBiped, seed: int) -> None:
    assert_same_dynamics(nominal_parameters(), biped, seed)


@settings(max_examples=20, deadline=None)  # a robot each (~35 ms to build both models)
@given(seed=seeds)
def test_perturbed_robots_agree_with_pinocchio(seed: int) -> None:
    # every link's mass, inertia, length and c.o.g. drawn on its own: legs of unequal lengths
    params = draw_parameters(
        nominal_parameters(), UncertaintyModel(PAPER_ERRORS, symmetric=False), seed
    )
    assert params.link("left_shin").length != params.link("right_shin").length
    biped = MujocoBiped(params)
    assert float(biped.model.body_mass.sum()) == pytest.approx(params.total_mass, abs=1e-12)
    for name in LINK_NAMES:
        body = biped.model.body(name)
        assert body.mass[0] == params.link(name).mass
        np.testing.assert_array_equal(body.inertia, [params.link(name).inertia] * 3)
    assert_same_dynamics(params, biped, seed)


@settings(max_examples=40, deadline=None)
@given(seed=seeds)
def test_sites_sit_at_the_pinocchio_frames_and_move_with_them(
    biped: MujocoBiped, seed: int
) -> None:
    air = Robot().model("left", "air")
    q, v = random_state(seed)
    for name in POINTS:
        np.testing.assert_allclose(
            biped.site_position(q, name), air.frame_position(q, name), rtol=0, atol=1e-12
        )
        # the velocity fixes the signs of qvel, which D and the quadratic C q' do not see
        np.testing.assert_allclose(
            biped.site_velocity(q, v, name), air.frame_velocity(q, v, name), rtol=0, atol=1e-10
        )


def test_the_state_round_trips(biped: MujocoBiped) -> None:
    q, v = random_state(3)
    biped.set_state(q, v)
    q_back, v_back = biped.air_state()
    np.testing.assert_array_equal(q_back, q)
    np.testing.assert_array_equal(v_back, v)
    biped.set_state(q)
    np.testing.assert_array_equal(biped.air_state()[1], np.zeros(11))


def test_bad_input(biped: MujocoBiped) -> None:
    with pytest.raises(ShapeError, match=r"expected q_air of shape \(11,\), got \(8,\)"):
        biped.mass_matrix(np.zeros(8))
    with pytest.raises(ShapeError, match=r"expected v_air of shape \(11,\), got \(3,\)"):
        biped.bias(np.zeros(11), np.zeros(3))
    with pytest.raises(UnknownNameError, match="unknown site 'left_X'; sites are: left_M"):
        biped.site_position(np.zeros(11), "left_X")


def test_missing_mujoco_says_what_to_install(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "mujoco", None)  # import mujoco now raises ImportError
    with pytest.raises(
        MissingDependencyError, match=r"mujoco is not installed: pip install biped9\[mujoco\]"
    ):
        MujocoBiped()


@pytest.mark.slow
def test_biped9_imports_without_loading_mujoco() -> None:
    code = "import sys, biped9, biped9.mujoco, biped9.cli.main; assert 'mujoco' not in sys.modules"
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=False
    )
    assert result.returncode == 0, result.stderr
