"""The parameter file: Table I on load, and every bad input refused with the field named."""

from __future__ import annotations

import copy
import dataclasses
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

import pytest

from biped9.errors import ParameterError
from biped9.model import (
    LINK_NAMES,
    RobotParameters,
    load_parameters,
    nominal_parameters,
    save_parameters,
    validate,
)
from biped9.model.parameters import parameters_from_dict, parameters_toml


@pytest.fixture
def table() -> dict[str, Any]:
    """The parsed nominal parameter file, to spoil."""
    text = resources.files("biped9").joinpath("data/table1.toml").read_text()
    return tomllib.loads(text)


def test_table1(nominal: RobotParameters) -> None:
    assert nominal.total_mass == pytest.approx(75.76)
    assert list(nominal.links) == list(LINK_NAMES)
    trunk = nominal.link("trunk")
    assert (trunk.mass, trunk.inertia, trunk.com, trunk.length) == (49.0, 2.35, 0.28, 0.827)
    shin = nominal.link("left_shin")
    assert (shin.mass, shin.inertia, shin.com, shin.length) == (4.55, 0.105, 0.267, 0.502)
    thigh = nominal.link("right_thigh")
    assert (thigh.mass, thigh.inertia, thigh.com, thigh.length) == (7.63, 0.089, 0.247, 0.431)
    toe = nominal.link("right_toe")
    assert (toe.mass, toe.com, toe.length) == (0.6, 0.0828, 0.1077)
    assert toe.inertia == pytest.approx(1 / 6000)
    heel = nominal.link("left_heel")
    assert (heel.mass, heel.com, heel.length) == (0.6, 0.056, 0.05)
    assert nominal.heel.com_from_heel_point == 0.05
    assert (nominal.heel.alpha, nominal.heel.epsilon, nominal.heel.gamma, nominal.heel.delta) == (
        0.523,
        2.4436,
        1.396,
        0.872,
    )
    # both legs the same in the nominal robot
    for segment in ("toe", "heel", "shin", "thigh"):
        assert nominal.link(f"left_{segment}") == nominal.link(f"right_{segment}")


def test_save_and_load_round_trip(tmp_path: Path, nominal: RobotParameters) -> None:
    path = save_parameters(nominal, tmp_path / "nominal.toml")
    assert load_parameters(path) == nominal
    assert load_parameters(str(path)) == nominal


def test_save_refuses_invalid_parameters_and_writes_nothing(
    tmp_path: Path, nominal: RobotParameters
) -> None:
    links = dict(nominal.links)
    links["trunk"] = dataclasses.replace(links["trunk"], mass=-1.0)
    bad = dataclasses.replace(nominal, links=links)
    with pytest.raises(ParameterError, match="link 'trunk', field 'mass': must be > 0"):
        save_parameters(bad, tmp_path / "bad.toml")
    assert not (tmp_path / "bad.toml").exists()
    with pytest.raises(ParameterError, match="cannot write parameter file"):
        save_parameters(nominal, tmp_path / "no" / "such" / "dir.toml")


def test_unknown_link_lookup(nominal: RobotParameters) -> None:
    with pytest.raises(ParameterError, match="unknown link 'tail'; links are: left_toe"):
        nominal.link("tail")


def _set(data: dict[str, Any], path: str, value: Any) -> dict[str, Any]:
    data = copy.deepcopy(data)
    *parents, key = path.split(".")
    node = data
    for parent in parents:
        node = node[parent]
    if value is _DELETE:
        del node[key]
    else:
        node[key] = value
    return data


_DELETE = object()


@pytest.mark.parametrize(
    ("path", "value", "message"),
    [
        ("links.left_shin.mass", -1.0, r"link 'left_shin', field 'mass': must be > 0, got -1.0"),
        ("links.trunk.mass", 0.0, r"link 'trunk', field 'mass': must be > 0, got 0.0"),
        ("links.right_toe.inertia", -1e-4, r"link 'right_toe', field 'inertia': must be > 0"),
        ("links.left_thigh.length", 0.0, r"link 'left_thigh', field 'length': must be > 0"),
        ("links.right_shin.length", -0.5, r"link 'right_shin', field 'length': must be > 0"),
        ("links.right_heel.length", 0, r"link 'right_heel', field 'length': must be > 0"),
        ("links.left_heel.com", 0.0, r"link 'left_heel', field 'com': must be > 0"),
        ("links.trunk.com", float("nan"), r"link 'trunk', field 'com': expected a finite number"),
        (
            "links.trunk.inertia",
            float("inf"),
            r"link 'trunk', field 'inertia': expected a finite number",
        ),
        ("links.trunk.mass", "49", r"link 'trunk', field 'mass': expected a number, got '49'"),
        ("links.trunk.mass", True, r"link 'trunk', field 'mass': expected a number"),
        ("links.right_toe", _DELETE, r"\[links\]: missing link\(s\) right_toe"),
        ("links.trunk.com", _DELETE, r"link 'trunk': missing field\(s\) com"),
        ("links.trunk.colour", 1.0, r"link 'trunk': unknown field\(s\) colour; fields are: "),
        ("links.tail", {"mass": 1.0}, r"\[links\]: unknown link\(s\) tail; links are: left_toe"),
        ("links.trunk", 3.0, r"\[links\]: \[trunk\] must be a table"),
        ("heel", _DELETE, r"missing table\(s\) heel"),
        ("extra", {}, r"unknown table\(s\) extra"),
        ("heel.alpha", _DELETE, r"heel: missing field\(s\) alpha"),
        ("heel.alpha", -0.5, r"heel, field 'alpha': must be > 0"),
        ("heel.delta", float("nan"), r"heel, field 'delta': expected a finite number"),
        ("heel.delta", 3.0, r"heel, fields 'alpha' and 'delta': their sum must be < pi"),
        ("heel.beta", 1.0, r"heel: unknown field\(s\) beta"),
        (
            "heel.com_from_heel_point",
            0.5,
            r"heel, field 'com_from_heel_point': the c.o.g. distances .* cannot meet",
        ),
        ("heel.com_angle", 1.0, r"heel, field 'com_angle': 1.0 disagrees"),
        (
            "paper_coordinates.sign",
            [1, -1],
            r"paper_coordinates, field 'sign': expected a list of 8",
        ),
        (
            "paper_coordinates.sign",
            [1, -1, -1, 1, -1, 1, 1, 0.5],
            r"paper_coordinates, field 'sign': expected 1 or -1, got 0.5",
        ),
        ("paper_coordinates.offset", 1.92, r"paper_coordinates, field 'offset': expected a list"),
        (
            "paper_coordinates.offset",
            [1.92, 1.57, 0, 0, 0, 0, 1.57, "x"],
            r"paper_coordinates, field 'offset': expected a number, got 'x'",
        ),
        ("paper_coordinates.scale", 1.0, r"paper_coordinates: unknown field\(s\) scale"),
    ],
)
def test_bad_entries_are_refused_with_the_field_named(
    table: dict[str, Any], path: str, value: Any, message: str
) -> None:
    with pytest.raises(ParameterError, match=message):
        parameters_from_dict(_set(table, path, value), source="my.toml")
    with pytest.raises(ParameterError, match=r"^my\.toml: "):
        parameters_from_dict(_set(table, path, value), source="my.toml")


def _spoil_file(tmp_path: Path, old: str, new: str) -> Path:
    text = resources.files("biped9").joinpath("data/table1.toml").read_text()
    assert old in text
    path = tmp_path / "spoiled.toml"
    path.write_text(text.replace(old, new, 1))
    return path


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("mass = 4.55", "mass = -4.55", r"spoiled\.toml: link 'left_shin', field 'mass'"),
        ("inertia = 2.35", "inertia = nan", r"link 'trunk', field 'inertia': expected a finite"),
        ("length = 0.431", "length = 0.0", r"link 'left_thigh', field 'length': must be > 0"),
    ],
)
def test_bad_file_entries_name_the_file_the_link_and_the_field(
    tmp_path: Path, old: str, new: str, message: str
) -> None:
    path = _spoil_file(tmp_path, old, new)
    with pytest.raises(ParameterError, match=message):
        load_parameters(path)


def test_bad_toml(tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text("[links\nmass = = 3\n")
    with pytest.raises(ParameterError, match=r"bad\.toml: not valid TOML: "):
        load_parameters(path)


def test_unreadable_file(tmp_path: Path) -> None:
    with pytest.raises(
        ParameterError, match=r"cannot read parameter file .*missing\.toml.*No such"
    ):
        load_parameters(tmp_path / "missing.toml")
    with pytest.raises(ParameterError, match=r"cannot read parameter file .*Is a directory"):
        load_parameters(tmp_path)
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\xff\xfe\x00 not text")
    with pytest.raises(ParameterError, match=r"cannot read parameter file .*not UTF-8"):
        load_parameters(binary)


def test_validate_checks_built_parameters(nominal: RobotParameters) -> None:
    assert validate(nominal) is nominal
    links = {k: v for k, v in nominal.links.items() if k != "trunk"}
    with pytest.raises(ParameterError, match=r"links: missing \['trunk'\]"):
        validate(dataclasses.replace(nominal, links=links))
    bad_heel = dataclasses.replace(nominal.heel, gamma=float("nan"))
    with pytest.raises(ParameterError, match="heel, field 'gamma'"):
        validate(dataclasses.replace(nominal, heel=bad_heel))
    bad_signs = dataclasses.replace(nominal.paper_coordinates, sign=(1, 1))
    with pytest.raises(ParameterError, match="paper_coordinates: expected 8 offsets and 8 signs"):
        validate(dataclasses.replace(nominal, paper_coordinates=bad_signs))


def test_toml_text_is_exact(nominal: RobotParameters) -> None:
    text = parameters_toml(nominal)
    assert "inertia = 0.00016666666666666666" in text
    assert parameters_from_dict(tomllib.loads(text)) == nominal_parameters()
