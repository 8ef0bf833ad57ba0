"""The paper's robots and a sample of its box on both plants, side by side (docs/contact.md).

Two tables, each robot under the paper's SMC on the ideal plant (biped9's exact hybrid model)
and on the MuJoCo plant (the support toe held, `biped9.mujoco.plant_loop`):

1. the walks of `biped9 reproduce` (nominal, 45 % uniform and upper corner, the x3 robot) on
   both plants: status, steps, the step errors, the floor's foot rotation and slip, and the
   energy each step loses at its landing (the ideal plant's plastic impacts, MuJoCo's floor
   dissipation);
2. ``--samples`` robots drawn uniformly in the paper's 45/45/10/20 % box (`biped9 sweep --box
   paper --levels 1`, seed 0), swept on each plant into ``DIR/box-<plant>`` (resumable): how
   many walk on each, on both, on one only, and the MuJoCo / ideal ratio of their errors.

    python scripts/contact_table.py --out contact     # the tables of docs/contact.md
    python scripts/contact_table.py --out contact --samples 5 --steps 3
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from biped9.experiments.paper import experiments, run_experiments
from biped9.model import PAPER_ERRORS
from biped9.sim.metrics import RunMetrics
from biped9.sim.plants import PLANTS
from biped9.sweep import SweepSpec, run_sweep


def spread(values: Sequence[float], digits: str = ".2e") -> str:
    """ "a-b" of the finite values ("-" for none; one value alone)."""
    finite = [v for v in values if math.isfinite(v)]
    if not finite:
        return "-"
    low, high = min(finite), max(finite)
    return f"{low:{digits}}" if low == high else f"{low:{digits}}-{high:{digits}}"


def walk_row(name: str, plant: str, metrics: RunMetrics) -> str:
    """One line of the first table."""
    steps = metrics.steps
    first, later = steps[:1], steps[1:]
    floor = metrics.extra.get("floor", {})
    status = metrics.status if metrics.status == "ok" else f"{metrics.status}, {metrics.reason}"
    return (
        f"| {name} | {plant} | {status} | {metrics.steps_completed} | "
        + (
            f"{first[0].mean_abs_error_rad:.2e} / {first[0].max_abs_error_rad:.2e}"
            if first
            else "-"
        )
        + f" | {spread([s.mean_abs_error_rad for s in later])}"
        + f" / {spread([s.max_abs_error_rad for s in later])}"
        + f" | {spread([1e3 * r for r in floor.get('foot_rotation_rad', [])], '.2f')}"
        + f" | {spread([1e3 * s for s in floor.get('slip_m', [])], '.2f')}"
        + f" | {spread([s.impact_energy_loss_j for s in later], '.2f')} |"
    )


def paper_walks(steps: int, workers: int) -> None:
    """The first table."""
    chosen = experiments(steps, steps, 0, PLANTS)
    with ProcessPoolExecutor(workers) as pool:
        results = run_experiments(chosen, pool)
    print(
        "| robot | plant | status | steps | step 1 mean / max err [rad] | "
        "later steps' mean / max err [rad] | foot rotation [mrad] | slip [mm] | "
        "landing loss per step [J] |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for experiment in chosen:
        print(walk_row(experiment.name, experiment.plant, results[experiment.key].metrics))


def box_sample(out: Path, samples: int, steps: int, workers: int) -> None:
    """The second table."""
    rows = {}
    with ProcessPoolExecutor(workers) as pool:
        for plant in PLANTS:
            spec = SweepSpec(
                levels=(1.0,),
                controllers=("smc",),
                samples=samples,
                steps=steps,
                box=PAPER_ERRORS,
                plant=plant,
            )
            rows[plant] = run_sweep(spec, pool, out / f"box-{plant}").set_index("case_id")
    ideal, mujoco = rows["ideal"], rows["mujoco"]
    ok_i, ok_m = ideal["status"] == "ok", mujoco["status"] == "ok"
    both = ok_i & ok_m
    ratio = mujoco.loc[both, "mean_abs_error_rad"] / ideal.loc[both, "mean_abs_error_rad"]
    peak = mujoco.loc[both, "max_abs_error_rad"] / ideal.loc[both, "max_abs_error_rad"]
    print(f"{samples} robots uniform in the paper's box (seed 0), {steps} steps, SMC:")
    print("| plant | ok | statuses | median mean err [rad] |")
    print("|---|---|---|---|")
    for plant, table in rows.items():
        counts = table["status"].value_counts()
        statuses = ", ".join(f"{s} {n}" for s, n in counts.items())
        median = table.loc[table["status"] == "ok", "mean_abs_error_rad"].median()
        print(f"| {plant} | {int(counts.get('ok', 0))} | {statuses} | {median:.2e} |")
    print(
        f"ok on both: {int(both.sum())}; ideal only: {int((ok_i & ~ok_m).sum())} "
        f"({', '.join(ideal.index[ok_i & ~ok_m])}); MuJoCo only: {int((ok_m & ~ok_i).sum())} "
        f"({', '.join(ideal.index[ok_m & ~ok_i])}); neither: {int((~ok_i & ~ok_m).sum())}"
    )
    if both.any():
        print(
            f"MuJoCo / ideal, over the robots ok on both: mean error median {ratio.median():.2f} "
            f"(range {ratio.min():.2f}-{ratio.max():.2f}), max error median "
            f"{peak.median():.2f} (range {peak.min():.2f}-{peak.max():.2f})"
        )
    for plant, table in rows.items():
        for case_id, reason in table.loc[table["status"] != "ok", "reason"].items():
            print(f"- {case_id} not ok on the {plant} plant: {reason}")
    walked = mujoco.loc[ok_m]
    if not walked.empty:
        print(
            f"MuJoCo's ok walks: foot rotation up to "
            f"{1e3 * np.nanmax(walked['max_foot_rotation_rad']):.2f} mrad, slip up to "
            f"{1e3 * np.nanmax(walked['max_slip_m']):.2f} mm, the weld pulling on the toe on "
            f"{spread(list(walked['toe_pull_ticks']), '.0f')} ticks of "
            f"{spread(list(walked['control_ticks']), '.0f')}"
        )


def main(argv: Sequence[str] | None = None) -> int:
    """Print both tables as markdown."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True, help="where the box sweeps go")
    parser.add_argument("--samples", type=int, default=20, help="box robots (default 20)")
    parser.add_argument("--steps", type=int, default=5, help="steps per walk (default 5)")
    parser.add_argument("--workers", type=int, default=2, help="processes (default 2)")
    args = parser.parse_args(argv)
    paper_walks(args.steps, args.workers)
    print()
    box_sample(args.out, args.samples, args.steps, args.workers)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
