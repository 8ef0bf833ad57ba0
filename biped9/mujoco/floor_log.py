"""What a walk on the MuJoCo floor writes down: the ticks, the steps' figures and the status.

The same record as the ideal plant's (`biped9.sim.run_log.RunLog`: `Trajectory`,
`StepMetrics`, `RunMetrics`), read from MuJoCo's contact forces, plus what only a floor shows:
how far the support sole turned off the ground (foot rotation) and how far its metatarsal point
M slid (slip), per step. Those two stop the walk as ``foot-rolled`` and ``slipped`` beyond
`FOOT_ROLL_RAD` and `SLIP_M`. The energy balance is the floor's: the joint torques' work minus
the change of kinetic plus potential energy is what MuJoCo's soft contacts (and its integrator)
took, reported as the step's impact loss; there is no residual to close.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from biped9.sim.metrics import RunMetrics
from biped9.sim.run_log import RunLog
from biped9.sim.trajectory import Trajectory

#: The support sole's toe segment (M-B) may pitch this far off the ground before the walk
#: stops as "foot-rolled" [rad] (3 degrees: B or M lifted by about 3 mm on the nominal toe).
FOOT_ROLL_RAD = 0.05
#: The support M may slide this far over a step before the walk stops as "slipped" [m].
SLIP_M = 0.01


@dataclass
class FloorStep:
    """What one step on the floor keeps while it runs."""

    index: int
    support: str
    t_start: float
    first_row: int
    x_m_start: float
    landing: str = ""
    t_end: float = float("nan")
    work: float = 0.0
    energy_start: float = float("nan")
    energy_end: float = float("nan")
    foot_rotation: float = 0.0
    slip: float = 0.0


class FloorLog(RunLog):
    """The record of one walk on the MuJoCo floor (module doc).

    Args:
        record: keep the world pose and velocity of each tick (for a `Trajectory`).
    """

    def __init__(self, record: bool) -> None:
        super().__init__(record)
        self.floor_steps: list[FloorStep] = []
        self.toe_pull_ticks = 0

    def watch_support(self, step: FloorStep, t: float, toe_pitch: float, x_M: float) -> None:
        """The support sole's rotation off the ground and its M's slide; stop beyond the limits."""
        step.foot_rotation = max(step.foot_rotation, abs(toe_pitch))
        step.slip = max(step.slip, abs(x_M - step.x_m_start))
        where = f"step {step.index + 1} at t={t:.3f} s"
        if step.foot_rotation > FOOT_ROLL_RAD:
            self.fail(
                "foot-rolled",
                f"{where}: the {step.support} toe turned {toe_pitch:+.3f} rad off the ground",
            )
        elif step.slip > SLIP_M:
            self.fail(
                "slipped",
                f"{where}: the {step.support} M slid {(x_M - step.x_m_start) * 1000:+.1f} mm",
            )

    def finish_step(self, step: FloorStep, touchdown: bool) -> None:
        """Close the step: its `StepMetrics` from its ticks, the floor's energy and its landing."""
        self.floor_steps.append(step)
        if len(self.recorder) == step.first_row:
            return
        metrics = self.recorder.step_metrics(
            step.index, step.support, step.first_row, step.t_end - step.t_start, touchdown
        )
        change = step.energy_end - step.energy_start
        self.steps.append(
            replace(
                metrics,
                impact_energy_loss_j=step.work - change,
                landing=step.landing,
                energy_work_j=step.work,
                energy_change_j=change,
            )
        )

    def result(
        self, started: float, distance: float, extra: dict[str, Any]
    ) -> tuple[RunMetrics, Trajectory | None]:
        """The run's `RunMetrics` (``extra["floor"]``: rotation, slip per step) and trajectory."""
        floor = {
            "foot_rotation_rad": [s.foot_rotation for s in self.floor_steps],
            "slip_m": [s.slip for s in self.floor_steps],
            "toe_pull_ticks": self.toe_pull_ticks,
            "foot_roll_limit_rad": FOOT_ROLL_RAD,
            "slip_limit_m": SLIP_M,
        }
        return self.run_result(
            started,
            distance,
            self.status,
            self.reason,
            contact_violation="",
            infeasible_contact_ticks=0,
            extra={**extra, "floor": floor},
        )
