"""Success rate against the left/right mismatch: how asymmetric a robot the walk tolerates.

A robot built symmetric has each left link equal to its right one; a real one is not quite. At
a mismatch e_lr each pair of links is split (`biped9.model.UncertaintyModel`: left f (1 + u/2),
right f (1 - u/2), u uniform in [-e_lr, e_lr], for masses, inertias, lengths and c.o.g.
distances alike) around the robot of the box at ``--level`` (default 0: the nominal robot, so
the curve measures the asymmetry alone). One `biped9 sweep` per mismatch, in
``DIR/m<mismatch>``, ``--samples`` robots each.

It prints, and writes to ``DIR/mismatch.md``, a line per mismatch (per controller the success
rate with its Wilson 95 % interval and the median mean tracking error), the largest mismatch
whose success rate is still >= 95 %, and the curve, ``DIR/mismatch.png``.

Usage: ``python scripts/sweep_mismatch.py --out DIR [--mismatches 0,0.01,...] [--samples 20]
[--steps 5] [--controllers smc] [--level 0] [--workers W]``. Interrupted, it resumes.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from biped9.cli import exit_codes
from biped9.cli.main import main as biped9_main
from biped9.sweep import load_rows, summarize

MISMATCHES = "0,0.01,0.02,0.03,0.05,0.075,0.1"
#: The success rate a tolerated mismatch keeps.
TOLERATED = 0.95


def tolerated(summary: pd.DataFrame, controller: str) -> float | None:
    """The largest mismatch up to which every mismatch's success rate is >= `TOLERATED`."""
    lines = summary[summary["controller"] == controller].sort_values("mismatch")
    best = None
    for mismatch, rate in zip(lines["mismatch"], lines["success_rate"], strict=True):
        if rate < TOLERATED:
            break
        best = float(mismatch)
    return best


def mismatch_table(summary: pd.DataFrame) -> str:
    """Markdown: a line per mismatch, per controller "ok/n, rate (CI), median error"."""
    controllers = list(dict.fromkeys(summary["controller"]))
    lines = [
        "| mismatch | " + " | ".join(controllers) + " |",
        "|---|" + "---|" * len(controllers),
    ]
    by = summary.set_index(["mismatch", "controller"])
    for mismatch in sorted(set(summary["mismatch"])):
        cells = []
        for controller in controllers:
            line = by.loc[(mismatch, controller)]
            cells.append(
                f"{int(line['ok'])}/{int(line['cases'])}, {100 * line['success_rate']:.0f} % "
                f"({100 * line['success_ci_low']:.0f}–{100 * line['success_ci_high']:.0f} %), "
                f"{line['mean_error_median_rad']:.2g} rad"
            )
        lines.append(f"| {100 * mismatch:g} % | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def plot_mismatch(summary: pd.DataFrame, path: Path) -> None:
    """The success rate against the mismatch (`biped9.plots.sweep.plot_success_rate`)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from biped9.plots.sweep import plot_success_rate

    ax = plot_success_rate(summary.assign(level=summary["mismatch"]))
    ax.axhline(100 * TOLERATED, color="0.6", lw=0.8, ls="--")
    ax.set_xlabel("left/right mismatch e_lr [%]")
    ax.set_title("Success rate vs left/right mismatch")
    ax.figure.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(ax.figure)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path("sweep-mismatch"), metavar="DIR")
    parser.add_argument("--mismatches", default=MISMATCHES)
    parser.add_argument("--samples", default="20")
    parser.add_argument("--steps", default="5")
    parser.add_argument("--controllers", default="smc")
    parser.add_argument("--level", default="0", help="the paper's box times this (default 0)")
    parser.add_argument("--seed", default="0")
    parser.add_argument("--workers", default=None)
    parser.add_argument("--no-progress", action="store_true")
    args = parser.parse_args(argv)
    common = ["--box", "paper", "--levels", args.level, "--samples", args.samples]
    common += ["--steps", args.steps, "--controllers", args.controllers, "--seed", args.seed]
    common += ["--no-plots"] + ["--no-progress"] * args.no_progress
    if args.workers is not None:
        common += ["--workers", args.workers]
    summaries, worst = [], exit_codes.OK
    for text in args.mismatches.split(","):
        mismatch = float(text)
        out = args.out / f"m{mismatch:g}"
        code = biped9_main(["sweep", "--out", str(out), "--mismatch", text, *common])
        if code not in (exit_codes.OK, exit_codes.NOT_OK):  # NOT_OK: a case raised
            return code
        worst = max(worst, code)
        summaries.append(summarize(load_rows(out)).assign(mismatch=mismatch))
    summary = pd.concat(summaries, ignore_index=True)
    summary.to_csv(args.out / "mismatch.csv", index=False)
    plot_mismatch(summary, args.out / "mismatch.png")
    verdicts = []
    for controller in dict.fromkeys(summary["controller"]):
        best = tolerated(summary, controller)
        tolerance = "none" if best is None else f"{100 * best:g} %"
        verdicts.append(f"- {controller}: tolerates (success >= 95 %) a mismatch up to {tolerance}")
    text = (
        "# Success rate against the left/right mismatch\n\n"
        f"Status ok over {args.steps} steps; robots at {args.level} x the paper's box, each "
        "pair of links split by the mismatch.\n\n"
        + mismatch_table(summary)
        + "\n"
        + "\n".join(verdicts)
        + "\n"
    )
    (args.out / "mismatch.md").write_text(text)
    print()
    print(text, end="")
    return worst  # 1 if a case raised: its rows say "error"


if __name__ == "__main__":
    raise SystemExit(main())
