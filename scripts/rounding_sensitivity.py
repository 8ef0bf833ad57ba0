"""How far a walk moves when one torque changes in its last bit: the walk's own sensitivity.

Walks each robot twice with the same code: as it is, and with one joint torque moved up by one
unit in the last place (``np.nextafter``) at one control tick. The difference between the two
is what any rounding-level change (another CPU's BLAS kernels, another order of a sum) can do
to that walk. A walking robot keeps it small; a robot that falls, scuffs or whose sole rocks
through many contact events amplifies it (docs/sweeps.md, "Cost", sixth round).

The robots are ``biped9 walk --errors paper --seed N`` (odd seeds with ``--independent-links``),
each in a worker process; the table gives both statuses, the contact events' counts, the largest
difference of the world pose ``q_world`` [rad or m], and both reasons where they differ.

    python scripts/rounding_sensitivity.py --seeds 0,2,6,7,10,20,21,23 --steps 3
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor

import numpy as np

#: The tick whose torque is moved by default (0.2 s into the walk), and the joint (8-chain).
TICK, JOINT = 100, 2


def walk_once(seed: int, steps: int, tick: int | None, joint: int) -> tuple:
    """(status, reason, number of events, q_world) of the seed's walk, perturbed at ``tick``.

    ``tick`` None: unperturbed. The perturbation wraps `ControlTick.torques` for the walk's
    length (and puts it back after).
    """
    from biped9.cli.main import build_parser
    from biped9.cli.walk_command import config_from_args
    from biped9.sim import control_tick
    from biped9.sim.simulator import walk

    original = control_tick.ControlTick.torques
    ticks = [0]

    def torques(self: control_tick.ControlTick, *args: object, **kwargs: object) -> tuple:
        tau, *rest = original(self, *args, **kwargs)  # type: ignore[arg-type]
        ticks[0] += 1
        if ticks[0] == tick:
            tau = tau.copy()
            tau[joint] = np.nextafter(tau[joint], np.inf)
        return (tau, *rest)

    argv = ["walk", "--steps", str(steps), "--errors", "paper", "--seed", str(seed)]
    if seed % 2:
        argv.append("--independent-links")
    config, _ = config_from_args(build_parser("walk").parse_args(argv), record=True)
    control_tick.ControlTick.torques = torques  # type: ignore[method-assign]
    try:
        result = walk(config)
    finally:
        control_tick.ControlTick.torques = original  # type: ignore[method-assign]
    assert result.trajectory is not None
    metrics = result.metrics
    return metrics.status, metrics.reason, len(result.events), result.trajectory.q_world


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", default="0,6,21,23", help="comma-separated draw seeds")
    parser.add_argument("--steps", type=int, default=3)
    parser.add_argument("--tick", type=int, default=TICK, help="the control tick perturbed")
    parser.add_argument("--joint", type=int, default=JOINT, help="its joint, 0-7")
    parser.add_argument("--workers", type=int, default=2, help="processes (1: this one)")
    args = parser.parse_args(argv)
    seeds = [int(s) for s in args.seeds.split(",")]
    jobs = [(seed, args.steps, tick, args.joint) for seed in seeds for tick in (None, args.tick)]
    if args.workers == 1:
        runs = [walk_once(*job) for job in jobs]
    else:
        with ProcessPoolExecutor(args.workers) as pool:
            runs = list(pool.map(walk_once, *zip(*jobs, strict=True)))
    print(f"one ulp on joint {args.joint}'s torque at tick {args.tick}, {args.steps} steps")
    print("| seed | status | perturbed | events | perturbed | max q_world diff | reasons |")
    print("|---|---|---|---|---|---|---|")
    for seed, (plain, moved) in zip(seeds, zip(runs[::2], runs[1::2], strict=True), strict=True):
        (status, reason, events, q), (status_p, reason_p, events_p, q_p) = plain, moved
        diff = f"{np.abs(q - q_p).max():.2e}" if q.shape == q_p.shape else "(other length)"
        why = "" if reason == reason_p else f"{reason} / {reason_p}"
        print(f"| {seed} | {status} | {status_p} | {events} | {events_p} | {diff} | {why} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
