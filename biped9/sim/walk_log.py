"""What a walk writes down as it goes: the ticks, the steps' figures, the status and its reason.

`WalkLog` keeps the tick-by-tick record (a `RunLog`), judges the contacts (can the ground hold
what the robot leans on: friction within mu, the support foot not rolled off the points its
phase stands on), closes each step's energy audit and turns it all into `RunMetrics` and a
`Trajectory`. The first failure sets the status; later ones are not recorded.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace

import numpy as np

from biped9.hybrid.energy import EnergyAudit
from biped9.hybrid.events import Guards
from biped9.hybrid.impact import ImpactResult
from biped9.hybrid.plant import PlantState
from biped9.model.phase_model import PhaseModel
from biped9.sim.metrics import RunMetrics
from biped9.sim.run_log import RunLog
from biped9.sim.trajectory import Trajectory

#: A step's energy balance must close to this fraction of its energy (else "inconsistent").
ENERGY_TOLERANCE = 1e-6


def _total_force(forces: Mapping[str, np.ndarray], points: tuple[str, ...]) -> tuple[float, float]:
    """(F_x, F_z) [N]: the sum of the ``points``' forces (f_x, f_z), added in their order.

    On Python floats, one point after the other (the order numpy's sums had): for the few
    numbers of a tick this costs less than arrays.
    """
    F_x = F_z = 0.0
    for point in points:
        f_x, f_z = forces[point].tolist()
        F_x += f_x
        F_z += f_z
    return F_x, F_z


@dataclass
class StepLog:
    """What one step keeps while it runs."""

    index: int
    support: str
    t_start: float
    first_row: int
    audit: EnergyAudit
    impacts: list[ImpactResult] = field(default_factory=list)
    landing: ImpactResult | None = None
    t_end: float = float("nan")


class WalkLog(RunLog):
    """The record of one walk (module doc).

    Args:
        world_air: the true robot's left-rooted air model (the world frame).
        friction: the ground's friction coefficient mu.
        strict: stop at the first contact the ground cannot hold ("strict" contact mode).
        record: keep the world pose and velocity of each tick (for a `Trajectory`).
    """

    def __init__(self, world_air: PhaseModel, friction: float, strict: bool, record: bool) -> None:
        super().__init__(record)
        self.world_air, self.friction, self.strict = world_air, friction, strict
        self.impacts: list[ImpactResult] = []
        self.events: list[tuple[float, str, tuple[str, ...]]] = []
        self.contact_violation = ""
        self.infeasible_ticks = 0
        self.max_snap = 0.0
        self.max_energy_residual = 0.0
        # `support_reaction`'s frames: (support, its points on the ground) -> (its M, *points)
        self._reaction_frames: dict[tuple[str, tuple[str, ...]], tuple[str, ...]] = {}

    def impact(self, step: StepLog, impact: ImpactResult, state: PlantState) -> None:
        """Note an impact and the state it left (its coordinates' snap)."""
        self.impacts.append(impact)
        step.impacts.append(impact)
        step.audit.add_impact(impact.energy_loss)
        self.moved(state)

    def moved(self, state: PlantState) -> None:
        """Note how far a change of coordinates moved a point (`PlantState.snap`)."""
        self.max_snap = max(self.max_snap, state.snap)

    def depth(self, depth: float) -> None:
        """Note how deep a point went below the ground [m]."""
        self.max_penetration = max(self.max_penetration, depth)

    # --- ticks ---------------------------------------------------------------------------------
    def tick(
        self,
        t: float,
        step: StepLog,
        phase: str,
        state: PlantState,
        world: tuple[np.ndarray, np.ndarray],
        measured: tuple[np.ndarray, np.ndarray],
        reference: tuple[np.ndarray, np.ndarray],
        tau: np.ndarray,
        tracked: np.ndarray,
        guards: Guards,
        violations: int,
        filter_change: float,
        energy: float,
    ) -> None:
        """Record one control tick (its fields: `Trajectory`; `RunLog.record_tick`)."""
        reaction = self.support_reaction(state, step.support, guards, world[0])
        # the points on the ground as their tuple: `in` on it costs less than on the ContactSet
        self.record_tick(
            t, step, phase, measured, reference, tau, tracked, reaction, world,
            state.mode.contacts.points, guards.forces, violations, filter_change,
        )  # fmt: skip
        step.audit.see(energy)

    def cut_short(self) -> None:
        """The last tick was cut short by an impact (it is part of the impact, not judged)."""
        self.recorder.rows["regular"][-1] = False

    def support_reaction(
        self, state: PlantState, support: str, guards: Guards, q_world: np.ndarray
    ) -> tuple[np.ndarray, float, float, float]:
        """(F_x, F_z, M_y about the support M), the CoP from M, its margin, the friction ratio.

        The CoP is the support sole's points' forces' centre; its margin is how far it lies
        inside the span of the points on the ground (0 on a single point).
        """
        points = state.mode.contacts.on(support)
        frames = self._reaction_frames.get((support, points))
        if frames is None:  # the frames per support and points, not built again every tick
            frames = self._reaction_frames[support, points] = (f"{support}_M", *points)
        x_M, *x = self.world_air.frame_xs(q_world, frames)
        xs = [x_p - x_M for x_p in x]
        # one pass over the points: the force's sums as `_total_force` adds them, and the
        # moment's, each in the points' order
        F_x = F_z = moment = 0.0  # moment: sum of x_p f_z, M_y = -moment
        for x_p, p in zip(xs, points, strict=True):
            f_x, f_z = guards.forces[p].tolist()
            F_x += f_x
            F_z += f_z
            moment += x_p * f_z
        M_y = -moment
        wrench = np.array([F_x, F_z, M_y])
        if F_z <= 0.0:
            return wrench, float("nan"), float("-inf"), float("inf")
        cop = -M_y / F_z
        return wrench, cop, min(cop - min(xs), max(xs) - cop), abs(F_x) / F_z

    def check_contact(
        self,
        step: StepLog,
        phase: str,
        flat_seen: bool,
        state: PlantState,
        guards: Guards,
        t: float,
    ) -> None:
        """Record a contact the ground cannot hold: friction beyond mu, or a rolled support."""
        problems = []
        for side in ("left", "right"):
            points = state.mode.contacts.on(side)
            F_x, F_z = _total_force(guards.forces, points)
            if points and abs(F_x) > self.friction * F_z:
                problems.append(f"{side} foot friction ratio {abs(F_x) / F_z:.2f}")
        on = state.mode.contacts.on(step.support)
        needed = ("A", "M", "B") if phase == "foot_flat" else ("M", "B")
        lost = [p for p in needed if f"{step.support}_{p}" not in on]
        if flat_seen and lost:
            problems.append(f"support foot rolled: its {', '.join(lost)} left the ground")
        if not problems:
            return
        self.infeasible_ticks += 1
        where = f"step {step.index + 1} ({phase}) at t={t:.3f} s: {'; '.join(problems)}"
        self.contact_violation = self.contact_violation or where
        if self.strict:
            self.fail("infeasible-contact", where)

    # --- steps and the run ---------------------------------------------------------------------
    def finish_step(self, step: StepLog, energy: float) -> None:
        """Close the step: its energy balance (else "inconsistent") and its `StepMetrics`."""
        balance = step.audit.close(energy)
        self.max_energy_residual = max(self.max_energy_residual, balance.relative_residual)
        if balance.relative_residual > ENERGY_TOLERANCE:
            self.fail(
                "inconsistent",
                f"step {step.index + 1}: the energy balance misses by {balance.residual:+.2e} J "
                f"({balance.relative_residual:.1e} of the step's {balance.energy:.0f} J)",
            )
        duration, touchdown = step.t_end - step.t_start, step.landing is not None
        metrics = self.recorder.step_metrics(
            step.index, step.support, step.first_row, duration, touchdown
        )
        landing = step.landing
        losses = [i.energy_loss for i in step.impacts]
        self.steps.append(
            replace(
                metrics,
                impact_energy_loss_j=sum(losses) if losses else float("nan"),
                old_support_lifts_off=landing.lifted(step.support) if landing else True,
                landing="+".join(landing.stages[0].touching) if landing else "",
                energy_work_j=balance.work,
                energy_change_j=balance.delta,
                energy_residual_j=balance.residual,
            )
        )

    def result(self, started: float, distance: float) -> tuple[RunMetrics, Trajectory | None]:
        """The run's `RunMetrics` and, when the world was recorded, its `Trajectory`."""
        status, reason = self.status, self.reason
        if status == "ok" and self.contact_violation:
            status = "infeasible-contact"
            reason = (
                f"{self.infeasible_ticks} of {len(self.recorder)} ticks need a contact the "
                f"ground cannot hold; first: {self.contact_violation}"
            )
        return self.run_result(
            started,
            distance,
            status,
            reason,
            contact_violation=self.contact_violation,
            infeasible_contact_ticks=self.infeasible_ticks,
            max_energy_residual_rel=self.max_energy_residual,
            max_relabel_jump_m=self.max_snap,
        )
