"""biped9: the nine-link planar biped of Tzafestas, Krikochoritis and Tzafestas (1997).

Its model (Table I, a URDF, Pinocchio dynamics), its hybrid walking with impacts and its robust
sliding-mode controller under parameter uncertainty.
"""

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

__all__ = [
    "PAPER_ERRORS",
    "Biped9Error",
    "ParameterError",
    "ParameterErrors",
    "Robot",
    "RobotParameters",
    "ShapeError",
    "UncertaintyModel",
    "UnknownNameError",
    "draw_parameters",
    "load_parameters",
    "nominal_parameters",
    "save_parameters",
]
__version__ = "0.1.0"
