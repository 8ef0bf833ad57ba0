"""The two-segment foot: the heel triangle K-A-M and the toe segment M-B (paper, Figure 5).

Our reading of the lost Figure 5 (documented in docs/model.md): the heel is a rigid triangle
with the ankle K, the heel contact point A and the metatarsal joint M, A and M on the sole line,
interior angles alpha at A and delta at M, and |KM| = L_heel. The toe segment runs along the sole
from M to the tip B. The heel's c.o.g. lies above the sole, d from M and d' from A in the
parameter file; its direction from M is kept when a perturbation changes d or the lengths.

All points are in the sagittal plane as (x, z), x forward along the sole, z up, with M at the
origin (the frame of the heel link when the foot is the support and the foot is flat).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from biped9.model.parameters import RobotParameters, heel_side_am


@dataclass(frozen=True)
class FootGeometry:
    """The points of one foot, in a frame at M with x along the sole, z up [m].

    Attributes:
        K: ankle joint.
        A: heel contact point (rear end of the sole).
        M: metatarsal joint (origin).
        B: toe tip (front end of the sole).
        heel_com: the heel segment's c.o.g.
        toe_com: the toe segment's c.o.g.
    """

    K: np.ndarray
    A: np.ndarray
    M: np.ndarray
    B: np.ndarray
    heel_com: np.ndarray
    toe_com: np.ndarray

    @property
    def length(self) -> float:
        """Sole length |AB| [m]."""
        return float(self.B[0] - self.A[0])

    @property
    def ankle_height(self) -> float:
        """Height of K above the sole [m]."""
        return float(self.K[1])


def foot_geometry(params: RobotParameters, side: str) -> FootGeometry:
    """The foot of ``side`` ("left" or "right") from the heel shape and that side's links.

    The triangle follows from the law of sines: |KA| = |KM| sin(delta)/sin(alpha),
    |AM| = |KM| sin(alpha + delta)/sin(alpha).

    """
    heel = params.link(f"{side}_heel")
    toe = params.link(f"{side}_toe")
    shape = params.heel
    km = heel.length
    am = heel_side_am(shape.alpha, shape.delta, km)
    K = np.array([-km * math.cos(shape.delta), km * math.sin(shape.delta)])
    A = np.array([-am, 0.0])
    # The c.o.g. lies d from M in the direction fixed on load (angle com_angle above M->A).
    beta = shape.com_angle
    heel_com = heel.com * np.array([-math.cos(beta), math.sin(beta)])
    return FootGeometry(
        K=K,
        A=A,
        M=np.zeros(2),
        B=np.array([toe.length, 0.0]),
        heel_com=heel_com,
        toe_com=np.array([toe.com, 0.0]),
    )
