"""The walk's other ways to meet the ground, in the closed loop: the swing-ahead kick trigger and
the paper's one-point-at-a-time impact (the defaults are covered by `test_simulator`)."""

from __future__ import annotations

import numpy as np
import pytest

from biped9.model import Robot
from biped9.sim.config import WalkConfig
from biped9.sim.simulator import walk

pytestmark = pytest.mark.slow


def _ankle_lead(robot: Robot, support: str, joints: np.ndarray) -> float:
    """How far the swing ankle K is ahead of the support ankle K [m]."""
    kick = robot.model(support, "kick")
    swing = "right" if support == "left" else "left"
    return float(
        kick.frame_position(joints, f"{swing}_K")[0]
        - kick.frame_position(joints, f"{support}_K")[0]
    )


def test_the_swing_ahead_trigger_starts_the_kick_as_the_swing_ankle_passes() -> None:
    """The kick starts at the first tick whose swing ankle is ahead of the support ankle
    (measured: t = 0.638 s, the lead going from -0.9 mm to +1.7 mm across that tick), not at
    the reference's kick time (0.936 s); the walk stays one consistent hybrid trajectory
    (energy residual 9.8e-10 of the step's energy, no point deeper than the touchdown depth).

    Known: the references are not re-timed, so until 0.936 s the kick's feedback tracks a heel
    that is still flat: the heel taps the ground 161 times (one impact per tick or two),
    docs/walking.md.
    """
    result = walk(WalkConfig(steps=2, kick_trigger="swing-ahead"))
    m, tr = result.metrics, result.trajectory
    assert m.status == "ok", m.reason
    assert m.max_energy_residual_rel < 1e-8
    assert m.max_penetration_m < 1e-10
    first = int(np.flatnonzero(tr.phase == "kick")[0])
    robot = Robot()
    assert tr.t[first] == pytest.approx(0.638, abs=0.004)
    assert _ankle_lead(robot, "left", tr.joints[first - 1]) < 0.0
    assert _ankle_lead(robot, "left", tr.joints[first]) > 0.0
    by_reference = walk(WalkConfig(steps=1))
    assert by_reference.trajectory is not None
    reference_kick = by_reference.trajectory.t[
        np.flatnonzero(by_reference.trajectory.phase == "kick")[0]
    ]
    assert reference_kick == pytest.approx(0.936, abs=0.004)


def test_the_paper_impact_stops_the_points_of_a_landing_one_at_a_time() -> None:
    """With impact="paper" every plastic stage stops one point, toe B, heel A, then M for points
    that land together (eqs. 4, 6): the nominal landing's heel and metatarsal, which reach the
    ground together, are stopped A then M, where "flat" stops them at once.

    The references anticipate the paper's map on their own landing, which is flat (A, M, B at
    one instant: B, then A, then M). The plant's landing arrives heel first (A, then A and M,
    then B, within 3.3 us), so the walk's post-impact state is not the reference's: measured,
    step 2's mean error is 0.157 rad (2e-5 under "flat") and the swing foot scuffs the ground
    behind the support toe at t = 2.307 s. The energy audit still closes (1.3e-10).
    """
    paper = walk(WalkConfig(steps=2, impact="paper"))
    flat = walk(WalkConfig(steps=2))
    assert all(impact.mode == "paper" for impact in paper.impacts)
    stopped = [stage.touching for impact in paper.impacts for stage in impact.stages]
    assert all(len(points) <= 1 for points in stopped)
    together = [s.touching for i in flat.impacts for s in i.stages if len(s.touching) > 1]
    assert ("right_A", "right_M") in together
    one_by_one = [[s.touching for s in i.stages if s.touching] for i in paper.impacts]
    assert [("right_A",), ("right_M",)] in one_by_one
    m = paper.metrics
    assert m.max_energy_residual_rel < 1e-8
    assert m.max_penetration_m < 1e-10
    assert m.status == "scuffed"
    assert m.steps[0].mean_abs_error_rad == pytest.approx(flat.metrics.steps[0].mean_abs_error_rad)
    assert m.steps[1].mean_abs_error_rad == pytest.approx(0.157, rel=0.1)
    assert "t=2.30" in m.reason
