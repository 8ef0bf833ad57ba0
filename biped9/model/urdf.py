"""Generate the biped's URDF from its parameters with yourdfpy (never edit the files by hand).

The nine links form one serial chain, rooted at the support foot's toe segment because
Pinocchio roots a model at the URDF's root link: support toe -> heel -> shin -> thigh -> trunk ->
swing thigh -> shin -> heel -> toe. Every joint is revolute about +y (x forward, z up), so a
positive angle pitches the child forward relative to its parent; all angles zero is the upright
posture with both feet flat. Each link's frame sits at the joint to its parent (the support toe's
at its metatarsal joint M). Point frames K, A, M, B of each foot, the hip and the trunk's top are
fixed joints to massless links, which Pinocchio turns into frames.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from biped9.disk_cache import cached_on_disk
from biped9.errors import UnknownNameError
from biped9.model.foot import FootGeometry, foot_geometry
from biped9.model.parameters import SIDES, RobotParameters

if TYPE_CHECKING:  # yourdfpy (and trimesh) take seconds to import: only to build a URDF
    import yourdfpy

#: Joint names in the order of the chain from the support toe: the paper's q1..q8.
JOINT_KINDS = ("mtp", "ankle", "knee", "hip")
#: Half the visual distance between the legs along y [m]; the model itself is planar.
LEG_VISUAL_OFFSET = 0.11
_LIMB_WIDTH = 0.07
SIDE_COLORS = {
    "left": (0.85, 0.33, 0.10, 1.0),
    "right": (0.00, 0.45, 0.74, 1.0),
    "trunk": (0.5, 0.5, 0.5, 1.0),
}


def other_side(side: str) -> str:
    """The other leg: "left" <-> "right"."""
    check_side(side)
    return "right" if side == "left" else "left"


def check_side(side: str) -> None:
    """Raise `UnknownNameError` unless ``side`` is "left" or "right"."""
    if side not in SIDES:
        raise UnknownNameError("side", side, SIDES)


def joint_names(support: str) -> tuple[str, ...]:
    """The eight joint names in chain order for a model rooted at ``support`` (paper q1..q8)."""
    swing = other_side(support)
    return tuple(f"{support}_{k}" for k in JOINT_KINDS) + tuple(
        f"{swing}_{k}" for k in reversed(JOINT_KINDS)
    )


@dataclass(frozen=True)
class LinkSpec:
    """A link of the chain in its own frame: where its child joint is, its c.o.g. and points.

    Attributes:
        name: the link (see `LINK_NAMES`).
        child_joint_xz: (2,) the joint to the next link of the chain, in this link's frame [m].
        com_xz: (2,) the c.o.g. [m].
        points: the named points on the link (K, A, M, B, hip, top), each (2,) [m].
        visual_segments: the bars drawn for the link, as (start, end) pairs [m].
        side: "left", "right" or "trunk".
    """

    name: str
    child_joint_xz: np.ndarray
    com_xz: np.ndarray
    points: dict[str, np.ndarray]
    visual_segments: tuple[tuple[np.ndarray, np.ndarray], ...]
    side: str


def _xyz(xz: np.ndarray, y: float = 0.0) -> np.ndarray:
    return np.array([xz[0], y, xz[1]])


def link_chain(params: RobotParameters, support: str) -> list[LinkSpec]:
    """The nine links in chain order from the ``support`` toe, each in its own frame.

    The one description of the chain's geometry: the URDF and the MJCF are both written from it.
    """
    swing = other_side(support)
    s_foot, w_foot = foot_geometry(params, support), foot_geometry(params, swing)
    up = np.array([0.0, 1.0])
    link = params.link
    zero = np.zeros(2)
    specs = [
        _toe(support, s_foot),
        LinkSpec(
            f"{support}_heel",
            s_foot.K,
            s_foot.heel_com,
            {"K": s_foot.K, "A": s_foot.A},
            ((s_foot.K, s_foot.A), (s_foot.A, zero), (zero, s_foot.K)),
            support,
        ),
    ]
    for kind in ("shin", "thigh"):
        p = link(f"{support}_{kind}")
        specs.append(
            LinkSpec(
                f"{support}_{kind}",
                p.length * up,
                p.com * up,
                {},
                ((zero, p.length * up),),
                support,
            )
        )
    trunk = link("trunk")
    specs.append(
        LinkSpec(
            "trunk",
            zero,
            trunk.com * up,
            {"hip": zero, "top": trunk.length * up},
            ((zero, trunk.length * up),),
            "trunk",
        )
    )
    for kind in ("thigh", "shin"):
        p = link(f"{swing}_{kind}")
        end = -p.length * up
        specs.append(LinkSpec(f"{swing}_{kind}", end, end + p.com * up, {}, ((zero, end),), swing))
    K = w_foot.K
    specs.append(
        LinkSpec(
            f"{swing}_heel",
            -K,
            w_foot.heel_com - K,
            {"K": zero, "A": w_foot.A - K},
            ((zero, w_foot.A - K), (w_foot.A - K, -K), (-K, zero)),
            swing,
        )
    )
    specs.append(_toe(swing, w_foot))
    return specs


def _toe(side: str, foot: FootGeometry) -> LinkSpec:
    """``side``'s toe, in its frame at M: the same link at either end of the chain.

    The support toe is the chain's root and the swing toe its last link; both frames sit on
    the metatarsal joint M, so the toe reads the same from either side of it.
    """
    zero = np.zeros(2)
    return LinkSpec(
        f"{side}_toe", zero, foot.toe_com, {"M": zero, "B": foot.B}, ((zero, foot.B),), side
    )


def _origin(xz: np.ndarray, pitch: float = 0.0) -> np.ndarray:
    c, s = np.cos(pitch), np.sin(pitch)
    T = np.eye(4)
    T[:3, :3] = [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
    T[:3, 3] = _xyz(xz)
    return T


def _bar(start: np.ndarray, end: np.ndarray, y: float, color: yourdfpy.Material) -> yourdfpy.Visual:
    """A box from ``start`` to ``end`` in the x-z plane, as visual geometry."""
    import yourdfpy

    delta = end - start
    length = float(np.hypot(*delta))
    pitch = float(np.arctan2(delta[0], delta[1]))  # rotation taking +z onto the bar
    origin = _origin((start + end) / 2.0, pitch)
    origin[1, 3] = y
    width = _LIMB_WIDTH if length > 0.2 else 0.02
    geometry = yourdfpy.Geometry(box=yourdfpy.Box(size=np.array([width, width, max(length, 1e-3)])))
    return yourdfpy.Visual(origin=origin, geometry=geometry, material=color)


def build_urdf(params: RobotParameters, support: str) -> yourdfpy.URDF:
    """The URDF of ``params`` rooted at the ``support`` foot's toe segment.

    Args:
        params: the robot.
        support: "left" or "right", the foot whose toe segment is the root link.

    Returns:
        a yourdfpy URDF (without a scene graph; write it with `urdf_xml`).
    """
    import yourdfpy

    check_side(support)
    specs = link_chain(params, support)
    materials = {
        name: yourdfpy.Material(name=name, color=yourdfpy.Color(np.array(rgba)))
        for name, rgba in SIDE_COLORS.items()
    }
    y_of = {"left": LEG_VISUAL_OFFSET, "right": -LEG_VISUAL_OFFSET, "trunk": 0.0}
    links, joints = [], []
    names = joint_names(support)
    for i, spec in enumerate(specs):
        p = params.link(spec.name)
        inertial = yourdfpy.Inertial(
            origin=_origin(spec.com_xz), mass=p.mass, inertia=np.eye(3) * p.inertia
        )
        visuals = [
            _bar(a, b, y_of[spec.side], materials[spec.side]) for a, b in spec.visual_segments
        ]
        links.append(yourdfpy.Link(name=spec.name, inertial=inertial, visuals=visuals))
        for point, xz in spec.points.items():
            prefix = "" if spec.side == "trunk" else f"{spec.side}_"
            frame = f"{prefix}{point}" if spec.side != "trunk" else f"trunk_{point}"
            links.append(yourdfpy.Link(name=frame))
            joints.append(
                yourdfpy.Joint(
                    name=f"{frame}_fixed",
                    type="fixed",
                    parent=spec.name,
                    child=frame,
                    origin=_origin(xz),
                )
            )
        if i < len(names):
            joints.append(
                yourdfpy.Joint(
                    name=names[i],
                    type="revolute",
                    parent=spec.name,
                    child=specs[i + 1].name,
                    origin=_origin(spec.child_joint_xz),
                    axis=np.array([0.0, 1.0, 0.0]),
                    limit=yourdfpy.Limit(effort=5000.0, velocity=100.0, lower=-np.pi, upper=np.pi),
                )
            )
    robot = yourdfpy.Robot(
        name=f"biped9_{support}_support",
        links=links,
        joints=joints,
        materials=list(materials.values()),
    )
    return yourdfpy.URDF(robot=robot, build_scene_graph=False, load_meshes=False)


def urdf_xml(params: RobotParameters, support: str) -> str:
    """The URDF of ``params`` rooted at ``support`` as an XML string (see `build_urdf`).

    Kept on disk (`biped9.disk_cache`): a warm start does not import yourdfpy.
    """
    check_side(support)
    return cached_on_disk("urdf", (repr(params), support), lambda: _xml(params, support), str)


def _xml(params: RobotParameters, support: str) -> str:
    from lxml import etree

    tree = build_urdf(params, support).write_xml()
    return etree.tostring(tree, pretty_print=True, xml_declaration=True, encoding="utf-8").decode()


def urdf_filename(support: str) -> str:
    """The file name of the URDF rooted at ``support``: ``biped9_left_support.urdf``."""
    check_side(support)
    return f"biped9_{support}_support.urdf"


def write_urdfs(params: RobotParameters, out_dir: str | Path) -> list[Path]:
    """Write both URDFs (rooted at the left and at the right foot) into ``out_dir``.

    Returns:
        the paths written.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    texts = {support: urdf_xml(params, support) for support in SIDES}  # all built before writing
    paths = []
    for support, text in texts.items():
        path = out / urdf_filename(support)
        path.write_text(text)
        paths.append(path)
    return paths
