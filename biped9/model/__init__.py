"""The robot model: parameters (Table I), URDFs, Pinocchio models per support and phase."""

from biped9.model.coordinates import (
    air_state,
    joints_from_paper,
    joints_from_phase_q,
    paper_from_joints,
    phase_q,
    swap_support,
)
from biped9.model.foot import FootGeometry, foot_geometry
from biped9.model.parameters import (
    LINK_FIELDS,
    LINK_NAMES,
    SIDES,
    HeelShape,
    LinkParameters,
    PaperCoordinates,
    RobotParameters,
    load_parameters,
    nominal_parameters,
    save_parameters,
    validate,
)
from biped9.model.perturb import SYMMETRIC_LINKS, draw_factors, draw_parameters, scale_parameters
from biped9.model.phase_model import PHASES, PhaseModel, RigidBodyDynamics
from biped9.model.robot import Robot
from biped9.model.uncertainty import DRAWS, PAPER_ERRORS, ParameterErrors, UncertaintyModel
from biped9.model.urdf import build_urdf, joint_names, other_side, urdf_xml, write_urdfs

__all__ = [
    "DRAWS",
    "LINK_FIELDS",
    "LINK_NAMES",
    "PAPER_ERRORS",
    "PHASES",
    "SIDES",
    "SYMMETRIC_LINKS",
    "FootGeometry",
    "HeelShape",
    "LinkParameters",
    "PaperCoordinates",
    "ParameterErrors",
    "PhaseModel",
    "RigidBodyDynamics",
    "Robot",
    "RobotParameters",
    "UncertaintyModel",
    "air_state",
    "build_urdf",
    "draw_factors",
    "draw_parameters",
    "foot_geometry",
    "joint_names",
    "joints_from_paper",
    "joints_from_phase_q",
    "load_parameters",
    "nominal_parameters",
    "other_side",
    "paper_from_joints",
    "phase_q",
    "save_parameters",
    "scale_parameters",
    "swap_support",
    "urdf_xml",
    "validate",
    "write_urdfs",
]
