"""How closely the MJCF's M(q) and C q' + G match Pinocchio's air model (the docs' figure).

Draws states anywhere (root within 2 m, every angle in [-pi, pi], rates up to 10 m/s and
10 rad/s) for the nominal robot and for robots drawn uniformly in the paper's box (45 % mass,
45 % inertia, 10 % length, 20 % c.o.g., every link on its own), and prints the largest entry
of |M_mujoco - M_pinocchio| and |bias_mujoco - bias_pinocchio| beside the largest entry of
Pinocchio's M and bias.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

import numpy as np

from biped9.model import (
    PAPER_ERRORS,
    Robot,
    RobotParameters,
    UncertaintyModel,
    draw_parameters,
    nominal_parameters,
)
from biped9.mujoco import MujocoBiped


def largest_differences(params: RobotParameters, states: int, seed: int) -> np.ndarray:
    """(max |dM|, max |d bias|, max |M|, max |bias|) over ``states`` random states."""
    air, biped = Robot(params).model("left", "air"), MujocoBiped(params)
    rng = np.random.default_rng(seed)
    out = np.zeros(4)
    for _ in range(states):
        q = np.concatenate((rng.uniform(-2.0, 2.0, 2), rng.uniform(-np.pi, np.pi, 9)))
        v = rng.uniform(-10.0, 10.0, 11)
        M, bias = air.mass_matrix(q), air.nonlinear_effects(q, v)
        d_M = np.abs(biped.mass_matrix(q) - M).max()
        d_bias = np.abs(biped.bias(q, v) - bias).max()
        out = np.maximum(out, [d_M, d_bias, np.abs(M).max(), np.abs(bias).max()])
    return out


def main(argv: Sequence[str] | None = None) -> dict[str, np.ndarray]:
    """Print the largest differences for the nominal and the perturbed robots, and return them."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--states", type=int, default=1000, help="states per robot")
    parser.add_argument("--robots", type=int, default=50, help="perturbed robots (seeds 0..)")
    args = parser.parse_args(argv)
    nominal = nominal_parameters()
    found = {"nominal": largest_differences(nominal, args.states, seed=0)}
    perturbed = [
        largest_differences(
            draw_parameters(nominal, UncertaintyModel(PAPER_ERRORS, symmetric=False), seed=s),
            args.states,
            seed=s,
        )
        for s in range(args.robots)
    ]
    found["perturbed"] = np.max(perturbed, axis=0)
    for name, (d_M, d_bias, M, bias) in found.items():
        robots = "1 robot" if name == "nominal" else f"{args.robots} robots"
        print(
            f"{name} ({robots} x {args.states} states): max |dM| = {d_M:.1e} (max |M| {M:.1f}), "
            f"max |d(C q' + G)| = {d_bias:.1e} (max |C q' + G| {bias:.0f})"
        )
    return found


if __name__ == "__main__":
    main()
