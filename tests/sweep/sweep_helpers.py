"""Helpers of the sweep tests: a cheap stand-in for the walk, for tests about the machinery
(storing, resuming, refusing), not the physics. It runs in threads of the test process (a
ThreadPoolExecutor), where monkeypatching reaches it; the tests that must use the real walk
(determinism across executors, the CLI killed and resumed) use real processes."""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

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


@dataclass
class FakeWalk:
    """The stand-in walk: counts its calls and the most that ran at once; can be told to fail."""

    fail: Callable[[WalkConfig], BaseException | None] = lambda config: None
    calls: int = 0
    running: int = 0
    most_running: int = 0
    lock: threading.Lock = field(default_factory=threading.Lock)

    def __call__(self, config: WalkConfig) -> WalkResult:
        with self.lock:
            self.calls += 1
            self.running += 1
            self.most_running = max(self.most_running, self.running)
        try:
            error = self.fail(config)
            if error is not None:
                raise error
            return fake_result(config)
        finally:
            with self.lock:
                self.running -= 1


def row_files(out_dir: Path) -> dict[str, int]:
    """Stored row file name -> modification time [ns] (not the temp files of rows being written)."""
    rows = (out_dir / "rows").glob("*.parquet")
    return {p.name: p.stat().st_mtime_ns for p in rows if not p.name.startswith(".tmp-")}
