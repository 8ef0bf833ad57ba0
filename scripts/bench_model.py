"""Benchmark: the cost of biped9's model wrappers next to the bare Pinocchio calls.

For the kick model (support left, 8 dof) it times D (CRBA), C (Coriolis matrix), G, the ABA and
the contact Jacobians of A and B, once through `PhaseModel` and once as the bare Pinocchio call
on the same model and data, and prints the ratio. Target: a wrapper adds <= 20 % (ratio <= 1.2).

The bare Jacobian call returns Pinocchio's (6, nv) Jacobian; the wrapper returns the planar
(2, nv) rows (x, z), so the Jacobian is also compared with the bare call plus that row selection,
the same result a user of bare Pinocchio would compute.

Usage: ``python scripts/bench_model.py [--number N] [--repeat R]``; times are the best of R
repeats of N calls each.
"""

from __future__ import annotations

import argparse
import timeit
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from biped9.model import Robot

TARGET_RATIO = 1.2


def _best_pair(
    first: Callable[[], object], second: Callable[[], object], number: int, repeat: int
) -> tuple[float, float]:
    """Best time of one call [s] of each, over ``repeat`` runs of ``number`` calls.

    The runs alternate between the two calls, so both see the same load on a shared machine.
    """
    first(), second()  # warm up
    t_first, t_second = [], []
    for _ in range(repeat):
        t_first.append(timeit.timeit(first, number=number))
        t_second.append(timeit.timeit(second, number=number))
    return min(t_first) / number, min(t_second) / number


def cases(robot: Robot) -> list[tuple[str, Callable[[], object], Callable[[], object]]]:
    """(name, wrapper call, bare call) for the kick model at a fixed, generic state."""
    kick = robot.model("left", "kick")
    model, data = kick.model, kick.data
    rng = np.random.default_rng(0)
    q = rng.uniform(-0.5, 0.5, kick.nq)
    v = rng.uniform(-1.0, 1.0, kick.nv)
    tau = rng.uniform(-10.0, 10.0, kick.nv)
    world = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    out = [
        ("D  crba", lambda: kick.mass_matrix(q), lambda: pin.crba(model, data, q)),
        (
            "C  coriolis",
            lambda: kick.coriolis_matrix(q, v),
            lambda: pin.computeCoriolisMatrix(model, data, q, v),
        ),
        (
            "G  gravity",
            lambda: kick.gravity(q),
            lambda: pin.computeGeneralizedGravity(model, data, q),
        ),
        (
            "ABA",
            lambda: kick.forward_dynamics(q, v, tau),
            lambda: pin.aba(model, data, q, v, tau),
        ),
    ]
    for frame in ("right_A", "right_B"):
        fid = model.getFrameId(frame)
        out.append(
            (
                f"J  {frame}",
                lambda frame=frame: kick.contact_jacobian(q, frame),
                lambda fid=fid: pin.computeFrameJacobian(model, data, q, fid, world),
            )
        )
        out.append(
            (
                f"J  {frame} (bare + rows x, z)",
                lambda frame=frame: kick.contact_jacobian(q, frame),
                lambda fid=fid: pin.computeFrameJacobian(model, data, q, fid, world)[0:3:2],
            )
        )
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--number", type=int, default=20000, help="calls per repeat")
    parser.add_argument("--repeat", type=int, default=7, help="repeats (the best counts)")
    args = parser.parse_args(argv)
    robot = Robot()
    print(f"kick model, pinocchio {pin.__version__}, best of {args.repeat} x {args.number} calls")
    print(f"{'term':<32} {'biped9 [us]':>11} {'bare [us]':>10} {'ratio':>6}")
    misses = []
    for name, wrapped, bare in cases(robot):
        t_wrapped, t_bare = _best_pair(wrapped, bare, args.number, args.repeat)
        ratio = t_wrapped / t_bare
        flag = "" if ratio <= TARGET_RATIO else "  > target"
        if flag:
            misses.append(name)
        print(f"{name:<32} {t_wrapped * 1e6:>11.3f} {t_bare * 1e6:>10.3f} {ratio:>6.2f}{flag}")
    print(f"target: ratio <= {TARGET_RATIO}; above it: {', '.join(misses) or 'none'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
