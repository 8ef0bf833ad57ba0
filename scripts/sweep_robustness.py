"""The paper's robustness claim as a table: 0, 45, 100, 200 % x three controllers x the filter.

The paper (Section 5) reports that the sliding-mode controller, which assumes 45 % mass and
inertia errors (and 10 % lengths, 20 % c.o.g. distances), tracks the gait with the real robot
45 % off, and stays robust with the masses and inertias 200 % off (Fig. 10). This script runs
that question as sweeps (`biped9 sweep`) over the whole box: at a level e the masses and
inertias are e off and the lengths and c.o.g. distances stay in the paper's 10 % / 20 % (box
e,e,0.1,0.2; level 0 is the nominal robot), ``--samples`` robots per level built symmetric,
drawn uniform in [1 - e, 1 + e] below 100 % and log-uniform in [1/(1 + e), 1 + e] from 100 % on,
each walked by the sliding-mode, computed-torque and PD controllers, with the contact filter
(the default) and without it (``--no-contact-filter``: the controllers as the paper writes
them). One sweep per level and filter, in ``DIR/<filter>/e<level>``.

It prints, and writes to ``DIR/robustness.md``, a line per level: per controller and filter the
success rate (walked every step, status ok) and the median mean tracking error.

With ``--stability`` every walk that is ok also gets the analysis of ``biped9 stability``
(`biped9.sweep.stability_columns`: its largest |Floquet multiplier|), and ``DIR/margin.md``,
``margin.csv`` and ``margin.png`` give the stability margin against the level. An analysis walks
about 120 steps, so that is for a few robots: e.g. ``--samples 3 --controllers smc --filters
filtered --stability``, 10 cases and about an hour of a core.

Usage: ``python scripts/sweep_robustness.py --out DIR [--samples 20] [--steps 5]
[--controllers smc,computed-torque,pd] [--filters filtered,unfiltered] [--stability]
[--workers W | --scheduler ADDRESS | --dask-local N]``; the default, 20 samples, makes
2 x (3 + 3 x 3 x 20) = 366 cases. Interrupted, the same command resumes.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from biped9.cli import exit_codes
from biped9.cli.main import main as biped9_main
from biped9.sweep import load_rows, summarize

#: The mass and inertia errors of the paper's claim (45 % assumed, 200 % in its Fig. 10).
LEVELS = (0.0, 0.45, 1.0, 2.0)
#: The length and c.o.g.-distance errors every level keeps (the paper's box).
LENGTH_COM = (0.10, 0.20)
CONTROLLERS = ("smc", "computed-torque", "pd")
FILTERS = {"filtered": [], "unfiltered": ["--no-contact-filter"]}


def level_sweep(level: float) -> list[str]:
    """The ``--box`` and ``--levels`` of the sweep of mass and inertia error ``level``."""
    if level == 0.0:  # the nominal robot: one case per controller
        return ["--box", "paper", "--levels", "0"]
    box = ",".join(f"{e:g}" for e in (level, level, *LENGTH_COM))
    return ["--box", box, "--levels", "1"]


def robustness_table(summary: pd.DataFrame) -> str:
    """Markdown: a line per level, per controller and filter "success % of n (median error)".

    ``summary`` is `summarize`'s table with ``level`` the mass and inertia error and a
    ``filter`` column.
    """
    present = set(summary["controller"]), set(summary["filter"])
    columns = [(c, f) for c in CONTROLLERS for f in FILTERS if c in present[0] and f in present[1]]
    lines = [
        "| mass, inertia error | " + " | ".join(f"{c}, {f}" for c, f in columns) + " |",
        "|---|" + "---|" * len(columns),
    ]
    by = summary.set_index(["level", "controller", "filter"])
    for level in sorted(set(summary["level"])):
        cells = []
        for controller, filtered in columns:
            if (level, controller, filtered) not in by.index:
                cells.append("–")
                continue
            line = by.loc[(level, controller, filtered)]
            error = line["mean_error_median_rad"]
            error_text = "–" if math.isnan(error) else f"{error:.2g} rad"
            cells.append(
                f"{100 * line['success_rate']:.0f} % of {int(line['cases'])} ({error_text})"
            )
        lines.append(f"| {100 * level:g} % | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _figure(value: float) -> str:
    return "–" if math.isnan(value) else f"{value:.2g}"


def margin_table(summary: pd.DataFrame) -> str:
    """Markdown: per level, controller and filter, the robots, ok, analysed, stable, and the
    median and worst max |multiplier| (``summary`` as for `robustness_table`, of sweeps with
    the stability columns)."""
    lines = [
        "| mass, inertia error | controller | filter | robots | ok | analysed | stable "
        "| max \\|multiplier\\| median | worst |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for line in summary.sort_values(["level", "controller", "filter"]).to_dict("records"):
        lines.append(
            f"| {100 * line['level']:g} % | {line['controller']} | {line['filter']} "
            f"| {line['cases']} | {line['ok']} | {line['analysed']} | {line['stable_cases']} "
            f"| {_figure(line['max_abs_multiplier_median'])} "
            f"| {_figure(line['max_abs_multiplier_max'])} |"
        )
    return "\n".join(lines) + "\n"


def write_margin(out: Path, summary: pd.DataFrame) -> str:
    """``out/margin.csv``, ``margin.md`` and ``margin.png`` of stability sweeps; the text."""
    summary.to_csv(out / "margin.csv", index=False)
    text = (
        "# The gait's stability margin against the uncertainty level\n\n"
        "Each walk that is ok, analysed by `biped9 stability`: its largest |Floquet multiplier| "
        "(below 1, a stable limit cycle; a perturbation keeps at most that fraction of itself "
        "per step near the cycle).\n\n" + margin_table(summary)
    )
    (out / "margin.md").write_text(text)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from biped9.plots.sweep import plot_margin_vs_level

    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for filtered, lines in summary.groupby("filter"):
        plot_margin_vs_level(lines.assign(controller=lines["controller"] + f", {filtered}"), ax)
    fig.tight_layout()
    fig.savefig(out / "margin.png", dpi=120)
    plt.close(fig)
    return text


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path("sweep-robustness"), metavar="DIR")
    parser.add_argument("--samples", default="20")
    parser.add_argument("--steps", default="5")
    parser.add_argument("--seed", default="0")
    parser.add_argument("--controllers", default=",".join(CONTROLLERS))
    parser.add_argument("--filters", default=",".join(FILTERS))
    parser.add_argument("--stability", action="store_true")
    parser.add_argument("--workers", default=None)
    parser.add_argument("--scheduler", default=None)
    parser.add_argument("--dask-local", default=None)
    parser.add_argument("--no-progress", action="store_true")
    parser.add_argument("--no-plots", action="store_true")
    args = parser.parse_args(argv)
    filters = [name.strip() for name in args.filters.split(",") if name.strip()]
    unknown = sorted(set(filters) - set(FILTERS))
    if unknown or not filters:
        parser.error(f"--filters: choose from {', '.join(FILTERS)}, got {args.filters!r}")
    common = ["--samples", args.samples, "--steps", args.steps, "--seed", args.seed]
    common += ["--controllers", args.controllers] + ["--stability"] * args.stability
    for option in ("workers", "scheduler", "dask_local"):
        value = getattr(args, option)
        if value is not None:
            common += [f"--{option.replace('_', '-')}", value]
    common += ["--no-progress"] * args.no_progress + ["--no-plots"] * args.no_plots
    summaries, worst = [], exit_codes.OK
    for filtered in filters:
        flags = FILTERS[filtered]
        for level in LEVELS:
            out = args.out / filtered / f"e{level:g}"
            code = biped9_main(["sweep", "--out", str(out), *level_sweep(level), *common, *flags])
            if code not in (exit_codes.OK, exit_codes.NOT_OK):  # NOT_OK: a case raised
                return code
            worst = max(worst, code)
            summary = summarize(load_rows(out))
            summaries.append(summary.assign(level=level, filter=filtered))
    summary = pd.concat(summaries, ignore_index=True)
    summary.to_csv(args.out / "robustness.csv", index=False)
    text = (
        "# The paper's robustness claim, as sweeps\n\n"
        f"Success rate (status ok: walked {args.steps} steps, contact feasible at every tick) "
        "and median mean |tracking error|, robots built symmetric with the masses and inertias "
        f"the level off and the lengths and c.o.g. distances {100 * LENGTH_COM[0]:g} % / "
        f"{100 * LENGTH_COM[1]:g} % off; the controllers assume 45 % / 45 % / 10 % / 20 %. "
        "Filtered: the contact filter (the default); unfiltered: `--no-contact-filter`."
        "\n\n" + robustness_table(summary)
    )
    (args.out / "robustness.md").write_text(text)
    if args.stability:
        text += "\n" + write_margin(args.out, summary)
    print()
    print(text, end="")
    return worst  # 1 if a case raised: its rows say "error"


if __name__ == "__main__":
    raise SystemExit(main())
