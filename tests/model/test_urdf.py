"""The URDFs: the committed files are the generated ones, and yourdfpy and Pinocchio load them."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy
from lxml import etree

from biped9.errors import UnknownNameError
from biped9.model import SIDES, Robot, joint_names, other_side, urdf_xml, write_urdfs
from biped9.model.urdf import urdf_filename

URDF_DIR = Path(__file__).resolve().parents[2] / "urdf"
REGENERATE = "regenerate them with `biped9 urdf --out urdf`"


def _numbers(text: str) -> list[float] | None:
    try:
        return [float(x) for x in text.split()]
    except ValueError:
        return None


def assert_same_xml(actual: etree._Element, expected: etree._Element, where: str = "") -> None:
    """Same elements and attributes; numbers equal to 1e-12 (not to the last printed digit)."""
    where = f"{where}/{expected.tag}[{expected.get('name', '')}]"
    assert actual.tag == expected.tag, where
    assert sorted(actual.attrib) == sorted(expected.attrib), where
    for key, value in expected.attrib.items():
        a, e = _numbers(actual.attrib[key]), _numbers(value)
        if a is not None and e is not None and len(a) == len(e):
            np.testing.assert_allclose(a, e, rtol=1e-12, atol=1e-12, err_msg=f"{where}@{key}")
        else:
            assert actual.attrib[key] == value, f"{where}@{key}"
    assert len(actual) == len(expected), where
    for a_child, e_child in zip(actual, expected, strict=True):
        assert_same_xml(a_child, e_child, where)


@pytest.mark.parametrize("support", SIDES)
def test_committed_urdf_is_the_generated_one(robot: Robot, support: str) -> None:
    path = URDF_DIR / urdf_filename(support)
    assert path.is_file(), f"{path} is missing; {REGENERATE}"
    committed = etree.fromstring(path.read_bytes())
    fresh = etree.fromstring(robot.urdf(support).encode())
    assert_same_xml(fresh, committed)


@pytest.mark.parametrize("support", SIDES)
def test_yourdfpy_loads_it(support: str) -> None:
    urdf = yourdfpy.URDF.load(str(URDF_DIR / urdf_filename(support)), load_meshes=False)
    assert urdf.actuated_joint_names == list(joint_names(support))
    assert urdf.robot.name == f"biped9_{support}_support"
    assert urdf.base_link == f"{support}_toe"
    masses = [link.inertial.mass for link in urdf.robot.links if link.inertial is not None]
    assert sum(masses) == pytest.approx(75.76)


@pytest.mark.parametrize("support", SIDES)
def test_pinocchio_loads_it_and_matches_the_kick_model(robot: Robot, support: str) -> None:
    model = pin.buildModelFromUrdf(str(URDF_DIR / urdf_filename(support)))
    data = model.createData()
    kick = robot.model(support, "kick")
    assert [model.names[i] for i in range(1, model.njoints)] == list(joint_names(support))
    q = np.random.default_rng(0).uniform(-1.0, 1.0, 8)
    np.testing.assert_allclose(pin.crba(model, data, q), kick.mass_matrix(q), atol=1e-12)
    for point in ("K", "A", "M", "B"):
        for side in SIDES:
            assert model.existFrame(f"{side}_{point}")


def test_the_chain_runs_from_the_support_toe(robot: Robot) -> None:
    assert joint_names("left") == (
        "left_mtp",
        "left_ankle",
        "left_knee",
        "left_hip",
        "right_hip",
        "right_knee",
        "right_ankle",
        "right_mtp",
    )
    assert joint_names("right")[0] == "right_mtp"
    assert other_side("left") == "right" and other_side("right") == "left"
    tree = etree.fromstring(robot.urdf("left").encode())
    axes = {
        j.get("name"): j.find("axis").get("xyz")
        for j in tree.iter("joint")
        if j.get("type") == "revolute"
    }
    assert set(axes.values()) == {"0.0 1.0 0.0"}
    # visual geometry for meshcat: every massive link has a visual
    for link in tree.iter("link"):
        if link.find("inertial") is not None:
            assert link.find("visual") is not None, link.get("name")


def test_generation_is_deterministic(nominal) -> None:
    assert urdf_xml(nominal, "left") == urdf_xml(nominal, "left")


def test_write_urdfs(tmp_path: Path, nominal) -> None:
    paths = write_urdfs(nominal, tmp_path / "new")
    assert [p.name for p in paths] == ["biped9_left_support.urdf", "biped9_right_support.urdf"]
    assert paths[0].read_text() == urdf_xml(nominal, "left")


def test_unknown_side() -> None:
    with pytest.raises(UnknownNameError, match="unknown side 'both'; sides are: left, right"):
        joint_names("both")
    with pytest.raises(UnknownNameError, match="unknown side 'x'"):
        urdf_filename("x")
