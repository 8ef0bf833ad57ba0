"""biped9: the nine-link planar biped of Tzafestas, Krikochoritis and Tzafestas (1997).

Its model (Table I, a URDF, Pinocchio dynamics), its hybrid walking with impacts and its robust
sliding-mode controller under parameter uncertainty.

Example:
    >>> from biped9 import WalkConfig, walk
    >>> result = walk(WalkConfig(steps=1))  # doctest: +SKIP
    >>> result.metrics.status  # doctest: +SKIP
    'ok'
"""

__version__ = "0.1.0"

from biped9.control.settings import ControllerSettings
from biped9.errors import Biped9Error, ParameterError, ShapeError, UnknownNameError
from biped9.model import (
    PAPER_ERRORS,
    ParameterErrors,
    Robot,
    RobotParameters,
    UncertaintyModel,
    draw_parameters,
    load_parameters,
    nominal_parameters,
    save_parameters,
)
from biped9.sim.config import WalkConfig
from biped9.sim.simulator import WalkResult, walk, walking_reference

__all__ = [
    "PAPER_ERRORS",
    "Biped9Error",
    "ControllerSettings",
    "ParameterError",
    "ParameterErrors",
    "Robot",
    "RobotParameters",
    "ShapeError",
    "UncertaintyModel",
    "UnknownNameError",
    "WalkConfig",
    "WalkResult",
    "draw_parameters",
    "load_parameters",
    "nominal_parameters",
    "save_parameters",
    "walk",
    "walking_reference",
]
