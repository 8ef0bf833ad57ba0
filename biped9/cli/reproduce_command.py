"""``biped9 reproduce --out DIR``: the paper's experiments, its table beside ours, the figures."""

from __future__ import annotations

import argparse
from pathlib import Path

from biped9.errors import ParameterError


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``reproduce`` subcommand."""
    parser = subparsers.add_parser(
        "reproduce",
        help="run the paper's experiments; write its table beside ours, the figures, an animation",
        description="Run the paper's Section 5 experiments under the sliding-mode controller: "
        "45 %% uncertainty (Figs. 6-9; true robot drawn in the box and at its upper corner) and "
        "200 %% mass/inertia error (Fig. 10); write table.md, table.csv, the figures and "
        "animation.html (the 45 %% walk) into DIR, and print the table.",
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
    parser.add_argument("--no-animation", action="store_true", help="skip animation.html")
    parser.set_defaults(run=run)
    return parser


def run(args: argparse.Namespace) -> int:
    """Reproduce, print the table and the files written; 0 when every walk ran (any status)."""
    from biped9.experiments.paper import markdown_table, reproduce

    if args.steps < 2 or args.long_steps < 1:
        raise ParameterError(
            f"--steps must be >= 2 and --long-steps >= 1, got {args.steps}, {args.long_steps}"
        )
    print(
        f"running the paper's experiments into {args.out} (four closed-loop walks) ...", flush=True
    )
    rows, results = reproduce(args.out, args.steps, args.long_steps, args.seed)
    print(markdown_table(rows))
    if not args.no_animation:
        from biped9.experiments.paper import experiments
        from biped9.model.parameters import nominal_parameters
        from biped9.model.robot import Robot
        from biped9.viz import export_html

        trajectory = results["45% upper"].trajectory
        assert trajectory is not None
        upper = next(e for e in experiments(seed=args.seed) if e.name == "45% upper")
        robot = Robot(upper.true_parameters(nominal_parameters()))
        path = export_html(
            robot, trajectory.t, trajectory.q_world, trajectory.support, args.out / "animation.html"
        )
        print(f"animation: {path}")
    print(f"wrote {args.out}/table.md, table.csv, fig6..fig10 PNGs")
    return 0
