"""MuJoCo's floor as biped9's contact points: forces, the weld's hold, the support's reaction."""

from __future__ import annotations

import numpy as np
import pytest

from biped9.model.robot import Robot
from biped9.mujoco import MujocoBiped, MujocoSettings
from biped9.mujoco.floor import Floor, support_reaction

STIFF = MujocoSettings(solref=(0.004, 1.0), solimp=(0.9999, 0.9999, 0.001, 0.5, 2.0))


def test_support_reaction_of_a_known_load() -> None:
    forces = {
        "left_A": np.array([10.0, 100.0]),
        "left_M": np.array([0.0, 200.0]),
        "left_B": np.array([5.0, 100.0]),
        "right_M": np.array([0.0, 50.0]),  # the other foot is not the support's
    }
    x = {"left_A": -0.1, "left_M": 0.0, "left_B": 0.1}
    wrench, cop, margin, ratio = support_reaction(forces, x, "left")
    np.testing.assert_allclose(wrench, [15.0, 400.0, 0.0], atol=1e-12)
    assert cop == pytest.approx(0.0) and margin == pytest.approx(0.1)
    assert ratio == pytest.approx(15.0 / 400.0)
    forces["left_B"] = np.array([5.0, 300.0])  # the CoP moves toward the toe
    _, cop, margin, _ = support_reaction(forces, x, "left")
    assert cop == pytest.approx(0.1 * 200.0 / 600.0) and margin == pytest.approx(0.1 - cop)


def test_support_reaction_without_load() -> None:
    wrench, cop, margin, ratio = support_reaction({}, {}, "left")
    assert np.isnan(cop) and margin == -np.inf and ratio == np.inf
    np.testing.assert_array_equal(wrench, np.zeros(3))


def test_robot_in_the_air_touches_nothing() -> None:
    biped = MujocoBiped(settings=STIFF)
    biped.set_state(np.concatenate(([0.0, 0.2, 0.0], np.zeros(8))))
    biped._mujoco.mj_forward(biped.model, biped.data)
    floor = Floor(biped)
    assert floor.forces() == {} and floor.touching() == set()
    assert floor.sole_height("left") == pytest.approx(0.2, abs=1e-12)


@pytest.fixture(scope="module")
def standing() -> tuple[MujocoBiped, Floor]:
    """The upright robot on both flat feet, its left toe welded, 0.2 s with no torque."""
    biped = MujocoBiped(settings=MujocoSettings(**{**STIFF.__dict__, "stance": "held"}))
    model, data, mujoco = biped.model, biped.data, biped._mujoco
    biped.set_state(np.concatenate(([0.0, -1e-9, 0.0], np.zeros(8))))
    mujoco.mj_forward(model, data)
    data.eq_active[model.equality("left_stance").id] = True
    anchor, toe = model.body("left_anchor").mocapid[0], model.body("left_toe").id
    data.mocap_pos[anchor], data.mocap_quat[anchor] = data.xpos[toe], data.xquat[toe]
    floor = Floor(biped)
    floor.enable(("left_M", "left_B"), False)  # the weld carries them
    for _ in range(200):
        mujoco.mj_step(model, data)
    mujoco.mj_forward(model, data)
    return biped, floor


def test_weld_and_contacts_carry_the_weight(standing: tuple[MujocoBiped, Floor]) -> None:
    _, floor = standing
    forces = floor.forces()
    assert set(forces) == {"left_A", "right_A", "right_M", "right_B"}  # left M, B: the weld's
    total = sum(f[1] for f in forces.values()) + floor.toe_wrench("left")[1]
    weight = Robot().total_mass * 9.81
    assert total == pytest.approx(weight, rel=1e-3)


def test_weld_holds_the_toe_as_its_contacts_would(standing: tuple[MujocoBiped, Floor]) -> None:
    """The welded left toe's moment about M is the toe's own weight on B, as the free right B."""
    _, floor = standing
    _, F_z, M_y = floor.toe_wrench("left")
    x_B = Robot().foot("left").B[0]
    f_B = -M_y / x_B
    assert f_B == pytest.approx(floor.forces()["right_B"][1], rel=2e-2)
    assert 0.0 < f_B < F_z
