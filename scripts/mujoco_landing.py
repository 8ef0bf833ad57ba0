"""How long a landing lasts for the controller on the MuJoCo plant, against the ideal plant.

The nominal robot walks 5 steps under the paper's SMC on the ideal plant, then on the MuJoCo
plant (held stance) for each landing window (``landing_time_constants`` of
`biped9.mujoco.plant_loop.walk_mujoco`: how many contact time constants after a touchdown the
controller re-bases its reference every tick while its load sharing waits), at each contact
time constant (solref[0], with a timestep of a quarter of it, at most 1 ms). Per run: the
status, and over the steps after the first landing the range of the per-step ratio
MuJoCo / ideal of the mean and of the max tracking error, over the steps after the first.

    python scripts/mujoco_landing.py                       # the table of docs/contact.md
    python scripts/mujoco_landing.py --windows 1,12 --solrefs 4
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from biped9.mujoco.plant_loop import mujoco_settings, walk_mujoco
from biped9.sim.config import WalkConfig
from biped9.sim.metrics import RunMetrics
from biped9.sim.simulator import walk


def floats(text: str) -> tuple[float, ...]:
    """A comma-separated list of numbers."""
    return tuple(float(part) for part in text.split(","))


def error_ratios(mujoco: RunMetrics, ideal: RunMetrics) -> tuple[str, str]:
    """The ranges of MuJoCo / ideal of the steps' mean and max errors after step 1."""
    pairs = list(zip(mujoco.steps[1:], ideal.steps[1:], strict=False))
    if not pairs:
        return "-", "-"
    mean = [m.mean_abs_error_rad / i.mean_abs_error_rad for m, i in pairs]
    peak = [m.max_abs_error_rad / i.max_abs_error_rad for m, i in pairs]
    return (
        f"{np.min(mean):.2f}-{np.max(mean):.2f}",
        f"{np.min(peak):.2f}-{np.max(peak):.2f}",
    )


def main(argv: Sequence[str] | None = None) -> int:
    """Print the table as markdown."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--windows",
        type=floats,
        default=(1, 2, 4, 6, 8, 10, 12, 16, 24),
        help="landing windows in contact time constants (default 1,2,4,6,8,10,12,16,24)",
    )
    parser.add_argument(
        "--solrefs",
        type=floats,
        default=(4,),
        help="contact time constants [ms] (default 4, the walk's)",
    )
    parser.add_argument("--steps", type=int, default=5, help="steps to walk (default 5)")
    args = parser.parse_args(argv)
    config = WalkConfig(steps=args.steps, record=False)
    ideal = walk(config).metrics
    print(f"ideal plant: {ideal.status}, {ideal.steps_completed} steps")
    print(
        "| contact time constant [ms] | timestep [ms] | landing window [time constants] | "
        "window [ms] | status | steps | mean err ratio, steps 2+ | max err ratio, steps 2+ |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for solref_ms in args.solrefs:
        timestep = min(0.001, solref_ms / 4e3)
        settings = replace(
            mujoco_settings(config), solref=(solref_ms / 1e3, 1.0), timestep_s=timestep
        )
        for window in args.windows:
            result = walk_mujoco(config, settings, landing_time_constants=window).metrics
            mean, peak = error_ratios(result, ideal)
            landing_ms = result.extra["mujoco"]["landing_s"] * 1e3
            status = result.status if result.status == "ok" else f"{result.status}: {result.reason}"
            print(
                f"| {solref_ms:g} | {timestep * 1e3:g} | {window:g} | {landing_ms:g} | {status} | "
                f"{result.steps_completed} | {mean} | {peak} |",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
