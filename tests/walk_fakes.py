"""Stand-ins for the walk's results, for tests of what is built around the walk (the sweep's
machinery, the commands) rather than of the walk itself: they cost nothing to make."""

from __future__ import annotations

import dataclasses
import threading
from collections.abc import Callable

import numpy as np

from biped9.sim.config import WalkConfig
from biped9.sim.metrics import RunMetrics, StepMetrics
from biped9.sim.simulator import WalkResult
from biped9.sim.trajectory import Trajectory


def fake_trajectory(n: int = 3) -> Trajectory:
    z8 = np.zeros((n, 8))
    return Trajectory(
        t=np.arange(n) * 0.002,
        step=np.zeros(n, dtype=int),
        support=np.array(["left"] * n),
        phase=np.array(["foot_flat"] * n),
        joints=z8 + 0.01,
        rates=z8,
        joints_ref=z8,
        rates_ref=z8,
        torque=z8,
        tracked=np.ones((n, 8), dtype=bool),
        wrench=np.zeros((n, 3)),
        cop=np.zeros(n),
        cop_margin=np.zeros(n),
        friction_ratio=np.zeros(n),
        q_world=np.zeros((n, 11)),
        v_world=np.zeros((n, 11)),
        contact=np.zeros((n, 6), dtype=bool),
        contact_force=np.zeros((n, 6, 2)),
        sliding_violations=np.zeros(n, dtype=int),
        filter_change=np.zeros(n),
        regular=np.ones(n, dtype=bool),
    )


def fake_result(config: WalkConfig) -> WalkResult:
    """Metrics that depend on the true robot only (its total mass), as the real walk's do."""
    assert config.true_params is not None
    error = config.true_params.total_mass / 1e4
    steps = tuple(
        StepMetrics(
            index=i,
            support="left" if i % 2 == 0 else "right",
            t_start=2.0 * i,
            duration=2.0,
            mean_abs_error_rad=error * (i + 1),
            max_abs_error_rad=3 * error,
            peak_torque_nm=100.0,
            rms_torque_nm=10.0,
            chattering_nm_per_s=1.0,
            min_normal_force_n=500.0,
            max_friction_ratio=0.1,
            min_cop_margin_m=0.01,
            sliding_violation_ticks=i,
            touchdown=True,
        )
        for i in range(config.steps)
    )
    metrics = RunMetrics(
        status="ok",
        reason="",
        steps=steps,
        steps_completed=config.steps,
        distance_m=0.5 * config.steps,
        sim_time_s=2.0 * config.steps,
        wall_time_s=0.0,
        min_normal_force_n=500.0,
        max_friction_ratio=0.1,
        min_cop_margin_m=0.01,
        contact_violation="",
        infeasible_contact_ticks=0,
        sliding_violation_ticks=0,
        control_ticks=1000 * config.steps,
    )
    return WalkResult(metrics, fake_trajectory() if config.record else None)


@dataclasses.dataclass
class StandInWalk:
    """Replaces `walk`: counts its calls, reports progress, fails on request.

    Attributes:
        status: the status of the run it returns, or a function of the walk's config giving it.
        ticks: trajectory samples (random, so that the file does not compress away).
        error: raised instead of returning, if set.
    """

    status: str | Callable[[WalkConfig], str] = "ok"
    ticks: int = 3
    error: BaseException | None = None
    calls: int = 0
    #: "mujoco" once per call that stood in for the MuJoCo walk (`tests/conftest.py`), and the
    #: status those calls return instead of ``status`` (None: the same)
    plants: list[str] = dataclasses.field(default_factory=list)
    mujoco_status: Callable[[WalkConfig], str] | None = None
    lock: threading.Lock = dataclasses.field(default_factory=threading.Lock)

    def __call__(
        self,
        config: WalkConfig,
        progress: Callable[[float], None] | None = None,
        *,
        reference: object = None,
    ) -> WalkResult:
        with self.lock:  # walks may run in threads
            self.calls += 1
        if self.error is not None:
            raise self.error
        result = fake_result(config)
        if progress is not None:
            for k in range(11):
                progress(0.2 * k)
        status = self.status if isinstance(self.status, str) else self.status(config)
        metrics = dataclasses.replace(
            result.metrics, status=status, reason="" if status == "ok" else "it fell"
        )
        trajectory = None
        if config.record:
            rng = np.random.default_rng(0)
            base = fake_trajectory(self.ticks)
            trajectory = dataclasses.replace(
                base,
                joints=rng.normal(size=base.joints.shape),
                q_world=np.tile(np.r_[0.0, 0.0, 0.0, np.zeros(8)], (self.ticks, 1)),
            )
        return WalkResult(metrics, trajectory)
