"""The start of a step: the start pose fitted to the true robot, and the impact-recovery blend.

A walk starts from the nominal upright pose, which a perturbed robot may not be able to stand
in; and every later step starts from the true robot's post-impact state, which is not the
nominal robot's. Both are met here, before the controller sees the step.
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np
from scipy.optimize import brentq

from biped9.gait.curves import Knot, QuinticSpline
from biped9.model.robot import Robot
from biped9.model.urdf import other_side

#: How long the reference takes to rejoin the nominal one after a step starts [s].
IMPACT_RECOVERY_S = 0.2


class StepGrid(Protocol):
    """A step's references on the control grid (the simulator's): j, j', j'' of shape (N, 8)."""

    j: np.ndarray
    jd: np.ndarray
    jdd: np.ndarray


def standing_pose(robot: Robot, support: str, j: np.ndarray) -> np.ndarray:
    """The start pose on ``robot``: the upright pose, the swing leg bent if it is in the ground.

    A perturbed robot's legs differ in length, so the nominal upright pose (all joints 0) can
    put its swing sole below the ground. The swing hip and knee then flex by (a, 2a) and the
    ankle by -a (the foot stays flat) until the sole just touches; a shorter swing leg is left
    hanging. Returns a copy.
    """
    kick = robot.model(support, "kick")
    swing = other_side(support)

    def sole(a: float) -> float:
        bent = j.copy()
        bent[4] -= a
        bent[5] += 2.0 * a
        bent[6] -= a
        return min(float(kick.frame_position(bent, f"{swing}_{p}")[1]) for p in ("A", "B"))

    if sole(0.0) >= 0.0:
        return j.copy()
    if sole(1.0) < 0.0:
        # no bend lifts it (the sole does not rise monotonically that far): leave the pose, and
        # the walk reports the foot in the ground as a scuff at lift-off
        return j.copy()
    a = brentq(sole, 0.0, 1.0, xtol=1e-10)
    bent = j.copy()
    bent[4] -= a
    bent[5] += 2.0 * a
    bent[6] -= a
    return bent


class Recovery:
    """The reference re-based on the measured state at a step's start, blended back to nominal.

    After an impact the true robot's rates differ from the nominal robot's (the references'); the
    paper (Section 3.2.4): "to recover the motion from a collision, a special effort should then
    be made by the controller". The step's reference starts at the measured (j, j') and joins the
    nominal one with quintic blends h0 (1 -> 0) and h1 (slope 1 -> 0) over `IMPACT_RECOVERY_S`,
    C2 everywhere, so the controller starts each step on its sliding surface.
    """

    def __init__(self, dj: np.ndarray, djd: np.ndarray, blend: tuple[np.ndarray, ...]) -> None:
        self.dj, self.djd = dj, djd
        self.h0, self.h0d, self.h0dd, self.h1, self.h1d, self.h1dd = blend

    def reference(self, k: int, grid: StepGrid) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(j_ref, j'_ref, j''_ref) at tick k of the step."""
        if k >= len(self.h0):
            return grid.j[k], grid.jd[k], grid.jdd[k]
        return (
            grid.j[k] + self.dj * self.h0[k] + self.djd * self.h1[k],
            grid.jd[k] + self.dj * self.h0d[k] + self.djd * self.h1d[k],
            grid.jdd[k] + self.dj * self.h0dd[k] + self.djd * self.h1dd[k],
        )


def recovery_blend(dt: float) -> tuple[np.ndarray, ...]:
    """h0, h0', h0'', h1, h1', h1'' on the control grid over `IMPACT_RECOVERY_S`."""
    t = np.arange(math.ceil(IMPACT_RECOVERY_S / dt)) * dt
    h0 = QuinticSpline([Knot(0.0, 1.0), Knot(IMPACT_RECOVERY_S, 0.0)])(t)
    h1 = QuinticSpline([Knot(0.0, 0.0, 1.0), Knot(IMPACT_RECOVERY_S, 0.0)])(t)
    return (*h0, *h1)
