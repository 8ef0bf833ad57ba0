"""What the animation draws, in the robot's own terms: the links' boxes and where they are.

The geometry is the URDF's visual geometry (boxes with materials "left", "right", "trunk", the
legs offset along y so both stay visible in a side view), read with yourdfpy from
``robot.urdf("left")``; the links' world poses come from the left-rooted air model (Pinocchio),
whose configurations are the trajectory's ``q_world``. No meshcat here: this module is plain
numpy and can be tested without a viewer.
"""

from __future__ import annotations

import io
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import yourdfpy

from biped9.model.robot import Robot

#: The model whose configurations the trajectories hold.
ROOT_SIDE = "left"
#: The feet's contact points marked on the support foot: heel point A and toe tip B.
CONTACT_POINTS = ("A", "B")


@dataclass(frozen=True)
class BoxVisual:
    """One box of a link's visual geometry.

    Attributes:
        link: the link (body) it is attached to.
        T_link_box: (4, 4) the box's pose in the link's frame (its centre; the long side is z).
        size: (3,) edge lengths along the box's x, y, z [m].
        material: the URDF material's name ("left", "right", "trunk").
        rgba: (4,) the material's colour, components in [0, 1].
    """

    link: str
    T_link_box: np.ndarray
    size: np.ndarray
    material: str
    rgba: np.ndarray


@dataclass(frozen=True)
class PointOnLink:
    """A named point of the robot, fixed on a link.

    Attributes:
        name: the frame's name ("left_A").
        link: the link carrying it ("left_heel").
        p_in_link: (3,) its position in the link's frame [m].
    """

    name: str
    link: str
    p_in_link: np.ndarray


class RobotScene:
    """The robot's visual geometry and the links' world poses along a trajectory.

    Args:
        robot: the robot (its parameters give the geometry).

    Attributes:
        links: the links with visual geometry, in chain order from the left toe.
        boxes: every box of the visual geometry.
        materials: material name -> (4,) rgba.
    """

    def __init__(self, robot: Robot) -> None:
        self._air = robot.model(ROOT_SIDE, "air")
        urdf = yourdfpy.URDF.load(
            io.BytesIO(robot.urdf(ROOT_SIDE).encode()), build_scene_graph=False, load_meshes=False
        )
        self.materials: dict[str, np.ndarray] = {
            m.name: np.asarray(m.color.rgba, dtype=float)
            for m in urdf.robot.materials
            if m.color is not None
        }
        boxes: list[BoxVisual] = []
        for link in urdf.robot.links:
            for visual in link.visuals:
                if visual.geometry.box is None:  # the generator makes boxes only
                    continue
                name = visual.material.name if visual.material is not None else ""
                rgba = self.materials.get(name, np.array([0.5, 0.5, 0.5, 1.0]))
                boxes.append(
                    BoxVisual(
                        link=link.name,
                        T_link_box=np.asarray(visual.origin, dtype=float),
                        size=np.asarray(visual.geometry.box.size, dtype=float),
                        material=name,
                        rgba=rgba,
                    )
                )
        self.boxes: tuple[BoxVisual, ...] = tuple(boxes)
        self.links: tuple[str, ...] = tuple(dict.fromkeys(b.link for b in boxes))
        self._link_frame = {link: self._air.frame_id(link) for link in self.links}

    @property
    def nq(self) -> int:
        """Configuration size of the air model (11)."""
        return self._air.nq

    def link_poses(self, q_world: np.ndarray) -> dict[str, np.ndarray]:
        """World poses of the links with visual geometry.

        Args:
            q_world: (F, nq) configurations of the left-rooted air model.

        Returns:
            link name -> (F, 4, 4) homogeneous transforms T_world_link.
        """
        model, data = self._air.model, self._air.data
        poses = {link: np.empty((len(q_world), 4, 4)) for link in self.links}
        for k, q in enumerate(q_world):
            pin.framesForwardKinematics(model, data, q)
            for link, fid in self._link_frame.items():
                poses[link][k] = data.oMf[fid].homogeneous
        return poses

    def frame_positions(self, q_world: np.ndarray, name: str) -> np.ndarray:
        """World positions of frame ``name`` (any frame of the air model, e.g. "trunk_hip").

        Args:
            q_world: (F, nq) configurations.
            name: the frame.

        Returns:
            (F, 3) positions [m] (y = 0: the model is planar).

        Raises:
            UnknownNameError: for a frame the model does not have.
        """
        model, data = self._air.model, self._air.data
        fid = self._air.frame_id(name)
        out = np.empty((len(q_world), 3))
        for k, q in enumerate(q_world):
            pin.framesForwardKinematics(model, data, q)
            out[k] = data.oMf[fid].translation
        return out

    def point_on_link(self, name: str, link: str) -> PointOnLink:
        """Where frame ``name`` sits in ``link``'s frame.

        Exact for a point rigidly attached to the link, and for a point on the axis of the joint
        between them (the metatarsal joint M seen from the heel); computed in the upright pose.
        """
        q0 = np.zeros(self.nq)
        model, data = self._air.model, self._air.data
        pin.framesForwardKinematics(model, data, q0)
        T_world_link = data.oMf[self._air.frame_id(link)]
        p_world = data.oMf[self._air.frame_id(name)].translation
        return PointOnLink(name, link, T_world_link.actInv(p_world))

    def sole(self, side: str) -> tuple[PointOnLink, ...]:
        """The sole of the ``side`` foot: A, M on the heel, then M, B on the toe segment."""
        heel, toe = f"{side}_heel", f"{side}_toe"
        return (
            self.point_on_link(f"{side}_A", heel),
            self.point_on_link(f"{side}_M", heel),
            self.point_on_link(f"{side}_M", toe),
            self.point_on_link(f"{side}_B", toe),
        )

    def contact_points(self, side: str) -> tuple[PointOnLink, ...]:
        """The contact points A (on the heel) and B (on the toe segment) of the ``side`` foot."""
        return (
            self.point_on_link(f"{side}_A", f"{side}_heel"),
            self.point_on_link(f"{side}_B", f"{side}_toe"),
        )

    def lowest_visual_z(self) -> float:
        """The lowest point of the visual geometry in the upright pose q = 0 [m].

        Below zero: the sole bars are centred on the sole line.
        """
        poses = self.link_poses(np.zeros((1, self.nq)))
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        lowest = np.inf
        for box in self.boxes:
            T = poses[box.link][0] @ box.T_link_box
            z = T[2, 3] + (corners * box.size / 2) @ T[2, :3]
            lowest = min(lowest, float(z.min()))
        return lowest

    def leg_offset_y(self, side: str) -> float:
        """The y offset of the ``side`` leg's visual geometry [m] (the model itself is at y=0)."""
        ys = [b.T_link_box[1, 3] for b in self.boxes if b.link.startswith(f"{side}_")]
        return float(np.mean(ys)) if ys else 0.0
