"""Benchmark: the MuJoCo-driven reference loop of issue 11, in wall time per simulated second.

MuJoCo loads ``urdf/biped9_left_support.urdf`` with its root link, the left toe, welded to the
world: the ideal plant's fixed support toe (the kick model; in foot flat the metatarsal joint
is held by the controller instead of being locked). The loop tracks biped9's nominal walking
reference, ``build_walking_reference(Robot())``, for 5 steps; the curves live in the
support-rooted chain, so the same welded model serves every step (the nominal legs are equal).
A welded foot cannot take the touchdown impact and the support exchange, so each step starts
from the reference's own start state (the nominal robot's post-impact state); what is timed is
the continuous loop, which is what the ideal plant's closed loop is compared with.

Per control tick (2 ms, zero-order hold), from Python:
- ``mj_fwdPosition`` + ``mj_fwdVelocity`` at the current state (MuJoCo's M and qfrc_bias);
- the reference's q_d, q_d', q_d'' (its eight quintic splines, evaluated on the step's tick
  grid in one vectorized call when the step starts);
- computed torque with MuJoCo's own model, exact for the nominal robot:
  tau = M(q) (q_d'' - Kd e' - Kp e) + qfrc_bias, by ``mj_mulM``, Kp = lambda^2, Kd = 2 lambda,
  lambda = 100 rad/s (biped9's default bandwidth);
- two ``mj_step`` of RK4 at 1 ms with tau as ``qfrc_applied``.

Not a test: the machine is shared and noisy; compare ratios measured in the same run
(``scripts/bench_walk.py`` can import `mujoco_loop_ms_per_sim_s`).
"""

from __future__ import annotations

import argparse
import time
import timeit
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from biped9.gait.walking_reference import WalkingReference, build_walking_reference
from biped9.model.robot import Robot
from biped9.model.urdf import joint_names, urdf_filename

URDF = Path(__file__).resolve().parents[1] / "urdf" / urdf_filename("left")
DT_CONTROL_S = 0.002
DT_SIM_S = 0.001
LAMBDA = 100.0


@dataclass(frozen=True)
class LoopTiming:
    """One run of the loop.

    Attributes:
        wall_s: wall time of the loop (the model and the reference built beforehand) [s].
        sim_s: simulated time [s].
        max_error_rad: the largest |q - q_d| at any tick [rad].
    """

    wall_s: float
    sim_s: float
    max_error_rad: float

    @property
    def ms_per_sim_s(self) -> float:
        """Wall time per simulated second [ms]."""
        return self.wall_s / self.sim_s * 1000.0


def load_welded_model(urdf: Path = URDF) -> mujoco.MjModel:
    """The URDF in MuJoCo at 1 ms RK4; qpos and qvel are its joints in chain order."""
    model = mujoco.MjModel.from_xml_path(str(urdf))
    model.opt.timestep = DT_SIM_S
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    model.jnt_limited[:] = 0  # the URDF's +-pi limits; the ideal plant has none
    index = np.array([model.jnt_qposadr[model.joint(n).id] for n in joint_names("left")])
    if not (index == np.arange(model.nv)).all():
        raise RuntimeError(f"{urdf}: joints not in chain order: {index}")
    return model


def time_mujoco_loop(
    reference: WalkingReference | None = None, steps: int = 5, urdf: Path = URDF
) -> LoopTiming:
    """Run the loop over ``steps`` steps of ``reference`` (default: the nominal walk's)."""
    reference = reference if reference is not None else build_walking_reference(Robot())
    model = load_welded_model(urdf)
    data = mujoco.MjData(model)
    Kp, Kd = LAMBDA**2, 2.0 * LAMBDA
    substeps = round(DT_CONTROL_S / DT_SIM_S)
    a, tau = np.zeros(model.nv), np.zeros(model.nv)
    sim_s, max_error = 0.0, 0.0
    started = time.perf_counter()
    for k in range(steps):
        step = reference.step(k)
        ticks = round(step.duration / DT_CONTROL_S)
        # the reference on the tick grid, in one vectorized call per step
        q_d, qd_d, qdd_d = step.evaluate(step.t_start + np.arange(ticks) * DT_CONTROL_S)
        error = np.empty((ticks, model.nv))
        data.qpos[:], data.qvel[:] = q_d[0], qd_d[0]
        for tick in range(ticks):
            mujoco.mj_fwdPosition(model, data)
            mujoco.mj_fwdVelocity(model, data)
            np.subtract(data.qpos, q_d[tick], out=error[tick])
            a[:] = qdd_d[tick] - Kd * (data.qvel - qd_d[tick]) - Kp * error[tick]
            mujoco.mj_mulM(model, data, tau, a)
            data.qfrc_applied[:] = tau + data.qfrc_bias
            for _ in range(substeps):
                mujoco.mj_step(model, data)
        sim_s += ticks * DT_CONTROL_S
        max_error = max(max_error, float(np.abs(error).max()))
    wall_s = time.perf_counter() - started
    return LoopTiming(wall_s, sim_s, max_error)


def mujoco_loop_ms_per_sim_s(reference: WalkingReference | None = None, steps: int = 5) -> float:
    """Wall time per simulated second of the loop [ms] (see `time_mujoco_loop`)."""
    return time_mujoco_loop(reference, steps).ms_per_sim_s


def mujoco_calls_ms_per_sim_s(urdf: Path = URDF, number: int = 2000) -> float:
    """The MuJoCo calls of one tick alone, best of 5, per simulated second [ms]."""
    model = load_welded_model(urdf)
    data = mujoco.MjData(model)
    data.qpos[:] = 0.1
    tau, a = np.zeros(model.nv), np.zeros(model.nv)

    def tick() -> None:
        mujoco.mj_fwdPosition(model, data)
        mujoco.mj_fwdVelocity(model, data)
        mujoco.mj_mulM(model, data, tau, a)
        mujoco.mj_step(model, data)
        mujoco.mj_step(model, data)
        data.qpos[:], data.qvel[:] = 0.1, 0.0  # stay at one state: zero torque would fall

    per_tick = min(timeit.repeat(tick, number=number, repeat=5)) / number
    return per_tick / DT_CONTROL_S * 1000.0


def main(argv: Sequence[str] | None = None) -> int:
    """Print the loop's ms per simulated second, ``--repeat`` times."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=5, help="steps to walk (default 5)")
    parser.add_argument("--repeat", type=int, default=3, help="runs (default 3)")
    args = parser.parse_args(argv)
    reference = build_walking_reference(Robot())
    print(f"MuJoCo {mujoco.__version__}, {URDF.name} welded at the left toe, RK4 1 ms, CT 2 ms")
    for _ in range(args.repeat):
        run = time_mujoco_loop(reference, args.steps)
        print(
            f"MuJoCo-driven loop: {run.wall_s:.3f} s wall for {run.sim_s:.2f} s simulated = "
            f"{run.ms_per_sim_s:.1f} ms/sim s (max |q - q_d| {run.max_error_rad:.1e} rad)"
        )
    print(f"of which the MuJoCo calls alone: {mujoco_calls_ms_per_sim_s():.1f} ms/sim s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
