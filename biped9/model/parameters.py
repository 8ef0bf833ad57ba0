"""The robot's parameters (the paper's Table I) as frozen dataclasses, read from a TOML file.

The nominal robot is ``biped9/data/table1.toml``; a user's own file has the same layout. Every
number is validated on load, and an error names the link and the field.

(Longer than most modules, ~390 lines, on purpose: the dataclasses, their validation and the file
format that writes and reads them back identically are one concept, and change together.)
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, fields
from importlib import resources
from pathlib import Path
from typing import Any

from biped9.errors import ParameterError

SIDES = ("left", "right")
#: The links of each leg, foot to hip (a symmetric draw shares each one's factors, left to right).
LEG_SEGMENTS = ("toe", "heel", "shin", "thigh")
#: The nine links, from the left toe through the trunk to the right toe (the paper's 1..9).
LINK_NAMES = (
    "left_toe",
    "left_heel",
    "left_shin",
    "left_thigh",
    "trunk",
    "right_thigh",
    "right_shin",
    "right_heel",
    "right_toe",
)
LINK_FIELDS = ("inertia", "mass", "com", "length")
HEEL_FIELDS = ("alpha", "epsilon", "gamma", "delta", "com_from_heel_point")


@dataclass(frozen=True)
class LinkParameters:
    """One link of Table I.

    Attributes:
        inertia: rotational inertia about the c.o.g., about the pitch axis [kg m^2].
        mass: mass [kg].
        com: the paper's d_i, distance of the c.o.g. from the lower joint [m].
        length: the paper's L_i, joint-to-joint length (trunk: hip to top; toe: M to tip B) [m].
    """

    inertia: float
    mass: float
    com: float
    length: float


@dataclass(frozen=True)
class HeelShape:
    """The heel triangle K-A-M of the paper's Figure 5 (angles in rad, distance in m).

    Attributes:
        alpha: interior angle at the heel contact point A.
        epsilon: the paper's epsilon (used in its coordinate transformation, Section 3.2.2).
        gamma: the paper's gamma = pi - (interior angle at the ankle K).
        delta: interior angle at the metatarsal joint M.
        com_from_heel_point: the paper's d', distance of the heel's c.o.g. from A [m], as in
            the parameter file.
        com_angle: angle at M between M->A and M->c.o.g. [rad], fixed on load from d, d' and
            the triangle; a perturbation of d or of the lengths keeps this direction.
    """

    alpha: float
    epsilon: float
    gamma: float
    delta: float
    com_from_heel_point: float
    com_angle: float


@dataclass(frozen=True)
class PaperCoordinates:
    """Map between the paper's joint angles q1..q8 and the URDF joint angles (support-rooted).

    ``q_paper = offset + sign * q_urdf`` for the joints in the paper's order.
    """

    offset: tuple[float, ...]
    sign: tuple[int, ...]


@dataclass(frozen=True)
class RobotParameters:
    """All the parameters of one robot (nominal or perturbed).

    Attributes:
        links: the nine links by name (see `LINK_NAMES`).
        heel: the heel triangle's shape, shared by both feet.
        paper_coordinates: offsets and signs of the paper's joint coordinates.
    """

    links: dict[str, LinkParameters]
    heel: HeelShape
    paper_coordinates: PaperCoordinates

    def __hash__(self) -> int:
        # the links are a dict (unhashable); equal parameters have equal (name, link) pairs
        return hash((tuple(sorted(self.links.items())), self.heel, self.paper_coordinates))

    def link(self, name: str) -> LinkParameters:
        """The parameters of link ``name`` (e.g. ``"left_shin"``)."""
        try:
            return self.links[name]
        except KeyError:
            raise ParameterError(
                f"unknown link {name!r}; links are: {', '.join(LINK_NAMES)}"
            ) from None

    @property
    def total_mass(self) -> float:
        """Sum of the nine link masses [kg]."""
        return sum(link.mass for link in self.links.values())


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ParameterError(f"{where}: expected a number, got {value!r}")
    if not math.isfinite(value):
        raise ParameterError(f"{where}: expected a finite number, got {value!r}")
    return float(value)


def _table(data: dict[str, Any], key: str, where: str) -> dict[str, Any]:
    if key not in data:
        raise ParameterError(f"{where}: missing [{key}]")
    table = data[key]
    if not isinstance(table, dict):
        raise ParameterError(f"{where}: [{key}] must be a table")
    return table


def _check_keys(
    table: dict[str, Any],
    expected: tuple[str, ...],
    where: str,
    kind: str = "field",
    optional: tuple[str, ...] = (),
) -> None:
    missing = [k for k in expected if k not in table]
    if missing:
        raise ParameterError(f"{where}: missing {kind}(s) {', '.join(missing)}")
    unknown = [k for k in table if k not in expected + optional]
    if unknown:
        raise ParameterError(
            f"{where}: unknown {kind}(s) {', '.join(unknown)}; "
            f"{kind}s are: {', '.join(expected + optional)}"
        )


def _link_from_table(table: dict[str, Any], name: str) -> LinkParameters:
    where = f"link {name!r}"
    _check_keys(table, LINK_FIELDS, where)
    values = {f: _number(table[f], f"{where}, field {f!r}") for f in LINK_FIELDS}
    link = LinkParameters(**values)
    _check_link(name, link)
    return link


def _check_link(name: str, link: LinkParameters) -> None:
    for f in fields(LinkParameters):
        value = getattr(link, f.name)
        where = f"link {name!r}, field {f.name!r}"
        if not isinstance(value, int | float) or not math.isfinite(value):
            raise ParameterError(f"{where}: expected a finite number, got {value!r}")
        if value <= 0.0:
            raise ParameterError(f"{where}: must be > 0, got {value!r}")


def validate(params: RobotParameters) -> RobotParameters:
    """Check that every parameter is physical and return ``params`` unchanged.

    Raises:
        ParameterError: naming the link and field, e.g. "link 'left_shin', field 'mass': must be
            > 0, got -1.0".
    """
    if set(params.links) != set(LINK_NAMES):
        missing = [n for n in LINK_NAMES if n not in params.links]
        unknown = [n for n in params.links if n not in LINK_NAMES]
        raise ParameterError(
            f"links: missing {missing or 'none'}, unknown {unknown or 'none'}; "
            f"links are: {', '.join(LINK_NAMES)}"
        )
    for name, link in params.links.items():
        _check_link(name, link)
    heel = params.heel
    for f in fields(HeelShape):
        value = getattr(heel, f.name)
        if not math.isfinite(value) or value <= 0.0:
            raise ParameterError(
                f"heel, field {f.name!r}: must be a finite number > 0, got {value!r}"
            )
    if heel.alpha + heel.delta >= math.pi:
        raise ParameterError(
            "heel, fields 'alpha' and 'delta': their sum must be < pi, "
            f"got {heel.alpha + heel.delta!r}"
        )
    if heel.com_angle >= math.pi:
        raise ParameterError(f"heel, field 'com_angle': must be < pi, got {heel.com_angle!r}")
    pc = params.paper_coordinates
    if len(pc.offset) != 8 or len(pc.sign) != 8 or any(s not in (-1, 1) for s in pc.sign):
        raise ParameterError(
            "paper_coordinates: expected 8 offsets and 8 signs of +1 or -1, "
            f"got offset={pc.offset!r}, sign={pc.sign!r}"
        )
    return params


def heel_side_am(alpha: float, delta: float, heel_length: float) -> float:
    """|AM|, the heel triangle's side on the sole, by the law of sines [m]."""
    return heel_length * math.sin(alpha + delta) / math.sin(alpha)


def _heel_com_angle(heel: dict[str, float], link: LinkParameters) -> float:
    """Angle at M between M->A and M->c.o.g. of a c.o.g. d from M and d' from A (law of cosines)."""
    if heel["alpha"] + heel["delta"] >= math.pi:
        raise ParameterError(
            "heel, fields 'alpha' and 'delta': their sum must be < pi, "
            f"got {heel['alpha'] + heel['delta']!r}"
        )
    am = heel_side_am(heel["alpha"], heel["delta"], link.length)
    d_m, d_a = link.com, heel["com_from_heel_point"]
    cos_beta = (d_m**2 + am**2 - d_a**2) / (2.0 * d_m * am)
    if not -1.0 < cos_beta < 1.0:
        raise ParameterError(
            f"heel, field 'com_from_heel_point': the c.o.g. distances d={d_m:.4g} (from M) and "
            f"d'={d_a:.4g} (from A) cannot meet above the sole across |AM|={am:.4g}"
        )
    return math.acos(cos_beta)


def heel_com_from_heel_point(heel: HeelShape, left_heel: LinkParameters) -> float:
    """The d' (distance of the heel's c.o.g. from A) that ``heel.com_angle`` and d imply [m].

    The inverse of the loader's law of cosines, for a left heel whose d or length changed.
    """
    am = heel_side_am(heel.alpha, heel.delta, left_heel.length)
    d = left_heel.com
    return math.sqrt(d**2 + am**2 - 2.0 * d * am * math.cos(heel.com_angle))


#: Agreement asked of an explicit ``com_angle`` with the one d and d' give [rad].
_COM_ANGLE_TOLERANCE = 1e-9


def _heel_from_table(heel_table: dict[str, Any], left_heel: LinkParameters) -> HeelShape:
    _check_keys(heel_table, HEEL_FIELDS, "heel", optional=("com_angle",))
    values = {f: _number(heel_table[f], f"heel, field {f!r}") for f in HEEL_FIELDS}
    for name, value in values.items():
        if value <= 0.0:
            raise ParameterError(f"heel, field {name!r}: must be > 0, got {value!r}")
    com_angle = _heel_com_angle(values, left_heel)
    if "com_angle" in heel_table:
        # written by save_parameters so that a saved robot reads back bit for bit
        given = _number(heel_table["com_angle"], "heel, field 'com_angle'")
        if abs(given - com_angle) > _COM_ANGLE_TOLERANCE:
            raise ParameterError(
                f"heel, field 'com_angle': {given!r} disagrees with the {com_angle!r} that "
                "com_from_heel_point and the left heel's com give; remove com_angle to derive it"
            )
        com_angle = given
    return HeelShape(**values, com_angle=com_angle)


def _sign(value: Any) -> int:
    if isinstance(value, bool) or value not in (-1, 1):
        raise ParameterError(f"paper_coordinates, field 'sign': expected 1 or -1, got {value!r}")
    return int(value)


def _paper_coordinates_from_table(table: dict[str, Any]) -> PaperCoordinates:
    _check_keys(table, ("offset", "sign"), "paper_coordinates")
    for key in ("offset", "sign"):
        if not isinstance(table[key], list) or len(table[key]) != 8:
            raise ParameterError(
                f"paper_coordinates, field {key!r}: expected a list of 8 numbers, "
                f"got {table[key]!r}"
            )
    offset = tuple(_number(v, "paper_coordinates, field 'offset'") for v in table["offset"])
    sign = tuple(_sign(v) for v in table["sign"])
    return PaperCoordinates(offset, sign)


def parameters_from_dict(data: dict[str, Any], source: str = "parameters") -> RobotParameters:
    """Build and validate `RobotParameters` from the parsed TOML layout of ``table1.toml``.

    Args:
        data: a dict with the tables ``heel``, ``paper_coordinates`` and ``links``.
        source: where the data came from, prefixed to error messages.

    Raises:
        ParameterError: on a missing, unknown, non-numeric, non-finite or unphysical entry.
    """
    try:
        _check_keys(data, ("heel", "paper_coordinates", "links"), source, kind="table")
        links_table = _table(data, "links", source)
        _check_keys(links_table, LINK_NAMES, "[links]", kind="link")
        links = {
            name: _link_from_table(_table(links_table, name, "[links]"), name)
            for name in LINK_NAMES
        }
        heel = _heel_from_table(_table(data, "heel", source), links["left_heel"])
        coordinates = _paper_coordinates_from_table(_table(data, "paper_coordinates", source))
        return validate(RobotParameters(links, heel, coordinates))
    except ParameterError as error:
        if str(error).startswith(source):
            raise
        raise ParameterError(f"{source}: {error}") from None


def load_parameters(path: str | Path) -> RobotParameters:
    """Read a robot from a TOML parameter file laid out like ``biped9/data/table1.toml``.

    Raises:
        ParameterError: if the file cannot be read or parsed, or any entry is invalid.
    """
    path = Path(path)
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as error:
        reason = error.strerror if isinstance(error, OSError) else "not UTF-8 text"
        raise ParameterError(f"cannot read parameter file {str(path)!r}: {reason}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ParameterError(f"{path}: not valid TOML: {error}") from None
    return parameters_from_dict(data, source=str(path))


def _toml_float(value: float) -> str:
    """A float as TOML, exactly (Python's repr is the shortest text that reads back the same)."""
    text = repr(float(value))
    return text if any(c in text for c in ".e") else text + ".0"


def parameters_toml(params: RobotParameters) -> str:
    """The TOML text of ``params`` in the layout of ``table1.toml``.

    `load_parameters` reads it back identically: every float is written exactly, and the heel's
    ``com_angle`` with it (checked against d and d' on reading).

    Raises:
        ParameterError: if ``params`` is not valid.
    """
    validate(params)
    heel = params.heel
    pc = params.paper_coordinates
    lines = [
        "# biped9 robot parameters (layout of biped9/data/table1.toml); SI units, angles in rad.",
        "",
        "[heel]",
        *(f"{f} = {_toml_float(getattr(heel, f))}" for f in (*HEEL_FIELDS, "com_angle")),
        "",
        "[paper_coordinates]",
        f"offset = [{', '.join(_toml_float(v) for v in pc.offset)}]",
        f"sign = [{', '.join(str(int(s)) for s in pc.sign)}]",
    ]
    for name in LINK_NAMES:
        link = params.links[name]
        lines += ["", f"[links.{name}]"]
        lines += [f"{f} = {_toml_float(getattr(link, f))}" for f in LINK_FIELDS]
    return "\n".join(lines) + "\n"


def save_parameters(params: RobotParameters, path: str | Path) -> Path:
    """Write ``params`` to a TOML parameter file that `load_parameters` reads back identically.

    For example the true (perturbed) robot of a run, for a later ``--true-params FILE``.

    Args:
        params: the robot.
        path: the file to write (its directory must exist).

    Returns:
        the path written.

    Raises:
        ParameterError: if ``params`` is invalid (nothing is written) or the file cannot be
            written.
    """
    text = parameters_toml(params)
    path = Path(path)
    try:
        path.write_text(text)
    except OSError as error:
        raise ParameterError(
            f"cannot write parameter file {str(path)!r}: {error.strerror}"
        ) from None
    return path


def nominal_parameters() -> RobotParameters:
    """The paper's Table I robot (75.76 kg), from the package's ``data/table1.toml``."""
    text = resources.files("biped9").joinpath("data/table1.toml").read_text()
    return parameters_from_dict(tomllib.loads(text), source="table1.toml")
