"""The MuJoCo plant against the ideal plant: how far one walk's first step is from the other's.

With the support toe held (``stance="held"``: the weld is the ideal plant's fixed base) and a
stiff floor, MuJoCo's step should be the ideal plant's; these are the figures that say how
close it is (the test of `biped9.mujoco.plant_loop`, ``scripts/mujoco_convergence.py``).
"""

from __future__ import annotations

import numpy as np

from biped9.errors import ParameterError
from biped9.sim.simulator import WalkResult
from biped9.sim.trajectory import Trajectory


def joint_difference(ideal: Trajectory, other: Trajectory) -> float:
    """The largest |j_other - j_ideal| [rad] over the first step's ticks both plants ran at equal t.

    Both walks tick on the same 2 ms grid from t = 0; the first step's ticks up to the earlier
    touchdown are compared (the ideal plant's ticks an impact cut short are left out).
    """
    first, mine = (ideal.step == 0) & ideal.regular, other.step == 0
    t_ideal, t_other = np.round(ideal.t[first], 9), np.round(other.t[mine], 9)
    common = np.intersect1d(t_ideal, t_other)
    a = ideal.joints[first][np.isin(t_ideal, common)]
    b = other.joints[mine][np.isin(t_other, common)]
    return float(np.abs(a - b).max())


def first_step_agreement(ideal: WalkResult, other: WalkResult) -> dict[str, float]:
    """The first step of ``other`` against ``ideal``'s (both recorded).

    Returns:
        ``max_joint_difference_rad`` (`joint_difference`), ``touchdown_difference_s`` (other's
        step duration minus the ideal's), ``mean_error_rad``/``max_error_rad`` (other's
        tracking errors) and ``penetration_m`` (other's deepest point below the ground).

    Raises:
        ParameterError: if a walk has no trajectory or no step.
    """
    if ideal.trajectory is None or other.trajectory is None:
        raise ParameterError("both walks must be recorded (WalkConfig(record=True))")
    if not ideal.metrics.steps or not other.metrics.steps:
        raise ParameterError("both walks must have run a step")
    s_ideal, s_other = ideal.metrics.steps[0], other.metrics.steps[0]
    return {
        "max_joint_difference_rad": joint_difference(ideal.trajectory, other.trajectory),
        "touchdown_difference_s": s_other.duration - s_ideal.duration,
        "mean_error_rad": s_other.mean_abs_error_rad,
        "max_error_rad": s_other.max_abs_error_rad,
        "penetration_m": other.metrics.max_penetration_m,
    }
