"""The paper's robustness claim as a table: levels 0, 45 %, 100 %, 200 % x three controllers.

The paper (Section 5) reports that the sliding-mode controller, which assumes 45 % mass and
inertia errors, tracks the gait with the real robot 45 % off, and stays robust with the masses
and inertias 200 % off (Fig. 10). This script runs that question as a sweep (`biped9 sweep`):
``--samples`` robots per level, built symmetric (the left and right links share their draw),
the masses and inertias of every link pair and the trunk drawn (the paper's 200 % experiment
perturbs those two groups: ``--box 1,1,0,0``, the errors at level 1; ``--box`` changes it),
uniform in [1 - e, 1 + e] at 45 % and log-uniform in [1/(1 + e), 1 + e] from 100 % on, each
robot walked by the sliding-mode, computed-torque and PD controllers. It prints, and writes to
``DIR/robustness.md``, one line per level: per controller the success rate (walked every step,
status ok) and the median mean tracking error.

Usage: ``python scripts/sweep_robustness.py --out DIR [--samples 22] [--steps 5]
[--workers W | --scheduler ADDRESS | --dask-local N]``; the default, 22 samples, makes
3 + 3 x 22 x 3 = 201 cases. Interrupted, the same command resumes.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from biped9.cli.main import main as biped9_main
from biped9.sweep import load_rows, summarize

LEVELS = "0,0.45,1,2"
CONTROLLERS = ("smc", "computed-torque", "pd")


def robustness_table(summary: pd.DataFrame) -> str:
    """Markdown: a line per level, per controller "success % (median error rad)"."""
    controllers = [c for c in CONTROLLERS if c in set(summary["controller"])]
    lines = [
        "| level | " + " | ".join(controllers) + " |",
        "|---|" + "---|" * len(controllers),
    ]
    by = summary.set_index(["level", "controller"])
    for level in sorted(set(summary["level"])):
        cells = []
        for controller in controllers:
            if (level, controller) not in by.index:
                cells.append("–")
                continue
            line = by.loc[(level, controller)]
            error = line["mean_error_median_rad"]
            error_text = "–" if math.isnan(error) else f"{error:.3g} rad"
            cells.append(
                f"{100 * line['success_rate']:.0f} % of {int(line['cases'])} ({error_text})"
            )
        lines.append(f"| {100 * level:g} % | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path("sweep-robustness"), metavar="DIR")
    parser.add_argument("--samples", default="22")
    parser.add_argument("--steps", default="5")
    parser.add_argument("--levels", default=LEVELS)
    parser.add_argument("--box", default="1,1,0,0")
    parser.add_argument("--seed", default="0")
    parser.add_argument("--workers", default=None)
    parser.add_argument("--scheduler", default=None)
    parser.add_argument("--dask-local", default=None)
    parser.add_argument("--no-progress", action="store_true")
    parser.add_argument("--no-plots", action="store_true")
    args = parser.parse_args(argv)
    command = ["sweep", "--out", str(args.out), "--samples", args.samples, "--steps", args.steps]
    command += ["--levels", args.levels, "--box", args.box, "--seed", args.seed]
    command += ["--controllers", ",".join(CONTROLLERS)]
    for option in ("workers", "scheduler", "dask_local"):
        value = getattr(args, option)
        if value is not None:
            command += [f"--{option.replace('_', '-')}", value]
    command += ["--no-progress"] * args.no_progress + ["--no-plots"] * args.no_plots
    code = biped9_main(command)
    if code != 0:
        return code
    summary = summarize(load_rows(args.out))
    text = (
        "# The paper's robustness claim, as a sweep\n\n"
        f"Success rate (status ok: walked {args.steps} steps, contact feasible) and median mean "
        f"|tracking error|, robots built symmetric in the box {args.box} (mass, inertia, length, "
        "c.o.g.) times the level; the controllers assume 45 % / 45 % / 10 % / 20 %."
        "\n\n" + robustness_table(summary)
    )
    (args.out / "robustness.md").write_text(text)
    print()
    print(text, end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
