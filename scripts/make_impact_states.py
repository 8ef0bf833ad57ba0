"""Store the pre-impact states the impact tests run on (tests/data/impact_states.npz).

The states are the nominal references' first three touchdowns (Table I robot, default pattern,
left support first, "flat" impacts): the old support and the air model's (q, v) just before the
swing sole lands flat while the old support's toe rests on the ground. Beside them it stores the
kinetic energy each impact mode ("flat", "paper") takes there, so that the tests pin the map
itself, not the gait that leads to it: a change of the synthesis no longer moves the states,
and a change of the map shows as a change of the stored energy.

Run it again (and commit the file) only when the map is meant to change:
``python scripts/make_impact_states.py [--out tests/data/impact_states.npz]``.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from biped9.gait.pattern import GaitPattern
from biped9.gait.walking_reference import cached_walking_reference
from biped9.hybrid.contacts import ContactSet
from biped9.hybrid.impact import touchdown_impact
from biped9.model import Robot, air_state, nominal_parameters, other_side

OUT = Path(__file__).resolve().parents[1] / "tests" / "data" / "impact_states.npz"
#: The impact modes whose energy loss is stored.
MODES = ("flat", "paper")


def pre_impact_states(steps: int = 3) -> tuple[list[str], np.ndarray, np.ndarray]:
    """The old supports and the (steps, 11) q_air, v_air at the references' touchdowns."""
    walking = cached_walking_reference(nominal_parameters(), GaitPattern(), "left", "flat")
    supports, qs, vs = [], [], []
    for index in range(steps):
        step = walking.step(index)
        j, jd, _ = step.evaluate(step.t_start + step.duration)
        q, v = air_state(np.zeros(3), j, np.zeros(3), jd)
        supports.append(step.support)
        qs.append(q)
        vs.append(v)
    return supports, np.array(qs), np.array(vs)


def energy_loss(robot: Robot, support: str, q: np.ndarray, v: np.ndarray, mode: str) -> float:
    """What the swing sole's flat landing takes [J], the old support's toe on the ground."""
    air, swing = robot.model(support, "air"), other_side(support)
    toe = ContactSet.of(f"{support}_M", f"{support}_B")
    return touchdown_impact(air, q, v, toe, ContactSet.flat(swing), (swing,), mode).energy_loss


def main(argv: Sequence[str] | None = None) -> int:
    """Write the states and their energy losses, and print the losses."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=OUT, help="the .npz to write")
    args = parser.parse_args(argv)
    supports, q, v = pre_impact_states()
    robot = Robot()
    states = list(zip(supports, q, v, strict=True))
    losses = {
        f"energy_loss_{mode}_j": np.array([energy_loss(robot, *state, mode) for state in states])
        for mode in MODES
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    np.savez(args.out, support=np.array(supports), q_air=q, v_air=v, **losses)
    for name, values in losses.items():
        print(f"{name}: {', '.join(f'{x:.12f}' for x in values)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
