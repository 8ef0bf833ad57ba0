"""The start of a step: the start pose on the true robot, the impact-recovery blend."""

from __future__ import annotations

import numpy as np

from biped9.model import Robot, nominal_parameters
from biped9.model.perturb import scale_parameters
from biped9.sim.step_start import IMPACT_RECOVERY_S, Recovery, recovery_blend, standing_pose


class _Grid:
    def __init__(self, n: int) -> None:
        t = np.arange(n) * 0.002
        self.j = np.outer(np.sin(t), np.ones(8))
        self.jd = np.outer(np.cos(t), np.ones(8))
        self.jdd = np.outer(-np.sin(t), np.ones(8))


def test_a_longer_swing_leg_starts_bent_with_its_sole_on_the_ground() -> None:
    longer = {f"right_{k}": {"length": 1.05} for k in ("shin", "thigh")}
    robot = Robot(scale_parameters(nominal_parameters(), longer))
    j = standing_pose(robot, "left", np.zeros(8))
    kick = robot.model("left", "kick")
    soles = [kick.frame_position(j, f"right_{p}")[1] for p in "AB"]
    assert abs(min(soles)) < 1e-8  # just touching
    # the swing hip flexes by a (a negative pitch), the knee by 2a, the ankle by -a
    assert j[4] < 0.0 < j[5]
    np.testing.assert_allclose([j[5], j[6]], [-2.0 * j[4], j[4]])
    assert abs(np.sum(j[4:7])) < 1e-12  # the foot stays flat (pitch -a + 2a - a = 0)
    # a shorter swing leg is left hanging, the nominal one standing
    assert np.array_equal(standing_pose(Robot(), "left", np.zeros(8)), np.zeros(8))


def test_recovery_starts_at_the_measured_state_and_rejoins_the_nominal() -> None:
    dt = 0.002
    blend = recovery_blend(dt)
    grid = _Grid(200)
    dj, djd = np.full(8, 0.01), np.full(8, -0.3)
    recovery = Recovery(dj, djd, blend)
    j0, jd0, _ = recovery.reference(0, grid)
    np.testing.assert_allclose(j0, grid.j[0] + dj)
    np.testing.assert_allclose(jd0, grid.jd[0] + djd)
    # C2: the blend's derivatives are the finite differences of its values
    js = np.array([recovery.reference(k, grid)[0] for k in range(len(blend[0]))])
    jds = np.array([recovery.reference(k, grid)[1] for k in range(len(blend[0]))])
    np.testing.assert_allclose(np.gradient(js, dt, axis=0)[1:-1], jds[1:-1], atol=2e-4)
    # past the blend the nominal reference again
    k_end = round(IMPACT_RECOVERY_S / dt) + 1
    for out, nominal in zip(
        recovery.reference(k_end, grid), (grid.j, grid.jd, grid.jdd), strict=True
    ):
        np.testing.assert_allclose(out, nominal[k_end])
