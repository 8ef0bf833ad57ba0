"""Benchmark: wall time per simulated second of the 5-step closed loop vs the bare Pinocchio floor.

The floor is what the loop cannot avoid, per control tick (2 ms): 2 RK4 substeps x 4 ABA calls of
the plant, CRBA + Coriolis + gravity of the nominal model for the controller, and forward
kinematics of the swing sole after each substep (the guards). Both are measured in this run, and
the ratio is printed beside the controller tick alone. Not a test: machines are noisy.
"""

from __future__ import annotations

import time
import timeit

import numpy as np
import pinocchio as pin

from biped9.control.reference import Reference
from biped9.control.registry import make_controller
from biped9.gait.pattern import GaitPattern
from biped9.gait.walking_reference import cached_walking_reference
from biped9.model.parameters import nominal_parameters
from biped9.model.robot import Robot
from biped9.sim.config import WalkConfig
from biped9.sim.simulator import walk


def best(stmt, number: int = 2000, repeat: int = 5) -> float:  # type: ignore[no-untyped-def]
    """Best time per call [s]."""
    return min(timeit.repeat(stmt, number=number, repeat=repeat)) / number


def main() -> None:
    """Print the loop's cost per simulated second, the floor, their ratio and the tick costs."""
    cached_walking_reference(nominal_parameters(), GaitPattern())  # built once per process
    started = time.perf_counter()
    result = walk(WalkConfig(steps=5, record=False))
    loop_s = time.perf_counter() - started
    sim_s = result.metrics.sim_time_s

    robot = Robot()
    kick = robot.model("left", "kick")
    model, data = kick.model, kick.data
    q, v, tau = np.full(8, 0.1), np.full(8, 0.2), np.zeros(8)
    fid = model.getFrameId("right_B")
    aba = best(lambda: pin.aba(model, data, q, v, tau))
    dyn = best(
        lambda: (
            pin.crba(model, data, q),
            pin.computeCoriolisMatrix(model, data, q, v),
            pin.computeGeneralizedGravity(model, data, q),
        )
    )
    fk = best(
        lambda: (pin.forwardKinematics(model, data, q), pin.updateFramePlacement(model, data, fid))
    )
    substeps = WalkConfig().substeps
    floor_tick = substeps * (4 * aba + fk) + dyn
    ticks_per_s = 1.0 / 0.002
    floor_per_sim_s = floor_tick * ticks_per_s

    smc = make_controller("smc")
    ref = Reference(q, np.zeros(8), np.zeros(8))
    smc_tick = best(lambda: smc.torque(0.0, kick, q, v, ref))

    per_sim_ms = loop_s / sim_s * 1000
    print(
        f"closed loop: {loop_s:.2f} s wall for {sim_s:.2f} s simulated = {per_sim_ms:.0f} ms/sim s"
    )
    print(
        f"bare Pinocchio floor: {floor_tick * 1e6:.1f} us per tick ({substeps} x (4 ABA "
        f"{aba * 1e6:.2f} us + FK {fk * 1e6:.2f} us) + CRBA/C/G {dyn * 1e6:.2f} us)"
        f" = {floor_per_sim_s * 1000:.0f} ms/sim s"
    )
    print(f"ratio loop / floor: {loop_s / sim_s / floor_per_sim_s:.2f}x (target <= 2.5x)")
    print(
        f"SMC controller tick: {smc_tick * 1e6:.1f} us (target <= 20 us), "
        f"of which CRBA/C/G floor {dyn * 1e6:.1f} us"
    )


if __name__ == "__main__":
    main()
