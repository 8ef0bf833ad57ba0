"""A robot: its parameters, its two URDFs and its six Pinocchio models (2 supports x 3 phases)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin

from biped9.model.foot import FootGeometry, foot_geometry
from biped9.model.parameters import SIDES, RobotParameters, load_parameters, nominal_parameters
from biped9.model.phase_model import PhaseModel, check_phase
from biped9.model.urdf import check_side, joint_names, urdf_xml


def _air_model(urdf: str) -> pin.Model:
    """The tree of ``urdf`` on a floating root in the sagittal plane: x, z, then pitch about y.

    The root is a chain of three joints (``root_x``, ``root_z``: prismatic, massless bodies;
    ``root_pitch``: revolute, carrying the support toe), not a ``JointModelComposite``: with the
    composite root, Pinocchio 4.1.0's ``computeCoriolisMatrix`` is wrong (C v + G differs from
    the RNEA by hundreds of N m, and D' - 2C is not skew), while D, the RNEA and the ABA agree.
    (Pinocchio's JointModelPlanar moves in x-y about z, the wrong plane for x forward, z up.)
    """
    base = pin.Model()
    joint_x = base.addJoint(0, pin.JointModelPX(), pin.SE3.Identity(), "root_x")
    joint_z = base.addJoint(joint_x, pin.JointModelPZ(), pin.SE3.Identity(), "root_z")
    frame = base.addFrame(pin.Frame("root_xz", joint_z, pin.SE3.Identity(), pin.FrameType.OP_FRAME))
    tree = pin.buildModelFromXML(urdf, pin.JointModelRY(), "root_pitch")
    return pin.appendModel(base, tree, frame, pin.SE3.Identity())


class Robot:
    """The nine-link biped with given parameters, and its models, built on first use.

    Args:
        params: the robot's parameters (default: the paper's Table I).

    Example:
        >>> robot = Robot()
        >>> kick = robot.model("left", "kick")
        >>> kick.mass_matrix(np.zeros(8)).shape
        (8, 8)
    """

    def __init__(self, params: RobotParameters | None = None) -> None:
        self.params = params if params is not None else nominal_parameters()
        self._urdf: dict[str, str] = {}
        self._models: dict[tuple[str, str], PhaseModel] = {}

    @classmethod
    def from_file(cls, path: str | Path) -> Robot:
        """A robot from a TOML parameter file (layout of ``biped9/data/table1.toml``)."""
        return cls(load_parameters(path))

    def urdf(self, support: str) -> str:
        """The URDF (XML) rooted at the ``support`` foot's toe segment."""
        check_side(support)
        if support not in self._urdf:
            self._urdf[support] = urdf_xml(self.params, support)
        return self._urdf[support]

    def foot(self, side: str) -> FootGeometry:
        """The geometry (K, A, M, B, c.o.g.s) of the ``side`` foot."""
        check_side(side)
        return foot_geometry(self.params, side)

    def model(self, support: str, phase: str) -> PhaseModel:
        """The Pinocchio model rooted at ``support`` for ``phase``.

        Args:
            support: "left" or "right".
            phase: "kick" (support toe fixed, 8 joints), "foot_flat" (support foot fixed, its
                metatarsal joint locked, 7 joints) or "air" (planar floating root at the support
                toe's M, 11 dof: the paper's D_a with x_T, y_T).

        Raises:
            UnknownNameError: for an unknown support or phase.
        """
        check_side(support)
        check_phase(phase)
        key = (support, phase)
        if key not in self._models:
            self._models[key] = self._build(support, phase)
        return self._models[key]

    def _build(self, support: str, phase: str) -> PhaseModel:
        names = joint_names(support)
        if phase == "air":
            model = _air_model(self.urdf(support))
        else:
            model = pin.buildModelFromXML(self.urdf(support))
            if phase == "foot_flat":
                # locked joint: the ground holds the metatarsal while the foot is flat
                mtp = model.getJointId(names[0])
                model = pin.buildReducedModel(model, [mtp], np.zeros(model.nq))
                names = names[1:]
        return PhaseModel(support, phase, model, model.createData(), names)

    @property
    def total_mass(self) -> float:
        """Total mass [kg] (Table I: 75.76 kg)."""
        return self.params.total_mass

    def all_models(self) -> list[PhaseModel]:
        """Every (support, phase) model, built if needed."""
        return [self.model(s, p) for s in SIDES for p in ("foot_flat", "kick", "air")]
