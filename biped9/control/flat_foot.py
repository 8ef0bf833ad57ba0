"""The support metatarsal's torque while the foot is flat: how the sole's load is shared.

In foot flat the controllers drive seven joints; the paper's model locks the support metatarsal
(the ground holds it). A real flat foot rests on its heel A, its metatarsal joint M and its toe
tip B, and the metatarsal torque tau_1 decides how the load is shared between them: the motion
of the rest of the robot is the same for every tau_1 as long as all three points stay loaded.
With tau_1 = 0 the toe would carry only its own weight, so the heel would rise as soon as the
centre of pressure passed M; the references keep it up to 77 mm ahead of M before the kick.

`FlatFootSharing` aims at the sharing whose smallest load is largest (the widest margin against
the foot rolling): with the sole's total force F_z and centre of pressure x_p (from M), the loads
(f_A, f_M, f_B) satisfy f_A + f_M + f_B = F_z and x_A f_A + x_B f_B = x_p F_z, and

    f_B = max(F_z (2 x_p - x_A) / (2 x_B - x_A),  F_z (x_p - x_A) / (x_B - 2 x_A)),
    f_A = (x_p F_z - x_B f_B) / x_A,   f_M = F_z - f_A - f_B.

The heel's load answers tau_1 through the joint's balance, tau_1 + (dz_A/dq_1) f_A = tau_lock,
where tau_lock is the torque that would hold the joint with the heel unloaded; so the sole's load
sensors (the paper's Section 4: "by measuring the forces between the sole of the supporting leg
and the ground") give both the target (from the measured total) and the correction:

    tau_1(k) = tau_1(k-1) + (dz_A/dq_1) (f_A,measured - f_A,target).

It needs no model of the robot, only the nominal foot geometry, so it holds on any robot and in
double support, where the sole carries only part of the weight. The first tick of a flat foot,
with nothing measured yet, and a foot not flat on the ground (landing on its toe) get tau_1 = 0,
the paper's free joint: the heel and M then share the load while the centre of pressure is
behind M, where it is when a foot lands and when the robot stands. With the contact filter on,
this tau_1 is what the filter starts from: it moves it where the heel or the toe would lose its
load (`biped9.control.contact_filter`), and the integrator goes on from the applied value.
"""

from __future__ import annotations

import numpy as np

from biped9.model.parameters import SIDES
from biped9.model.robot import Robot


def max_min_loads(F_z: float, cop: float, x_A: float, x_B: float) -> np.ndarray:
    """Loads (f_A, f_M, f_B) [N] on A, M, B whose smallest is largest (module doc).

    For a total F_z [N] at the centre of pressure ``cop`` [m], with the points at x_A < 0 (A),
    0 (M) and x_B > 0 (B) from M.

    Outside [x_A, x_B] (or with F_z <= 0) some load is negative: no sharing can hold the foot.
    """
    f_A, f_B = _heel_and_toe_loads(F_z, cop, x_A, x_B)
    return np.array([f_A, F_z - f_A - f_B, f_B])


def _heel_and_toe_loads(F_z: float, cop: float, x_A: float, x_B: float) -> tuple[float, float]:
    """(f_A, f_B) of `max_min_loads`, as floats (a tick reads f_A alone: no array for it)."""
    f_B = max(F_z * (2 * cop - x_A) / (2 * x_B - x_A), F_z * (cop - x_A) / (x_B - 2 * x_A))
    return (cop * F_z - x_B * f_B) / x_A, f_B


class FlatFootSharing:
    """tau_1 of the flat support foot (module doc); call `reset` when a step starts.

    Args:
        nominal: the controller's (nominal) robot, for its foot geometry.
    """

    def __init__(self, nominal: Robot) -> None:
        self._x = {
            side: (float(nominal.foot(side).A[0]), float(nominal.foot(side).B[0])) for side in SIDES
        }
        self._last = 0.0

    def reset(self) -> None:
        """Start again from tau_1 = 0."""
        self._last = 0.0

    def applied(self, tau_1: float) -> None:
        """The tau_1 that was applied instead (the contact filter moved it): go on from it."""
        self._last = tau_1

    def torque(self, support: str, measured: np.ndarray | None) -> float:
        """tau_1 [N m] from the sole's loads.

        Args:
            support: the support foot.
            measured: (3,) the sole's loads (f_A, f_M, f_B) [N] under the last tick's torques,
                or None when the sole was not flat on the ground then.
        """
        if measured is None:
            self._last = 0.0
            return 0.0
        f_A, f_M, f_B = measured.tolist()  # three numbers: Python floats cost less than arrays
        total = f_A + f_M + f_B
        if total <= 0.0:
            self._last = 0.0
            return 0.0
        x_A, x_B = self._x[support]
        cop = (x_A * f_A + x_B * f_B) / total
        target_A, _ = _heel_and_toe_loads(total, cop, x_A, x_B)
        # dz_A / dq_1 = -x_A for a rotation of the heel about M (+y pitches it forward)
        self._last -= x_A * (f_A - target_A)
        return self._last
