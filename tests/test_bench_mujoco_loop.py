"""scripts/bench_mujoco_loop.py: the MuJoCo-driven reference loop simulates biped9's robot."""

from __future__ import annotations

import runpy
from pathlib import Path

import mujoco
import numpy as np
import pytest

from biped9.gait.pattern import GaitPattern
from biped9.gait.walking_reference import cached_walking_reference
from biped9.model import Robot, RobotParameters

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "bench_mujoco_loop.py"
#: The loop's largest tracking error over the first step, measured 3.43e-4 rad (ZOH at 2 ms).
MAX_ERROR_RAD = 5e-4


@pytest.fixture(scope="module")
def bench() -> dict:
    return runpy.run_path(str(SCRIPT), run_name="not_main")


def test_the_welded_urdf_is_the_kick_model(bench: dict) -> None:
    model = bench["load_welded_model"]()
    assert (model.opt.timestep, model.opt.integrator) == (0.001, mujoco.mjtIntegrator.mjINT_RK4)
    data = mujoco.MjData(model)
    kick = Robot().model("left", "kick")
    rng = np.random.default_rng(0)
    for _ in range(5):
        q, v = rng.uniform(-np.pi, np.pi, 8), rng.uniform(-10.0, 10.0, 8)
        data.qpos[:], data.qvel[:] = q, v
        mujoco.mj_forward(model, data)
        M = np.zeros((8, 8))
        mujoco.mj_fullM(model, data, M)
        np.testing.assert_allclose(M, kick.mass_matrix(q), rtol=0, atol=1e-10)
        np.testing.assert_allclose(data.qfrc_bias, kick.nonlinear_effects(q, v), rtol=0, atol=1e-9)


@pytest.mark.slow  # it synthesizes the walking references
def test_the_loop_tracks_the_first_step(bench: dict, nominal: RobotParameters) -> None:
    reference = cached_walking_reference(nominal, GaitPattern())
    run = bench["time_mujoco_loop"](reference, steps=1)
    ticks = round(reference.step(0).duration / 0.002)
    assert run.sim_s == pytest.approx(ticks * 0.002, abs=1e-12)
    assert run.max_error_rad < MAX_ERROR_RAD
    assert run.ms_per_sim_s == pytest.approx(run.wall_s / run.sim_s * 1000.0)
