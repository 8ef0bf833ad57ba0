"""biped9: the nine-link planar biped of Tzafestas, Krikochoritis and Tzafestas (1997).

Its model (Table I, a URDF, Pinocchio dynamics), its hybrid walking with impacts and its robust
sliding-mode controller under parameter uncertainty.
"""

from biped9.errors import Biped9Error, ParameterError, ShapeError, UnknownNameError
from biped9.model import Robot, RobotParameters, load_parameters, nominal_parameters

__all__ = [
    "Biped9Error",
    "ParameterError",
    "Robot",
    "RobotParameters",
    "ShapeError",
    "UnknownNameError",
    "load_parameters",
    "nominal_parameters",
]
__version__ = "0.1.0"
