"""``biped9 reproduce --out DIR``: the paper's experiments, its table beside ours, the figures.

The table goes to stdout; a progress bar of the walks (four per plant) and the list of files
written go to stderr. ``--plant both`` runs every walk on the ideal plant and on MuJoCo's floor,
one row each in the table. Bad options and an output directory that cannot be written are
refused before the walks; the files are written whole or not at all.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tqdm import tqdm

from biped9.cli import exit_codes
from biped9.experiments.paper import (
    PLANT_CHOICES,
    experiments,
    markdown_table,
    plants_of,
    reproduce,
)
from biped9.outputs import check_output_dir
from biped9.sim.plants import require_plant


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``reproduce`` subcommand."""
    parser = subparsers.add_parser(
        "reproduce",
        help="run the paper's experiments; write its table beside ours, the figures, an animation",
        description="Run the paper's Section 5 experiments under the sliding-mode controller: "
        "45 % uncertainty (Figs. 6-9; true robot drawn in the box and at its upper corner) and "
        "200 % mass/inertia error (Fig. 10); write table.md, table.csv, the figures and "
        "animation.html (the 45 % walk) into DIR, and print the table.",
        epilog=exit_codes.epilog(
            "every walk ran and every file is written; the statuses of the perturbed robots "
            "are the findings, in the table (a fall there is an answer, not a failure)",
            "it ran, but the nominal robot did not walk (on a plant it ran on): the reference "
            "point of the table is missing (files written all the same)",
        ),
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=Path("results"),
        metavar="DIR",
        help="output directory (default ./results)",
    )
    parser.add_argument("--steps", type=int, default=5, help="steps of the 45 %% walks (default 5)")
    parser.add_argument(
        "--long-steps", type=int, default=10, help="steps of the 200 %% walk (default 10)"
    )
    parser.add_argument("--seed", type=int, default=0, help="seed of the uniform draw (default 0)")
    parser.add_argument(
        "--plant",
        choices=PLANT_CHOICES,
        default="ideal",
        help="where the robots walk: biped9's exact hybrid model (ideal, default), MuJoCo's "
        "floor with the support toe held (mujoco: needs the mujoco extra), or both side by side",
    )
    parser.add_argument("--no-animation", action="store_true", help="skip animation.html")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar (stderr)")
    parser.set_defaults(run=run)
    return parser


def run(args: argparse.Namespace) -> int:
    """Reproduce, print the table; 0 when the nominal robot walked on every plant, else 1."""
    plants = plants_of(args.plant)
    # refuse bad options and an output directory in the way before the bar shows
    chosen = experiments(args.steps, args.long_steps, args.seed, plants)
    check_output_dir(args.out)
    for plant in plants:
        require_plant(plant)
    with tqdm(
        total=len(chosen),
        desc="reproduce",
        unit="walk",
        file=sys.stderr,
        disable=args.no_progress,
        dynamic_ncols=True,
    ) as bar:

        def done(name: str) -> None:
            bar.set_postfix_str(name)
            bar.update(1)

        rows, results = reproduce(
            args.out,
            args.steps,
            args.long_steps,
            args.seed,
            plants=plants,
            animation=not args.no_animation,
            progress=done,
        )
    print(markdown_table(rows))
    print(
        f"wrote {args.out}: table.md, table.csv, the figures"
        + ("" if args.no_animation else ", animation.html"),
        file=sys.stderr,
    )
    nominal = [results[e.key].metrics.status for e in chosen if e.name == "nominal"]
    return exit_codes.OK if set(nominal) == {"ok"} else exit_codes.NOT_OK
