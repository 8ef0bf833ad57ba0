"""Check that a change left the walk's results as they were: record two walks, or compare them.

The walks: the nominal robot's 5 steps under SMC, and the perturbed robot of
``biped9 walk --errors 0.45,0.45,0.1,0.2 --seed 0`` for its first step (a landing on a robot
whose controller model is wrong). Every recorded array of both trajectories (joint angles,
rates, torques, contact forces, the world pose ...) and the contact events are kept.

    python scripts/check_same_results.py --save before.npz     # on the old code
    python scripts/check_same_results.py --against before.npz  # on the new code

``--against`` prints, per walk and array, the largest difference, and exits 1 if an angle
(``joints``, ``q_world``) differs by more than ``--tol`` (default 1e-9 rad), if the walks have
different tick counts or events, or a status differs. It compares two versions of the code.

``--steps 2 --keep q_world,torque`` saves a small record: the test suite holds one
(`tests/data/walks_golden.npz`, `tests/sim/test_walk_golden.py`), so a change that moves the
walk fails a test; remake it with ``python scripts/check_same_results.py --steps 2 --keep
q_world,torque --save tests/data/walks_golden.npz`` only for a change meant to move it, and say
why in its commit.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from dataclasses import fields

import numpy as np

from biped9.model.parameters import nominal_parameters
from biped9.model.perturb import draw_factors, scale_parameters
from biped9.model.uncertainty import ParameterErrors, UncertaintyModel
from biped9.sim.config import WalkConfig
from biped9.sim.simulator import walk
from biped9.sim.trajectory import Trajectory

#: The arrays whose difference is an angle [rad]: held to --tol.
ANGLES = ("joints", "q_world")


def perturbed_config(steps: int) -> WalkConfig:
    """``biped9 walk --errors 0.45,0.45,0.1,0.2 --seed 0 --steps STEPS``."""
    model = UncertaintyModel(ParameterErrors(0.45, 0.45, 0.1, 0.2))
    true = scale_parameters(nominal_parameters(), draw_factors(model, 0))
    return WalkConfig(steps=steps, true_params=true)


def cases(steps: int = 5) -> dict[str, WalkConfig]:
    """The walks: the nominal robot's ``steps`` steps, and the perturbed robot's first step."""
    return {"nominal": WalkConfig(steps=steps), "perturbed": perturbed_config(1)}


def record(config: WalkConfig, keep: Sequence[str] | None = None) -> dict[str, np.ndarray]:
    """The walk's trajectory arrays (``keep``: these only, and ``t``), status and events."""
    result = walk(config)
    assert result.trajectory is not None
    names = [f.name for f in fields(Trajectory) if keep is None or f.name in {"t", *keep}]
    arrays = {name: np.asarray(getattr(result.trajectory, name)) for name in names}
    arrays["status"] = np.array(result.metrics.status)
    arrays["event_t"] = np.array([t for t, _, _ in result.events])
    arrays["event_what"] = np.array([f"{kind} {' '.join(p)}" for _, kind, p in result.events])
    return arrays


def compare(
    name: str, before: dict[str, np.ndarray], after: dict[str, np.ndarray], tol: float
) -> bool:
    """Print the differences of one walk; whether its angles agree within ``tol``."""
    ok = True
    for key in ("status", "event_what"):
        if before[key].shape != after[key].shape or not np.array_equal(before[key], after[key]):
            print(f"{name}: {key} differs: {before[key]} vs {after[key]}")
            ok = False
    if before["t"].shape != after["t"].shape:
        print(f"{name}: {len(before['t'])} ticks before, {len(after['t'])} after")
        return False
    for key in sorted(before.keys() - after.keys()):
        print(f"{name}: {key} is in the record but not in this walk")
        ok = False
    for key in sorted(before.keys() & after.keys()):
        if before[key].dtype.kind not in "fcbiu" or key == "event_what":
            if not np.array_equal(before[key], after[key]):
                print(f"{name}: {key} differs")
                ok = False
            continue
        a, b = before[key].astype(float), after[key].astype(float)
        same_nan = np.isnan(a) == np.isnan(b)
        finite = np.isfinite(a) & np.isfinite(b)
        diff = np.abs(np.where(finite, a, 0.0) - np.where(finite, b, 0.0))
        worst = float(diff.max(initial=0.0))
        if not np.all(same_nan) or not np.array_equal(np.isinf(a), np.isinf(b)):
            print(f"{name}: {key}: non-finite entries differ")
            ok = False
        flag = ""
        if key in ANGLES and worst > tol:
            flag, ok = "  <-- beyond tolerance", False
        print(f"{name:9s} {key:20s} max |after - before| = {worst:.3e}{flag}")
    return ok


def main(argv: Sequence[str] | None = None) -> int:
    """Save or compare the two walks (module doc)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--save", help="write the walks to this .npz")
    group.add_argument("--against", help="compare with the walks in this .npz")
    parser.add_argument("--tol", type=float, default=1e-9, help="angle tolerance [rad]")
    parser.add_argument("--steps", type=int, default=5, help="the nominal walk's steps")
    parser.add_argument("--keep", help="the trajectory arrays to save, e.g. q_world,torque")
    args = parser.parse_args(argv)
    keep = args.keep.split(",") if args.keep else None
    now = {name: record(config, keep) for name, config in cases(args.steps).items()}
    if args.save:
        flat = {
            f"{name}/{key}": value for name, arrays in now.items() for key, value in arrays.items()
        }
        np.savez_compressed(args.save, **flat)  # type: ignore[arg-type]
        print(f"wrote {args.save}")
        return 0
    with np.load(args.against, allow_pickle=False) as stored:
        before = {
            name: {k.split("/", 1)[1]: stored[k] for k in stored.files if k.startswith(f"{name}/")}
            for name in now
        }
    ok = all([compare(name, before[name], now[name], args.tol) for name in now])
    print("same results" if ok else "RESULTS DIFFER")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
