"""What every walk's log keeps, on the ideal plant or on the MuJoCo floor.

`RunLog` holds the tick-by-tick record (`Recorder`), the steps' figures, the status and its
reason (the first failure sets it; later ones are not recorded) and the deepest penetration. It
writes a tick's row and turns the record into `RunMetrics` and a `Trajectory` the same way for
both plants; `biped9.sim.walk_log.WalkLog` (the ideal plant) and
`biped9.mujoco.floor_log.FloorLog` (the floor) add what only their plant knows.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Container, Mapping
from typing import Any, Protocol

import numpy as np

from biped9.hybrid.contacts import CONTACT_POINTS
from biped9.sim.metrics import RunMetrics, StepMetrics
from biped9.sim.recorder import FIELDS, Recorder
from biped9.sim.trajectory import Trajectory

#: A support's reaction: (F_x, F_z, M_y) about its M, the CoP from M [m], its margin [m] and
#: the friction ratio |F_x| / F_z.
Reaction = tuple[np.ndarray, float, float, float]


def _on_ground_mask(on_ground: Container[str]) -> np.ndarray:
    """(len(CONTACT_POINTS),) which contact points are ``on_ground``.

    A tuple of points (the ideal plant's contact set) gets its mask once (`_points_mask`).
    """
    if isinstance(on_ground, tuple):
        return _points_mask(on_ground)
    return np.array([p in on_ground for p in CONTACT_POINTS])


@functools.cache
def _points_mask(points: tuple[str, ...]) -> np.ndarray:
    """`_on_ground_mask` of a tuple, read-only: one array shared by the ticks' rows."""
    mask = np.array([p in points for p in CONTACT_POINTS])
    mask.flags.writeable = False
    return mask


class LoggedStep(Protocol):
    """What a tick's row needs of its step (`StepLog`, `FloorStep`)."""

    index: int
    support: str


class RunLog:
    """The record of one walk (module doc).

    Args:
        record_world: keep the world pose and velocity of each tick (for a `Trajectory`).
    """

    def __init__(self, record_world: bool) -> None:
        self.record_world = record_world
        self.recorder = Recorder()
        self.steps: list[StepMetrics] = []
        self.status, self.reason = "ok", ""
        self.max_penetration = 0.0

    @property
    def ok(self) -> bool:
        """Whether nothing has failed yet."""
        return self.status == "ok"

    def fail(self, status: str, reason: str) -> None:
        """Set the status (the first failure only)."""
        if self.status == "ok":
            self.status, self.reason = status, reason

    def record_tick(
        self,
        t: float,
        step: LoggedStep,
        phase: str,
        measured: tuple[np.ndarray, np.ndarray],
        reference: tuple[np.ndarray, np.ndarray],
        tau: np.ndarray,
        tracked: np.ndarray,
        reaction: Reaction,
        world: tuple[np.ndarray, np.ndarray],
        on_ground: Container[str],
        forces: Mapping[str, np.ndarray],
        violations: int,
        filter_change: float,
    ) -> None:
        """Record one control tick (its fields: `Trajectory`).

        Args:
            t: the tick's time [s].
            step: the step the tick belongs to.
            phase: the phase the controller runs.
            measured: (j, j') (8,) each, the measured joints [rad, rad/s].
            reference: (j_ref, j_ref') (8,) each, the references [rad, rad/s].
            tau: (8,) the torques applied [N m].
            tracked: (8,) the joints the controller tracks.
            reaction: the support's `Reaction`.
            world: (q_world, v_world) (11,) each, the left-rooted air model's state.
            on_ground: the contact points on the ground.
            forces: (2,) (f_x, f_z) [N] of the points that carry a force.
            violations: the sliding condition's premise failures of the tick.
            filter_change: how much the contact filter changed the torques [N m].
        """
        contact_force = np.zeros((len(CONTACT_POINTS), 2))
        for i, point in enumerate(CONTACT_POINTS):
            if point in forces:
                contact_force[i] = forces[point]
        wrench, cop, margin, ratio = reaction
        q_world, v_world = world if self.record_world else (None, None)
        # in the order of `recorder.FIELDS`
        self.recorder.append(
            t, step.index, step.support, phase,
            measured[0].copy(), measured[1].copy(), reference[0], reference[1], tau.copy(),
            tracked,
            wrench, cop, margin, ratio,
            q_world, v_world,
            _on_ground_mask(on_ground), contact_force,
            violations, filter_change,
            True,  # regular
        )  # fmt: skip

    def run_result(
        self, started: float, distance: float, status: str, reason: str, **more: Any
    ) -> tuple[RunMetrics, Trajectory | None]:
        """The run's `RunMetrics` and, when the world was recorded, its `Trajectory`.

        Args:
            started: `time.perf_counter` at the run's start [s].
            distance: how far the support foot advanced [m].
            status: the run's status.
            reason: what went wrong ("" when ok).
            **more: the plant's own `RunMetrics` fields.
        """
        # without a trajectory, only the fields the metrics read are made arrays
        names = FIELDS if self.record_world else ("t", "sliding_violations", "filter_change")
        rows = self.recorder.arrays(names=names)
        n = len(rows["t"])
        last = self.steps[-1] if self.steps else None
        metrics = RunMetrics(
            status=status,
            reason=reason,
            steps=tuple(self.steps),
            steps_completed=sum(1 for s in self.steps if s.touchdown),
            distance_m=distance,
            sim_time_s=float(last.t_start + last.duration) if last else 0.0,
            wall_time_s=time.perf_counter() - started,
            min_normal_force_n=min((s.min_normal_force_n for s in self.steps), default=np.nan),
            max_friction_ratio=max((s.max_friction_ratio for s in self.steps), default=np.nan),
            min_cop_margin_m=min((s.min_cop_margin_m for s in self.steps), default=np.nan),
            sliding_violation_ticks=int(np.count_nonzero(rows["sliding_violations"])) if n else 0,
            filter_active_ticks=int(np.count_nonzero(rows["filter_change"])) if n else 0,
            control_ticks=n,
            max_penetration_m=self.max_penetration,
            **more,
        )
        return metrics, Trajectory(**rows) if self.record_world else None
