"""The MJCF: what it holds, that MuJoCo loads it, and the soles on the ground."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np
import pytest
from lxml import etree

from biped9.errors import ParameterError
from biped9.model import LINK_NAMES, Robot, joint_names, nominal_parameters, scale_parameters
from biped9.mujoco import (
    CONTACT_POINTS,
    MJCF_FILENAME,
    MujocoBiped,
    MujocoSettings,
    mjcf_xml,
    write_mjcf,
)

SOLES = [f"{side}_{p}_sole" for side in ("left", "right") for p in CONTACT_POINTS]


def urdf_point_frames() -> set[str]:
    """The URDF's point frames: the massless links hung on fixed joints."""
    tree = etree.fromstring(Robot().urdf("left").encode())
    return {j.find("child").get("link") for j in tree.iter("joint") if j.get("type") == "fixed"}


def test_bodies_joints_actuators_and_sites_carry_the_urdf_names(biped: MujocoBiped) -> None:
    m = biped.model
    assert [m.body(i).name for i in range(1, m.nbody)] == list(LINK_NAMES)
    names = [m.joint(i).name for i in range(m.njnt)]
    assert names == ["root_x", "root_z", "root_pitch", *joint_names("left")]
    assert [m.actuator(i).name for i in range(m.nu)] == list(joint_names("left"))
    for i in range(m.nu):  # a motor on its joint, torque = control
        assert m.joint(int(m.actuator_trnid[i, 0])).name == m.actuator(i).name
        assert m.actuator_gear[i, 0] == 1.0
        assert not m.actuator_ctrllimited[i]
    assert not m.jnt_limited.any()
    assert {m.site(i).name for i in range(m.nsite)} == urdf_point_frames()


def test_masses_are_written_exactly() -> None:
    # numbers that do not survive a short decimal text
    params = scale_parameters(nominal_parameters(), {"trunk": {"mass": 1 / 3, "inertia": 0.1}})
    root = ET.fromstring(mjcf_xml(params))
    trunk = root.find(".//body[@name='trunk']/inertial")
    assert trunk is not None
    assert float(trunk.get("mass", "")) == params.link("trunk").mass
    assert float(trunk.get("diaginertia", "").split()[0]) == params.link("trunk").inertia


@pytest.mark.parametrize("lift", [0.0, 0.3])
def test_the_soles_touch_the_ground_at_the_contact_points(biped: MujocoBiped, lift: float) -> None:
    # standing (all joints zero: both feet flat, on top of each other), raised by ``lift``
    q = np.zeros(11)
    q[1] = lift
    biped.set_state(q)
    mujoco.mj_forward(biped.model, biped.data)
    ground = biped.model.geom("ground").id
    air = Robot().model("left", "air")
    for name in SOLES:
        fromto = np.zeros(6)
        distance = mujoco.mj_geomDistance(
            biped.model, biped.data, biped.model.geom(name).id, ground, 1.0, fromto
        )
        assert distance == pytest.approx(lift, abs=1e-12)
        point = air.frame_position(q, name.removesuffix("_sole"))
        np.testing.assert_allclose(fromto[[0, 2]], point, rtol=0, atol=1e-12)  # lowest point


def test_a_rising_heel_leaves_the_toe_on_the_ground(biped: MujocoBiped) -> None:
    q = np.zeros(11)
    q[3] = 0.2  # left metatarsal joint: the heel pitches up about M, the toe segment stays flat
    biped.set_state(q)
    mujoco.mj_forward(biped.model, biped.data)
    ground = biped.model.geom("ground").id
    distance = {
        name: mujoco.mj_geomDistance(
            biped.model, biped.data, biped.model.geom(name).id, ground, 1.0, None
        )
        for name in ("left_A_sole", "left_M_sole", "left_B_sole")
    }
    assert distance["left_M_sole"] == pytest.approx(0.0, abs=1e-12)
    assert distance["left_B_sole"] == pytest.approx(0.0, abs=1e-12)
    # the sphere's centre, one radius above A on the heel, turned with the heel about M
    am, r = -Robot().foot("left").A[0], MujocoSettings().contact_radius
    expected = am * np.sin(0.2) + r * np.cos(0.2) - r
    assert distance["left_A_sole"] == pytest.approx(expected, abs=1e-12)


def test_feet_collide_with_the_ground_only(biped: MujocoBiped) -> None:
    q = np.zeros(11)
    q[1] = -0.001  # both feet 1 mm into the ground, on top of each other
    biped.set_state(q)
    mujoco.mj_forward(biped.model, biped.data)
    ground = biped.model.geom("ground").id
    pairs = {tuple(sorted(c.geom)) for c in biped.data.contact}
    assert pairs == {tuple(sorted((ground, biped.model.geom(n).id))) for n in SOLES}


def test_the_settings_are_written() -> None:
    settings = MujocoSettings(
        friction=0.5,
        solref=(0.01, 0.9),
        solimp=(0.8, 0.9, 0.002, 0.4, 3.0),
        timestep_s=0.0005,
        integrator="implicitfast",
        contact_radius=0.01,
    )
    m = MujocoBiped(settings=settings).model
    assert m.opt.timestep == 0.0005
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    np.testing.assert_array_equal(m.opt.gravity, [0.0, 0.0, -9.81])
    for name in ("ground", *SOLES):
        geom = m.geom(name)
        assert geom.friction[0] == 0.5
        np.testing.assert_array_equal(geom.solref, [0.01, 0.9])
        np.testing.assert_array_equal(geom.solimp, [0.8, 0.9, 0.002, 0.4, 3.0])
    assert m.geom("left_B_sole").size[0] == 0.01


def test_the_defaults() -> None:
    m = MujocoBiped().model
    assert m.opt.timestep == 0.001
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
    assert m.geom("left_A_sole").friction[0] == 0.8


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        ({"friction": 0.0}, "field 'friction': expected a finite number > 0, got 0.0"),
        ({"timestep_s": float("nan")}, "field 'timestep_s': expected a finite number > 0"),
        ({"contact_radius": -1.0}, "field 'contact_radius': expected a finite number > 0"),
        ({"solref": (0.02,)}, r"field 'solref': expected 2 finite numbers, got \(0.02,\)"),
        ({"solimp": (0.9, 0.95, 0.001, 0.5, float("inf"))}, "field 'solimp': expected 5"),
        ({"integrator": "rk4"}, "unknown 'rk4'; integrators are: Euler, RK4, implicit"),
    ],
)
def test_bad_settings(fields: dict, message: str) -> None:
    with pytest.raises(ParameterError, match=message):
        MujocoSettings(**fields)


def test_write_mjcf(tmp_path: Path) -> None:
    params = scale_parameters(nominal_parameters(), {"left_shin": {"length": 1.1}})
    path = write_mjcf(params, tmp_path / "new" / "dir")
    assert path == tmp_path / "new" / "dir" / MJCF_FILENAME
    assert path.read_text() == mjcf_xml(params)
    assert mujoco.MjModel.from_xml_path(str(path)).nbody == 10
