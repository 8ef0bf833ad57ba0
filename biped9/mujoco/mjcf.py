"""The biped as an MJCF file for MuJoCo, written from the same chain as the URDF.

The body tree is `biped9.model.urdf.link_chain` rooted at the left foot: the left toe carries a
planar floating root at its metatarsal point M (``root_x`` slide along +x, ``root_z`` slide
along +z, ``root_pitch`` hinge about +y, in that order), then the eight hinges about +y with
the URDF's names. This is Pinocchio's air model ``Robot(params).model("left", "air")`` joint
for joint, so MuJoCo's qpos and qvel are its q and v (`biped9.mujoco.model`). Each link has
exactly the URDF's mass, c.o.g. and inertia (the same value about the three axes, as the URDF
writes it); MuJoCo computes nothing from the geoms. The points K, A, M, B of each foot and the
trunk's hip and top are sites with the URDF's frame names.

The soles touch the ground through six small spheres, at the heel A, the metatarsal M and the
toe tip B of each foot, each centred one radius above its point so that its lowest point is the
point itself while the segment is level: a flat foot touches the plane at z = 0. The feet
collide with the ground only (not with each other); the links' bars are visual geoms that touch
nothing. A motor on each joint, named as the joint, applies its control as a torque [N m].
The joints have no limits (Pinocchio's models have none).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from biped9.errors import ParameterError
from biped9.model.parameters import RobotParameters
from biped9.model.urdf import (
    LEG_VISUAL_OFFSET,
    SIDE_COLORS,
    LinkSpec,
    joint_names,
    link_chain,
)

#: The floating root's joints, in the order of the air model's q (before the eight joints).
ROOT_JOINTS = ("root_x", "root_z", "root_pitch")
#: The sole points that carry a contact sphere.
CONTACT_POINTS = ("A", "M", "B")
#: MuJoCo's integrators, by their MJCF names.
INTEGRATORS = ("Euler", "RK4", "implicit", "implicitfast")
#: How the support toe is held: by the floor's contacts only, or welded (`MujocoSettings`).
STANCES = ("free", "held")
#: The file `write_mjcf` writes.
MJCF_FILENAME = "biped9.xml"
#: Gravity [m/s^2]: Pinocchio's default, which the air model uses.
GRAVITY = 9.81
_BAR_RADIUS = 0.02


@dataclass(frozen=True)
class MujocoSettings:
    """The simulation and contact parameters written into the MJCF (none is tuned yet).

    Attributes:
        friction: Coulomb friction coefficient mu of sole and ground (0.8, as the ideal plant).
        solref: MuJoCo's contact ``solref`` (time constant [s], damping ratio); MuJoCo's default.
        solimp: MuJoCo's ``solimp`` (d0, d_width, width [m], midpoint, power); MuJoCo's default.
        timestep_s: the integration step [s].
        integrator: one of `INTEGRATORS` ("RK4", as the ideal plant's integrator).
        contact_radius: radius of the sole's contact spheres [m].
        stance: "free" (the soles rest on the floor through their contacts only) or "held"
            (the MJCF also has a weld per toe to a mocap anchor, inactive until the walk holds
            that toe: the ideal plant's fixed support toe, `biped9.mujoco.plant_loop`).

    Raises:
        ParameterError: for a value out of range, naming the field.
    """

    friction: float = 0.8
    solref: tuple[float, float] = (0.02, 1.0)
    solimp: tuple[float, float, float, float, float] = (0.9, 0.95, 0.001, 0.5, 2.0)
    timestep_s: float = 0.001
    integrator: str = "RK4"
    contact_radius: float = 0.005
    stance: str = "free"

    def __post_init__(self) -> None:
        for name in ("friction", "timestep_s", "contact_radius"):
            value = getattr(self, name)
            if not isinstance(value, int | float) or not math.isfinite(value) or value <= 0.0:
                raise ParameterError(
                    f"MuJoCo settings, field {name!r}: expected a finite number > 0, got {value!r}"
                )
        for name, size in (("solref", 2), ("solimp", 5)):
            value = getattr(self, name)
            if len(value) != size or not all(math.isfinite(x) for x in value):
                raise ParameterError(
                    f"MuJoCo settings, field {name!r}: expected {size} finite numbers, "
                    f"got {value!r}"
                )
        if self.stance not in STANCES:
            raise ParameterError(
                f"MuJoCo settings, field 'stance': unknown {self.stance!r}; "
                f"stances are: {', '.join(STANCES)}"
            )
        if self.integrator not in INTEGRATORS:
            raise ParameterError(
                f"MuJoCo settings, field 'integrator': unknown {self.integrator!r}; "
                f"integrators are: {', '.join(INTEGRATORS)}"
            )


def _text(*values: float) -> str:
    """Numbers as MJCF text, each written exactly (repr reads back the same double)."""
    return " ".join(repr(float(v)) for v in values)


def _xyz(xz: np.ndarray, y: float = 0.0) -> str:
    return _text(xz[0], y, xz[1])


def _contact(settings: MujocoSettings) -> dict[str, str]:
    """The contact attributes of the ground and the soles (both the same: nothing to mix)."""
    return {
        "condim": "3",
        "friction": _text(settings.friction, 0.0, 0.0),
        "solref": _text(*settings.solref),
        "solimp": _text(*settings.solimp),
    }


def _defaults(root: ET.Element, settings: MujocoSettings) -> None:
    default = ET.SubElement(root, "default")
    ET.SubElement(default, "joint", damping="0", armature="0", frictionloss="0")
    sole = ET.SubElement(default, "default", {"class": "sole"})
    # contype 1 / conaffinity 0 against the ground's 0 / 1: feet touch the ground, not each other
    ET.SubElement(
        sole,
        "geom",
        _contact(settings),
        type="sphere",
        size=_text(settings.contact_radius),
        contype="1",
        conaffinity="0",
        rgba="0.1 0.1 0.1 1",
    )
    bar = ET.SubElement(default, "default", {"class": "bar"})
    ET.SubElement(
        bar,
        "geom",
        type="capsule",
        size=_text(_BAR_RADIUS),
        contype="0",
        conaffinity="0",
        group="1",
    )


def _body(
    parent: ET.Element,
    specs: list[LinkSpec],
    spec_index: int,
    params: RobotParameters,
    radius: float,
) -> ET.Element:
    """The body of chain link ``spec_index`` (its inertial, sites, geoms), under ``parent``."""
    spec = specs[spec_index]
    origin = np.zeros(2) if spec_index == 0 else specs[spec_index - 1].child_joint_xz
    body = ET.SubElement(parent, "body", name=spec.name, pos=_xyz(origin))
    if spec_index == 0:
        for name, kind, axis in zip(
            ROOT_JOINTS, ("slide", "slide", "hinge"), ((1, 0, 0), (0, 0, 1), (0, 1, 0)), strict=True
        ):
            ET.SubElement(body, "joint", name=name, type=kind, axis=_text(*axis))
    else:
        name = joint_names("left")[spec_index - 1]
        ET.SubElement(body, "joint", name=name, type="hinge", axis="0 1 0")
    link = params.link(spec.name)
    inertia = _text(link.inertia, link.inertia, link.inertia)
    ET.SubElement(
        body, "inertial", pos=_xyz(spec.com_xz), mass=_text(link.mass), diaginertia=inertia
    )
    prefix = "trunk" if spec.side == "trunk" else spec.side
    for point, xz in spec.points.items():
        ET.SubElement(body, "site", name=f"{prefix}_{point}", pos=_xyz(xz))
    for point, xz in spec.points.items():
        if point in CONTACT_POINTS:
            centre = xz + np.array([0.0, radius])
            ET.SubElement(
                body, "geom", {"class": "sole"}, name=f"{prefix}_{point}_sole", pos=_xyz(centre)
            )
    y = {"left": LEG_VISUAL_OFFSET, "right": -LEG_VISUAL_OFFSET, "trunk": 0.0}[spec.side]
    for start, end in spec.visual_segments:
        ET.SubElement(
            body,
            "geom",
            {"class": "bar"},
            fromto=f"{_xyz(start, y)} {_xyz(end, y)}",
            rgba=_text(*SIDE_COLORS[spec.side]),
        )
    return body


def _stance_welds(root: ET.Element, world: ET.Element, settings: MujocoSettings) -> None:
    """A mocap anchor per toe and an inactive weld of the toe to it (the walk moves and arms it).

    The weld's relative pose is the identity: once the walk puts the anchor where the toe is
    and activates the weld, the toe is held there, with the contacts' solref/solimp.
    """
    equality = ET.SubElement(root, "equality")
    for side in ("left", "right"):
        ET.SubElement(world, "body", name=f"{side}_anchor", mocap="true")
        ET.SubElement(
            equality,
            "weld",
            name=f"{side}_stance",
            body1=f"{side}_toe",
            body2=f"{side}_anchor",
            relpose="0 0 0 1 0 0 0",
            active="false",
            solref=_text(*settings.solref),
            solimp=_text(*settings.solimp),
        )


def mjcf_xml(params: RobotParameters, settings: MujocoSettings | None = None) -> str:
    """The MJCF of the robot ``params`` on a planar floating root at the left toe's M.

    Args:
        params: the robot (nominal, from a file, or perturbed; the legs may differ).
        settings: simulation and contact parameters (default: `MujocoSettings()`).

    Returns:
        the XML text; ``mujoco.MjModel.from_xml_string`` loads it.
    """
    settings = settings if settings is not None else MujocoSettings()
    root = ET.Element("mujoco", model="biped9")
    ET.SubElement(root, "compiler", angle="radian", inertiafromgeom="false")
    ET.SubElement(
        root,
        "option",
        timestep=_text(settings.timestep_s),
        integrator=settings.integrator,
        gravity=_text(0.0, 0.0, -GRAVITY),
    )
    _defaults(root, settings)
    world = ET.SubElement(root, "worldbody")
    ET.SubElement(
        world,
        "geom",
        _contact(settings),
        name="ground",
        type="plane",
        size="0 0 1",
        contype="0",
        conaffinity="1",
        rgba="0.8 0.8 0.8 1",
    )
    specs = link_chain(params, "left")
    parent = world
    for index in range(len(specs)):
        parent = _body(parent, specs, index, params, settings.contact_radius)
    if settings.stance == "held":
        _stance_welds(root, world, settings)
    actuators = ET.SubElement(root, "actuator")
    for name in joint_names("left"):
        ET.SubElement(actuators, "motor", name=name, joint=name, gear="1")
    ET.indent(root)
    return ET.tostring(root, encoding="unicode") + "\n"


def write_mjcf(
    params: RobotParameters, out_dir: str | Path, settings: MujocoSettings | None = None
) -> Path:
    """Write `mjcf_xml` of ``params`` to ``out_dir``/biped9.xml (``out_dir`` made if missing).

    Returns:
        the path written.

    Raises:
        OSError: if the directory or the file cannot be written.
    """
    text = mjcf_xml(params, settings)  # built before anything is written
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    path = out / MJCF_FILENAME
    path.write_text(text)
    return path
