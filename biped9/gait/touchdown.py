"""The touchdown pose, solved rather than guessed (Section 2, conditions 1, 2, 4, 6).

At touchdown the trunk is upright, the support leg straight with its ankle at 90 deg and its
heel raised by the kick angle phi about the metatarsal joint M, and the swing leg holds
qrs5 = qrs6 (27 deg) with the foot parallel to the ground, so its shin is vertical. phi is the
angle that puts the swing foot's sole on the ground: about 19.9 deg for Table I, and the paper's
support foot joint then goes from 110 deg to about 130 deg.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biped9.errors import Biped9Error
from biped9.gait.pattern import GaitPattern
from biped9.hybrid.contacts import sole_height
from biped9.hybrid.integrator import brentq
from biped9.model.robot import Robot
from biped9.model.urdf import other_side


@dataclass(frozen=True)
class TouchdownPose:
    """The pose at the end of a step, in the chain rooted at the support foot.

    Attributes:
        kick_angle: phi, the support heel's rise about M [rad].
        joints: (8,) joint angles j [rad].
        step_length: horizontal distance from the support M to the swing M [m].
    """

    kick_angle: float
    joints: np.ndarray
    step_length: float


def touchdown_joints(kick_angle: float, pattern: GaitPattern) -> np.ndarray:
    """(8,) joints of the touchdown pose for a kick angle phi (trunk upright, swing shin vertical).

    Joints in chain order (support mtp, ankle, knee, hip, swing hip, knee, ankle, mtp); the swing
    hip flexion is a negative pitch of the thigh, the knee flexion a positive pitch of the shin.
    """
    hip, knee = pattern.swing_hip_touchdown, pattern.swing_knee_touchdown
    return np.array([kick_angle, 0.0, 0.0, -kick_angle, -hip, knee, hip - knee, 0.0])


def solve_touchdown(robot: Robot, pattern: GaitPattern, support: str = "left") -> TouchdownPose:
    """Solve the kick angle that puts the swing foot on the ground.

    Raises:
        Biped9Error: if no kick angle in (0, 60 deg) puts the swing sole on the ground.
    """
    kick = robot.model(support, "kick")
    swing = other_side(support)

    def sole(phi: float) -> float:
        return sole_height(kick, touchdown_joints(phi, pattern), swing)

    upper = np.radians(60.0)
    if sole(0.0) < 0.0 or sole(upper) > 0.0:
        raise Biped9Error(
            "no kick angle in (0, 60 deg) puts the swing foot on the ground with swing hip "
            f"{pattern.swing_hip_touchdown} rad and knee {pattern.swing_knee_touchdown} rad"
        )
    phi = brentq(sole, 0.0, upper, xtol=1e-12)
    j = touchdown_joints(phi, pattern)
    step = kick.frame_position(j, f"{swing}_M")[0] - kick.frame_position(j, f"{support}_M")[0]
    return TouchdownPose(kick_angle=float(phi), joints=j, step_length=float(step))
