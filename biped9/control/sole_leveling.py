"""The swing foot kept parallel to the ground (the paper's Section 2, condition 4), measured.

The references keep the swing sole level: its heel segment (A to M) and its toe segment (M to
B) at zero pitch. Tracked in joint space, the light swing foot is where the sliding-mode
controller's boundary layer leaves its largest steady error: inside the layer the feedback gain
on joint i is about lambda^2 D^_ii, so a model error of a few tenths of a newton metre on the
foot holds the swing ankle and metatarsal about 0.01 rad off their references, and the sole
lands 2 to 3 mm lower at one end. A foot that lands on one point is stopped there while the leg
keeps moving forward at 0.8 m/s, and the light heel segment spins about that point (30 rad/s
in the exact plastic impact) until the rest of the sole slaps down: a cascade of impacts that
the nominal robot, landing flat, never meets.

The sole's pitch relative to the support toe (which lies on the ground, whether the support
foot is flat or kicking) is the sum of the joint angles plus constants of the foot's shape: it
does not depend on the link lengths, masses or inertias. So the nominal model measures it
exactly from the measured joint angles on any robot, and `SoleLeveling` adds integral action on
it: the swing ankle's and metatarsal's references move until the measured pitches equal the
reference's,

    o' = -k_i G^-1 (p(j) - p(j_ref)),   G = dp/d(j_ankle, j_mtp) of the swing foot,

where p = (pitch of A->M, pitch of M->B). The offset o starts at zero each step, integrates
only while the swing foot is off the ground, and is held when it lands; the controller tracks
j_ref + o with rate j_ref' + o'. Nothing of the true robot is used.
"""

from __future__ import annotations

import math

import numpy as np

from biped9.model.parameters import SIDES
from biped9.model.phase_model import PhaseModel
from biped9.model.robot import Robot
from biped9.model.urdf import other_side

#: The integral gain k_i [1/s]: a 50 ms time constant, far below the tracking bandwidth
#: (lambda = 100 rad/s), so the outer loop does not disturb the inner one.
LEVELING_GAIN = 20.0
#: The swing ankle's and metatarsal's indices in the 8-joint chain (support mtp ... swing mtp).
SWING_FOOT_JOINTS = (6, 7)
#: The frames of each sole's heel A, metatarsal joint M and toe tip B, heel first.
_SOLE_POINTS = {side: (f"{side}_A", f"{side}_M", f"{side}_B") for side in SIDES}


def sole_pitches(robot: Robot, support: str, j: np.ndarray) -> np.ndarray:
    """Pitches [rad] of the swing sole's heel (A to M) and toe (M to B) segments, (2,).

    Relative to the support toe segment (the kick model's root), at the joint angles j (8,);
    positive raises the segment's front end.
    """
    return np.array(_pitches(robot.model(support, "kick"), _SOLE_POINTS[other_side(support)], j))


def _pitches(
    kick: PhaseModel, swing_points: tuple[str, str, str], j: np.ndarray
) -> tuple[float, float]:
    """`sole_pitches` in the support's kick model, of the swing sole's A, M, B frames.

    On Python floats: for six numbers, arrays cost more than the arithmetic. ``math.atan2`` is
    the C library's ``atan2``, which is what ``np.arctan2`` computed here before (x86-64 without
    AVX-512); where numpy has an AVX-512 ``arctan2`` loop, the two may differ in the last bit.
    """
    (x_A, z_A), (x_M, z_M), (x_B, z_B) = kick.frame_points(j, swing_points)
    return math.atan2(z_M - z_A, x_M - x_A), math.atan2(z_B - z_M, x_B - x_M)


class SoleLeveling:
    """Integral action on the swing sole's pitch (module doc); call `reset` when a step starts.

    Args:
        nominal: the controller's (nominal) robot, for its kinematics.
        gain: the integral gain k_i [1/s] (0 turns the leveling off: the paper's references).
    """

    def __init__(self, nominal: Robot, gain: float = LEVELING_GAIN) -> None:
        self.nominal, self.gain = nominal, gain
        self._rate_gain: dict[tuple[str, float], list[list[float]]] = {}
        # what `sole_pitches` looks up, once per support: the kick model and the swing sole
        self._soles = {
            side: (nominal.model(side, "kick"), _SOLE_POINTS[other_side(side)]) for side in SIDES
        }
        self.reset(0.0)

    def reset(self, t: float) -> None:
        """Start a step at time t [s] with no offset."""
        # (heel, toe) as Python floats: for two numbers, arrays cost more than the arithmetic
        self._offset, self._rate, self._t = (0.0, 0.0), (0.0, 0.0), t

    def _inverse_sensitivity(self, support: str, j: np.ndarray) -> np.ndarray:
        """G^-1 (2, 2): a constant matrix of +-1 entries (pitches are sums of joint angles)."""
        G = np.empty((2, 2))
        for col, joint in enumerate(SWING_FOOT_JOINTS):
            step = np.zeros(8)
            step[joint] = 1e-6
            G[:, col] = (
                sole_pitches(self.nominal, support, j + step)
                - sole_pitches(self.nominal, support, j - step)
            ) / 2e-6
        return np.linalg.inv(np.round(G))

    def _rate_per_error(self, support: str, j: np.ndarray) -> list[list[float]]:
        """-k_i G^-1 (2, 2) as rows of Python floats, made once per support and gain."""
        key = (support, self.gain)
        if key not in self._rate_gain:
            self._rate_gain[key] = (-self.gain * self._inverse_sensitivity(support, j)).tolist()
        return self._rate_gain[key]

    def offset(
        self, t: float, support: str, j: np.ndarray, ref_j: np.ndarray, swinging: bool
    ) -> tuple[np.ndarray, np.ndarray]:
        """The offsets (8,) of the reference's angles [rad] and rates [rad/s] at time t [s].

        The offset integrates the rate set at the last call (the torque is held between ticks,
        and so is the offset's rate); then the rate is set from the pitch error now.

        Args:
            t: the time [s] (non-decreasing from `reset`).
            support: the support foot.
            j: (8,) measured joint angles [rad].
            ref_j: (8,) the reference's joint angles without this offset [rad].
            swinging: whether the swing foot is off the ground (otherwise the offset is held).
        """
        dt = t - self._t
        (heel, toe), (heel_rate, toe_rate) = self._offset, self._rate
        self._offset = (heel + heel_rate * dt, toe + toe_rate * dt)
        self._t = t
        self._rate = (0.0, 0.0)
        if swinging and self.gain > 0.0:
            kick, swing_points = self._soles[support]
            (heel, toe), (heel_ref, toe_ref) = (
                _pitches(kick, swing_points, j),
                _pitches(kick, swing_points, ref_j),
            )
            e_heel, e_toe = heel - heel_ref, toe - toe_ref
            # -k_i G^-1 (error) on Python floats: for four products, a fixed order (numpy's
            # matmul hands a (2, 2) product to OpenBLAS, whose kernels are picked per CPU)
            (g_hh, g_ht), (g_th, g_tt) = self._rate_per_error(support, j)
            self._rate = (g_hh * e_heel + g_ht * e_toe, g_th * e_heel + g_tt * e_toe)
        angles, rates = np.zeros(8), np.zeros(8)
        ankle, mtp = SWING_FOOT_JOINTS
        angles[ankle], angles[mtp] = self._offset
        rates[ankle], rates[mtp] = self._rate
        return angles, rates
