"""The MuJoCo plant against the ideal plant over one step, as the timestep and contact shrink.

One step of the nominal robot under the paper's SMC, on the ideal plant and on the MuJoCo plant
with the support toe held (``stance="held"``: the weld is the ideal plant's fixed base; the heel
and the swing foot on MuJoCo's contacts). For each (timestep, contact time constant) the table
gives the largest difference of the joint angles between the two plants at the ticks both ran
(the same 2 ms grid from t = 0 to the earlier touchdown), the touchdown times' difference, the
step's mean and max tracking error on MuJoCo, and how deep the floor let a sphere sink. A
second table: the floors that do not walk (MuJoCo's default contact; the toe not held).

    python scripts/mujoco_convergence.py            # the tables of docs/contact.md
    python scripts/mujoco_convergence.py --floors   # the second table only
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from dataclasses import replace

from biped9.mujoco.mjcf import MujocoSettings
from biped9.mujoco.plant_loop import mujoco_settings, walk_mujoco
from biped9.mujoco.validation import first_step_agreement
from biped9.sim.config import WalkConfig
from biped9.sim.simulator import walk

#: (timestep [s], contact time constant solref[0] [s]): MuJoCo wants the second >= 2x the first.
GRID = (
    (0.001, 0.004),
    (0.0005, 0.004),
    (0.00025, 0.004),
    (0.0005, 0.002),
    (0.00025, 0.001),
    (0.00025, 0.0005),
)


def main(argv: Sequence[str] | None = None) -> int:
    """Print the table as markdown."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1, help="steps to walk (default 1)")
    parser.add_argument("--floors", action="store_true", help="the second table only")
    args = parser.parse_args(argv)
    config = WalkConfig(steps=args.steps)
    if not args.floors:
        convergence_table(config)
    floors_table(config)
    return 0


def convergence_table(config: WalkConfig) -> None:
    """The first table (module doc)."""
    ideal = walk(config)
    first = ideal.metrics.steps[0]
    print(
        f"ideal plant: status {ideal.metrics.status}, step 1 {first.duration:.3f} s, "
        f"mean/max error {first.mean_abs_error_rad:.2e}/{first.max_abs_error_rad:.2e} rad"
    )
    print(
        "| timestep [ms] | solref time constant [ms] | status | max \\|Δj\\| [rad] | "
        "Δ touchdown [ms] | mean err [rad] | max err [rad] | penetration [mm] |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for timestep, time_constant in GRID:
        settings = replace(
            mujoco_settings(config), timestep_s=timestep, solref=(time_constant, 1.0)
        )
        result = walk_mujoco(config, settings)
        row = first_step_agreement(ideal, result)
        print(
            f"| {timestep * 1000:g} | {time_constant * 1000:g} | {result.metrics.status} | "
            f"{row['max_joint_difference_rad']:.1e} | "
            f"{row['touchdown_difference_s'] * 1000:+.0f} | "
            f"{row['mean_error_rad']:.1e} | {row['max_error_rad']:.1e} | "
            f"{row['penetration_m'] * 1000:.3f} |",
            flush=True,
        )


def floors_table(config: WalkConfig) -> None:
    """The second table (module doc)."""
    print()
    print("| floor | status | reason |")
    print("|---|---|---|")
    default = MujocoSettings()
    for name, settings in (
        (
            "held, MuJoCo's default contact",
            replace(mujoco_settings(config), solref=default.solref, solimp=default.solimp),
        ),
        ("free (contacts only), the walk's stiff contact", mujoco_settings(config, "free")),
    ):
        metrics = walk_mujoco(replace(config, record=False), settings).metrics
        print(f"| {name} | {metrics.status} | {metrics.reason} |", flush=True)


if __name__ == "__main__":
    raise SystemExit(main())
