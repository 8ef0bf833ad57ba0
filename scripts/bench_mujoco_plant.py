"""Benchmark: wall time per simulated second of the closed loop, MuJoCo plant beside ideal.

Both walks run in one process, one after the other, on the same robot, controller and
reference (built once beforehand, so neither pays for it): biped9's ideal plant
(`biped9.sim.simulator.walk`) and the MuJoCo plant (`biped9.mujoco.plant_loop.walk_mujoco`,
its default floor: held stance, 1 ms RK4). What is compared is the ratio measured in the same
run; the machine is shared, and absolute times move with its load.

    python scripts/bench_mujoco_plant.py --steps 2
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from biped9.gait.walking_reference import cached_walking_reference
from biped9.model.parameters import nominal_parameters
from biped9.mujoco.mjcf import STANCES
from biped9.mujoco.plant_loop import mujoco_settings, walk_mujoco
from biped9.sim.config import WalkConfig
from biped9.sim.simulator import walk


def main(argv: Sequence[str] | None = None) -> int:
    """Print each plant's ms per simulated second and their ratio."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2, help="steps to walk (default 2)")
    parser.add_argument("--stance", choices=STANCES, default="held", help="MuJoCo stance")
    args = parser.parse_args(argv)
    config = WalkConfig(steps=args.steps, record=False)
    cached_walking_reference(nominal_parameters(), config.pattern, "left", config.impact)
    runs = {
        "ideal": walk(config).metrics,
        "mujoco": walk_mujoco(config, mujoco_settings(config, args.stance)).metrics,
    }
    cost = {}
    for name, metrics in runs.items():
        cost[name] = metrics.wall_time_s / metrics.sim_time_s * 1000.0
        print(
            f"{name:>6} plant: {metrics.status}, {metrics.steps_completed} steps, "
            f"{metrics.sim_time_s:.2f} s simulated in {metrics.wall_time_s:.1f} s wall = "
            f"{cost[name]:.0f} ms per simulated second"
        )
    print(f"MuJoCo plant / ideal plant: {cost['mujoco'] / cost['ideal']:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
