"""The start of a step: the start pose fitted to the true robot, and the impact-recovery blend.

A walk starts from the nominal upright pose, which a perturbed robot may not be able to stand
in; and every later step starts from the true robot's post-impact state, which is not the
nominal robot's. Both are met here, before the controller sees the step.
"""

from __future__ import annotations

import functools

import numpy as np

from biped9.gait.curves import Knot, QuinticSpline
from biped9.hybrid.contacts import sole_height
from biped9.hybrid.integrator import brentq
from biped9.model.robot import Robot
from biped9.model.urdf import other_side

#: How long the reference takes to rejoin the nominal one after a step starts [s].
IMPACT_RECOVERY_S = 0.2
#: How far the swing sole is off the ground when the walk starts [m].
START_CLEARANCE_M = 0.001


def standing_pose(robot: Robot, support: str, j: np.ndarray) -> np.ndarray:
    """The start pose on ``robot``: the upright pose with the swing sole `START_CLEARANCE_M` up.

    The walk starts in single support, as the references do. With both soles on the ground and
    both legs straight, how the weight splits between the feet is not determined (the legs carry
    it along their axes with no joint torque), so the first instants would depend on rounding.
    The swing hip and knee flex by (a, 2a) and the ankle by -a (the foot stays flat) until the
    sole clears the ground by `START_CLEARANCE_M`; a shorter swing leg that already clears it is
    left hanging, and one that no bend lifts is left as it is (the walk then reports that the
    robot cannot stand). Returns a copy.
    """
    kick = robot.model(support, "kick")
    swing = other_side(support)

    def bent(a: float) -> np.ndarray:
        pose = j.copy()
        pose[4] -= a
        pose[5] += 2.0 * a
        pose[6] -= a
        return pose

    def clearance(a: float) -> float:
        return sole_height(kick, bent(a), swing) - START_CLEARANCE_M

    if clearance(0.0) >= 0.0 or clearance(1.0) < 0.0:
        return j.copy()
    return bent(float(brentq(clearance, 0.0, 1.0, xtol=1e-12)))


class Recovery:
    """The reference re-based on the measured state after an impact, blended back to nominal.

    After an impact the true robot's rates differ from the nominal robot's (the references'); the
    paper (Section 3.2.4): "to recover the motion from a collision, a special effort should then
    be made by the controller". From the impact on, the reference starts at the measured
    (j, j') and joins the nominal one with quintic blends h0 (1 -> 0) and h1 (slope 1 -> 0) over
    `IMPACT_RECOVERY_S`, C2 everywhere, so the controller starts on its sliding surface.

    Args:
        dj: (8,) measured minus nominal joint angles at the impact [rad].
        djd: (8,) measured minus nominal joint rates there [rad/s].
        t_start: the impact's time [s].
    """

    def __init__(self, dj: np.ndarray, djd: np.ndarray, t_start: float) -> None:
        self.dj, self.djd, self.t_start = dj, djd, t_start

    def offset(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """What the blend adds to the nominal (j, j', j'') at time t [s]: (8,) each."""
        local = t - self.t_start
        if local >= IMPACT_RECOVERY_S:
            zero = np.zeros(self.dj.shape)  # np.zeros_like costs five times more
            return zero, zero, zero
        h0, h1 = _blends()
        (a, ad, add), (b, bd, bdd) = h0(local), h1(local)
        return (
            self.dj * a + self.djd * b,
            self.dj * ad + self.djd * bd,
            self.dj * add + self.djd * bdd,
        )


@functools.cache
def _blends() -> tuple[QuinticSpline, QuinticSpline]:
    """h0 (1 -> 0, at rest at both ends) and h1 (0 -> 0, slope 1 -> 0) over the recovery."""
    return (
        QuinticSpline([Knot(0.0, 1.0), Knot(IMPACT_RECOVERY_S, 0.0)]),
        QuinticSpline([Knot(0.0, 0.0, 1.0), Knot(IMPACT_RECOVERY_S, 0.0)]),
    )
