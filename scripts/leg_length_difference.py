"""How much the two legs differ in length when robots are drawn in a box, for docs/sweeps.md.

A leg's length is the hip's height above a flat foot with the leg straight: the ankle's height
over the sole (from the heel triangle) + shin + thigh. For ``--seeds`` robots drawn uniformly
in ``--errors`` (default: the paper's box), it prints the distribution of
|leg_left - leg_right| for the independent draw (every link on its own), the symmetric draw
(the default), and symmetric draws with left/right mismatches.

Usage: ``python scripts/leg_length_difference.py [--seeds 1000] [--errors paper]
[--mismatches 0.02,0.05,0.1]``.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

import numpy as np

from biped9.cli.walk_options import parse_errors
from biped9.model import (
    RobotParameters,
    UncertaintyModel,
    draw_parameters,
    foot_geometry,
    nominal_parameters,
)


def leg_length(params: RobotParameters, side: str) -> float:
    """The hip's height over a flat foot, with the leg straight [m]."""
    shin, thigh = params.link(f"{side}_shin"), params.link(f"{side}_thigh")
    return foot_geometry(params, side).ankle_height + shin.length + thigh.length


def differences(model: UncertaintyModel, seeds: int) -> np.ndarray:
    """|leg_left - leg_right| [m] of the robots of seeds 0 .. seeds-1."""
    nominal = nominal_parameters()
    robots = (draw_parameters(nominal, model, seed) for seed in range(seeds))
    return np.array([abs(leg_length(p, "left") - leg_length(p, "right")) for p in robots])


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, default=1000)
    parser.add_argument("--errors", default="paper")
    parser.add_argument("--mismatches", default="0.02,0.05,0.1")
    args = parser.parse_args(argv)
    errors = parse_errors("--errors", args.errors)
    models = {
        "independent links": UncertaintyModel(errors, symmetric=False),
        "symmetric": UncertaintyModel(errors),
    }
    for text in args.mismatches.split(","):
        models[f"symmetric, mismatch {float(text):g}"] = UncertaintyModel(
            errors, mismatch=float(text)
        )
    nominal = nominal_parameters()
    print(f"nominal leg length {leg_length(nominal, 'left'):.3f} m; {args.seeds} seeds")
    print("| draw | seed 0 [cm] | median [cm] | p90 [cm] | max [cm] | share > 5 cm |")
    print("|---|---|---|---|---|---|")
    for name, model in models.items():
        d = 100 * differences(model, args.seeds)
        print(
            f"| {name} | {d[0]:.1f} | {np.median(d):.1f} | {np.percentile(d, 90):.1f} "
            f"| {d.max():.1f} | {100 * np.mean(d > 5):.0f} % |"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
