"""The robot's models: the standing posture, the phases' dofs, foot flat = kick with q1 held."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from biped9.errors import UnknownNameError
from biped9.model import PHASES, SIDES, Robot, other_side, save_parameters

PAPER_TOTAL_MASS_KG = 75.76
seeds = st.integers(min_value=0, max_value=2**32 - 1)


def test_total_mass(robot: Robot) -> None:
    assert robot.total_mass == pytest.approx(PAPER_TOTAL_MASS_KG, abs=1e-9)
    for model in robot.all_models():
        assert model.total_mass == pytest.approx(PAPER_TOTAL_MASS_KG, abs=1e-9)


@pytest.mark.parametrize("support", SIDES)
def test_dofs_per_phase(robot: Robot, support: str) -> None:
    expected = {"foot_flat": 7, "kick": 8, "air": 11}
    for phase in PHASES:
        model = robot.model(support, phase)
        assert (model.nq, model.nv) == (expected[phase], expected[phase])
        assert (model.support, model.phase) == (support, phase)
        assert len(model.joint_names) == (7 if phase == "foot_flat" else 8)
    assert robot.model(support, "kick").joint_names[0] == f"{support}_mtp"
    assert robot.model(support, "kick").joint_names[-1] == f"{other_side(support)}_mtp"


def test_models_are_built_once(robot: Robot) -> None:
    assert robot.model("left", "kick") is robot.model("left", "kick")


@pytest.mark.parametrize("support", SIDES)
@pytest.mark.parametrize("phase", ["foot_flat", "kick"])
def test_standing_posture_feet_flat_on_the_ground(robot: Robot, support: str, phase: str) -> None:
    model = robot.model(support, phase)
    q = np.zeros(model.nq)
    for side in SIDES:
        for point in "AMB":
            assert model.frame_position(q, f"{side}_{point}")[1] == pytest.approx(0.0, abs=1e-12)
        for point in "KAMB":
            assert model.frame_pitch(q, f"{side}_{point}") == pytest.approx(0.0, abs=1e-12)
        # both feet on top of each other (the model is planar)
        np.testing.assert_allclose(model.frame_position(q, f"{side}_M"), [0.0, 0.0], atol=1e-12)
    cog = model.center_of_mass(q)
    A, B = (model.frame_position(q, f"{support}_{p}")[0] for p in "AB")
    assert A < cog[0] < B
    assert cog[1] == pytest.approx(1.0049, abs=1e-4)
    # upright: the hip straight above the ankle, the trunk vertical
    K = model.frame_position(q, f"{support}_K")
    np.testing.assert_allclose(model.frame_position(q, "trunk_hip")[0], K[0], atol=1e-12)
    assert model.frame_pitch(q, "trunk_top") == pytest.approx(0.0, abs=1e-12)


def test_standing_cog_is_the_same_in_every_model(robot: Robot) -> None:
    cogs = [
        robot.model(s, p).center_of_mass(np.zeros(robot.model(s, p).nq))
        for s in SIDES
        for p in PHASES
    ]
    for cog in cogs:
        np.testing.assert_allclose(cog, cogs[0], atol=1e-12)


@pytest.mark.parametrize("support", SIDES)
@settings(max_examples=10, deadline=None)
@given(seed=seeds)
def test_foot_flat_is_kick_with_metatarsal_held(robot: Robot, support: str, seed: int) -> None:
    """Same D, C, G on the seven free joints as the kick model with q1 = 0, q1' = 0."""
    rng = np.random.default_rng(seed)
    q, v = rng.uniform(-1.0, 1.0, 7), rng.uniform(-2.0, 2.0, 7)
    q_kick, v_kick = np.concatenate(([0.0], q)), np.concatenate(([0.0], v))
    flat, kick = robot.model(support, "foot_flat"), robot.model(support, "kick")
    np.testing.assert_allclose(flat.mass_matrix(q), kick.mass_matrix(q_kick)[1:, 1:], atol=1e-10)
    np.testing.assert_allclose(
        flat.coriolis_matrix(q, v), kick.coriolis_matrix(q_kick, v_kick)[1:, 1:], atol=1e-10
    )
    np.testing.assert_allclose(flat.gravity(q), kick.gravity(q_kick)[1:], atol=1e-10)
    assert flat.joint_names == kick.joint_names[1:]
    for frame in ("right_A", "right_B", "trunk_top"):
        np.testing.assert_allclose(
            flat.frame_position(q, frame), kick.frame_position(q_kick, frame), atol=1e-12
        )


def test_unknown_side_and_phase(robot: Robot) -> None:
    with pytest.raises(UnknownNameError, match="unknown side 'middle'; sides are: left, right"):
        robot.model("middle", "kick")
    with pytest.raises(
        UnknownNameError, match="unknown phase 'double'; phases are: foot_flat, kick, air"
    ):
        robot.model("left", "double")
    with pytest.raises(UnknownNameError, match="unknown side 'up'"):
        robot.urdf("up")
    with pytest.raises(UnknownNameError, match="unknown side 'l'"):
        robot.foot("l")


def test_from_file(tmp_path, nominal) -> None:
    path = save_parameters(nominal, tmp_path / "robot.toml")
    assert Robot.from_file(path).params == nominal
