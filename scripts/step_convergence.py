"""How far the plant's RK4 step moves a walk: the yardstick for a change of results.

Walks the nominal robot, the 45 % upper corner and box robots (`UncertaintyModel(PAPER_ERRORS)`,
seeds ``--seeds``) with 1, 2 (the default, 1 ms) and 4 RK4 substeps per 2 ms control tick,
and compares each with the same walk at ``--finest`` substeps. It prints, per robot and step
count: the status, whether the contact events are the same (kinds and points), the largest
difference of the world pose ``q_world`` [rad, m] and of the torques [N m], and the largest
relative energy residual of the walk's audit.

The default's own distance from the finer walk is how exactly the toolkit knows a walk at all;
a change of code that moves results by less than it is below the walk's numerical accuracy
(docs/sweeps.md, "Cost").

    python scripts/step_convergence.py                       # nominal, upper corner, seeds 0-3
    python scripts/step_convergence.py --seeds 4-15 --no-corners --steps 3
"""

from __future__ import annotations

import argparse
from collections.abc import Iterator, Sequence

import numpy as np

from biped9.model import PAPER_ERRORS, UncertaintyModel, nominal_parameters
from biped9.model.parameters import RobotParameters
from biped9.model.perturb import draw_parameters
from biped9.sim.config import WalkConfig
from biped9.sim.simulator import WalkResult, walk

SUBSTEPS = (1, 2, 4)
HEADER = (
    "| robot | substeps | status | same events | max q_world diff | max torque diff "
    "| energy residual |\n|---|---|---|---|---|---|---|"
)


def robots(seeds: range, corners: bool) -> Iterator[tuple[str, RobotParameters | None]]:
    """(name, true parameters) of the robots walked (None: the nominal robot)."""
    nominal = nominal_parameters()
    if corners:
        yield "nominal", None
        yield "upper", draw_parameters(nominal, UncertaintyModel(PAPER_ERRORS, draw="upper"), None)
    for seed in seeds:
        yield f"box {seed}", draw_parameters(nominal, UncertaintyModel(PAPER_ERRORS), seed)


def compare(run: WalkResult, finest: WalkResult) -> tuple[str, float, float]:
    """(same events, max |q_world difference|, max |torque difference|) of two walks.

    The events are compared by kind and points. The differences need the same ticks (the same
    events, at the same instants to 1e-6 s); otherwise they are nan. A nan in either walk (it
    diverged) shows as nan.
    """
    same_events = [e[1:] for e in run.events] == [e[1:] for e in finest.events]
    a, b = run.trajectory, finest.trajectory
    assert a is not None and b is not None
    if not same_events:
        return "no", float("nan"), float("nan")
    if a.t.shape != b.t.shape or not np.allclose(a.t, b.t, rtol=0.0, atol=1e-6):
        return "yes, other ticks", float("nan"), float("nan")
    pose = float(np.max(np.abs(a.q_world - b.q_world)))
    return "yes", pose, float(np.max(np.abs(a.torque - b.torque)))


def seed_range(text: str) -> range:
    """The seeds of "0-3" (0, 1, 2, 3) or "5" (5)."""
    first, dash, last = text.partition("-")
    if not first.isdigit() or (dash and not last.isdigit()):
        raise argparse.ArgumentTypeError(f"seeds are N or N-M, got {text!r}")
    return range(int(first), int(last if dash else first) + 1)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=seed_range, default=range(4), help="box seeds, e.g. 0-3")
    parser.add_argument("--steps", type=int, default=3, help="steps per walk (default 3)")
    parser.add_argument("--finest", type=int, default=8, help="substeps of the compared walk")
    parser.add_argument(
        "--no-corners", dest="corners", action="store_false", help="box robots only"
    )
    args = parser.parse_args(argv)
    if args.finest < max(SUBSTEPS):
        parser.error(f"--finest must be at least {max(SUBSTEPS)}, got {args.finest}")
    print(HEADER)
    for name, params in robots(args.seeds, args.corners):
        compared = sorted({*SUBSTEPS, args.finest})
        runs = {
            sub: walk(WalkConfig(steps=args.steps, substeps=sub, true_params=params))
            for sub in compared
        }
        for sub in compared:
            m = runs[sub].metrics
            if sub == args.finest:
                cells = "(the reference) | | "
            else:
                same, pose, torque = compare(runs[sub], runs[args.finest])
                cells = f"{same} | {pose:.1e} | {torque:.1e} "
            print(f"| {name} | {sub} | {m.status} | {cells}| {m.max_energy_residual_rel:.1e} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
