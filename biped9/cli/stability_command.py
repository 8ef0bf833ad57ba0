"""``biped9 stability``: is the closed-loop gait a stable limit cycle? (issue 13).

The robot, controller and plant are walk's options. The walk warms up from standing, then the
step-to-step map on the section just after touchdown is analysed: its fixed point by Newton, the
multipliers (eigenvalues of DP, central differences at two steps) and the steps the warm-up's
landing takes to converge; with ``--basin N``, the basin along N random changes of the joint
rates (`biped9.stability.biped_basin`). Each evaluation of the map is one step walked (about 5 s),
and the analysis takes about 2 (m + 1) per Newton iteration plus 4 m for the multipliers, m = 14;
the basin about log2(max / tol) starts of a few steps per direction.
"""

from __future__ import annotations

import argparse
import json
import sys

from tqdm import tqdm

from biped9.cli import exit_codes
from biped9.cli.options import add_params_option
from biped9.cli.walk_command import config_from_args
from biped9.cli.walk_options import (
    add_common_walk_options,
    add_contact_options,
    add_controller_options,
    add_plant_options,
    parse_fraction,
)
from biped9.stability.biped_analysis import BipedStability, analyze_biped
from biped9.stability.biped_basin import BasinSettings
from biped9.stability.biped_map import BIPED_MULTIPLIER_STEPS, WARMUP_STEPS
from biped9.stability.settings import StabilitySettings


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``stability`` subcommand."""
    defaults = StabilitySettings()
    parser = subparsers.add_parser(
        "stability",
        help="the gait's step-to-step map: fixed point, Floquet multipliers, convergence",
        description="Walk the robot (walk's options), place the Poincare section just after a "
        "touchdown, and find the step-to-step map's fixed point (Newton), its multipliers "
        "(eigenvalues of the map's Jacobian, central differences at two steps) and the steps "
        "the walk takes to converge to it. Slow: each evaluation of the map walks a step.",
        epilog=exit_codes.epilog(
            "a fixed point was found and every multiplier is inside the unit circle",
            "no fixed point (the robot fell, or the map has none near the walk), or an "
            "unstable one",
        ),
    )
    add_common_walk_options(parser)
    add_controller_options(parser)
    add_plant_options(parser)
    add_params_option(parser)
    add_contact_options(parser)
    parser.add_argument(
        "--warmup",
        type=int,
        default=WARMUP_STEPS,
        help=f"steps walked from standing before the section (default {WARMUP_STEPS})",
    )
    parser.add_argument(
        "--tol",
        type=float,
        default=defaults.tol,
        help=f"Newton stops at |P(y) - y| <= tol (default {defaults.tol:g})",
    )
    parser.add_argument(
        "--newton-step",
        type=float,
        default=defaults.newton_step,
        metavar="H",
        help=f"relative difference step of Newton's Jacobian (default {defaults.newton_step:g}; "
        "a landing that grazes the section may want 1e-6)",
    )
    steps = ",".join(f"{h:g}" for h in BIPED_MULTIPLIER_STEPS)
    parser.add_argument(
        "--multiplier-steps",
        default=steps,
        metavar="H1,H2",
        help=f"relative difference steps of the multipliers, the reported one first (default "
        f"{steps}: the landing grazes the section, its other sole points a few um up, and a "
        "step of 1e-4 puts them into the ground)",
    )
    basin = BasinSettings()
    parser.add_argument(
        "--basin",
        type=int,
        default=0,
        metavar="N",
        help="also estimate the basin: the largest change of the joint rates just after "
        "touchdown, along N seeded random directions, from which the walk returns to the fixed "
        "point (default 0: not estimated; costs several times the analysis)",
    )
    parser.add_argument(
        "--basin-max",
        type=float,
        default=basin.max_radius,
        metavar="R",
        help=f"the largest change tried [rad/s] (default {basin.max_radius:g}); the bisection "
        f"stops at {basin.radius_tol:g} rad/s",
    )
    parser.add_argument("--json", action="store_true", help="print the analysis as one JSON object")
    parser.add_argument(
        "--no-progress", action="store_true", help="no progress bar (stderr; none with --json)"
    )
    parser.set_defaults(run=run, steps=1)
    return parser


def format_stability(stability: BipedStability) -> str:
    """The analysis as a few lines of text."""
    result = stability.result
    lines = [
        f"section: just after {stability.support or '(none)'} touchdown, resting on "
        f"{', '.join(stability.contacts) or '-'}, dimension {result.fixed_point.size}",
        f"fixed point: {'found' if result.fixed_point_found else 'not found'}, residual "
        f"{result.fixed_point_residual:.3g} after {result.newton_iterations} Newton steps",
    ]
    if result.multipliers.size:
        values = ", ".join(f"{z.real:+.4g}{z.imag:+.4g}j" for z in result.multipliers)
        lines += [
            f"multipliers (step {result.multiplier_steps[0]:g}): {values}",
            f"max |multiplier| {result.max_abs_multiplier:.4g} (agreement between steps "
            f"{result.multiplier_agreement:.2g})",
        ]
    converge = result.steps_to_converge
    lines += [
        f"stable: {'yes' if result.stable else 'no'}; steps to converge from the warm-up's "
        f"landing: {converge if converge is not None else '-'}",
        f"steps walked: {stability.warmup_steps} warm-up + {result.map_evaluations}",
    ]
    if stability.basin is not None:
        basin = stability.basin
        capped = int(basin.capped.sum())
        lines.append(
            f"basin: {basin.minimum:.3g} rad/s (smallest of {len(basin.radii)} directions; "
            f"{capped} converged at the largest change tried, {basin.max_radius:g} rad/s)"
        )
    if result.reason:
        lines.append(f"note: {result.reason}")
    return "\n".join(lines)


def parse_steps(option: str, text: str) -> tuple[float, ...]:
    """Comma-separated difference steps as floats (`StabilitySettings` checks their values).

    Raises:
        ParameterError: one line naming the option, for a non-number.
    """
    return tuple(parse_fraction(option, part) for part in text.split(","))


def run(args: argparse.Namespace) -> int:
    """Analyse the gait and print it (or JSON); 0 if it is stable, else 1.

    The JSON carries, in ``true_robot``, how the plant was drawn (as ``walk --json``).
    """
    config, drawn = config_from_args(args, record=False)
    settings = StabilitySettings(
        tol=args.tol,
        newton_step=args.newton_step,
        multiplier_steps=parse_steps("--multiplier-steps", args.multiplier_steps),
    )
    basin = None
    if args.basin:
        seed = args.seed if args.seed is not None else 0
        basin = BasinSettings(directions=args.basin, seed=seed, max_radius=args.basin_max)
    # the map's evaluations: about 2 (m + 1) per Newton step and 4 m for the multipliers
    with tqdm(
        desc="stability: steps walked",
        unit="step",
        disable=args.json or args.no_progress,
        file=sys.stderr,
        leave=False,
        delay=0.5,  # bad input is refused before: no bar for it
    ) as bar:
        stability = analyze_biped(
            config, settings, args.warmup, lambda n: bar.update(1), basin=basin
        )
    if args.json:
        print(json.dumps({**stability.to_dict(), "true_robot": drawn}))
    else:
        print(format_stability(stability))
    return exit_codes.OK if stability.result.stable else exit_codes.NOT_OK
