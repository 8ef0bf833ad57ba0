"""Benchmark: biped9's closed loop per simulated second beside the MuJoCo-driven loop, same run.

Times, interleaved ``--repeat`` times in one run (the best of each is printed, and the ratios):
- biped9's closed loop: the 5-step nominal walk under SMC (`biped9.sim.simulator.walk`, no
  recording; the references are built once before), wall and CPU time per simulated second,
  and how much of it the controller's tick takes (the rest: the plant and the loop around it);
- with ``--against DIR`` (repeatable): the same walk of the biped9 checkout in DIR (another
  version of the code, e.g. the code before a change), in a subprocess of this interpreter with
  DIR first on its path: the before/after ratio of a change;
- the MuJoCo-driven loop of ``scripts/bench_mujoco_loop.py`` (issue 11's reference point; skipped
  when MuJoCo is not installed);
- the Pinocchio calls of biped9's closed loop alone (recorded in a walk, replayed; those the
  compiled substep makes from C++ as its calls): the floor of any loop that makes the same
  calls;
- the SMC controller tick and the CRBA + C + G floor of its nominal model;
- the plant's substep (`biped9.hybrid.substep`, compiled where it is built) and its guards
  alone, beside one ABA called from Python;
- ``biped9 walk`` (5 steps, nominal) from the shell, as a user runs it: with the nominal
  references in the disk cache, and with an empty cache (they are built), each beside the
  ``wall`` the walk prints (its models, references and loop) and the interpreter's start with
  biped9's imports.

    python scripts/bench_walk.py
    python scripts/bench_walk.py --against /work/wt-base --against /work/main --repeat 3

Not a test: the machine is shared and noisy; read the ratios, measured in the same run.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
import timeit
from collections.abc import Callable, Sequence

import numpy as np
import pinocchio as pin

#: What a subprocess runs to time a checkout's closed loop: prints {"wall": .., "cpu": ..,
#: "controller": ..} in ms per simulated second, the last the wall time inside the controller's
#: tick (`ControlTick.torques`; in code before it, 6fcdff8's, the controller's own `torque`,
#: which then left the reference's evaluation to the loop). Timing it costs two clock reads a
#: tick.
_TIME_WALK = """
import json, time
from biped9.gait.pattern import GaitPattern
from biped9.gait.walking_reference import cached_walking_reference
from biped9.model.parameters import nominal_parameters
from biped9.sim.config import WalkConfig
from biped9.sim.simulator import walk
try:
    from biped9.sim.control_tick import ControlTick as Tick
    name = "torques"
except ImportError:
    from biped9.control.sliding_mode import SlidingModeController as Tick
    name = "torque"
inner, spent = getattr(Tick, name), [0.0]
def timed(self, *args, **kwargs):
    start = time.perf_counter()
    try:
        return inner(self, *args, **kwargs)
    finally:
        spent[0] += time.perf_counter() - start
setattr(Tick, name, timed)
cached_walking_reference(nominal_parameters(), GaitPattern())
wall, cpu = time.perf_counter(), time.process_time()
result = walk(WalkConfig(steps={steps}, record=False))
wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
sim, status = result.metrics.sim_time_s, result.metrics.status
print(json.dumps({{"wall": wall / sim * 1e3, "cpu": cpu / sim * 1e3,
                  "controller": spent[0] / sim * 1e3, "status": status}}))
"""


#: What a subprocess runs to find the floor the loop's Pinocchio calls set: every call a walk
#: makes to pinocchio's functions is recorded (function and arguments), and so is every call of
#: the compiled substep (`biped9.hybrid.substep`: a bundle of Pinocchio calls made from C++), then
#: all are replayed alone, best of 3; prints {"calls": Python's per tick, "compiled": the
#: substep's per tick, "native": whether it ran compiled, "ms": per simulated second}. The
#: arguments are those of the calls (arrays a caller reuses hold their last values: the same
#: work, other numbers).
_PINOCCHIO_FLOOR = """
import json, time
import pinocchio as pin
from biped9.gait.pattern import GaitPattern
from biped9.gait.walking_reference import cached_walking_reference
from biped9.model.parameters import nominal_parameters
from biped9.sim.config import WalkConfig
from biped9.sim.simulator import walk
cached_walking_reference(nominal_parameters(), GaitPattern())
calls = []
def recording(f):
    def call(*args, **kwargs):
        calls.append((f, args, kwargs))
        return f(*args, **kwargs)
    return call
originals = {{n: f for n, f in vars(pin).items()
             if n[:1].islower() and type(f).__module__ == "Boost.Python"}}
for name, f in originals.items():
    setattr(pin, name, recording(f))
from biped9.hybrid import substep
kernel = substep._compiled.module
kernel_calls = set()
class Recorded:
    def __getattr__(self, name):
        f = getattr(kernel, name)
        kernel_calls.add(f)
        return recording(f)
if kernel is not None:
    substep._compiled.module = Recorded()
result = walk(WalkConfig(steps={steps}, record=False))
for name, f in originals.items():
    setattr(pin, name, f)
native = substep._compiled.module is not None  # (not set aside by its twin check)
substep._compiled.module = kernel
compiled = sum(1 for f, _, _ in calls if f in kernel_calls)
best = float("inf")
for _ in range(3):
    start = time.perf_counter()
    for f, args, kwargs in calls:
        f(*args, **kwargs)
    best = min(best, time.perf_counter() - start)
sim = result.metrics.sim_time_s
ticks = sim / 0.002
print(json.dumps({{"calls": (len(calls) - compiled) / ticks, "compiled": compiled / ticks,
                  "native": native, "ms": best / sim * 1e3}}))
"""


def pinocchio_floor(steps: int) -> dict[str, float]:
    """The loop's Pinocchio calls alone: `_PINOCCHIO_FLOOR`'s dict."""
    script = _PINOCCHIO_FLOOR.format(steps=steps)
    out = subprocess.run([sys.executable, "-c", script], check=True, capture_output=True)
    return dict(json.loads(out.stdout.decode().strip().splitlines()[-1]))


def best(stmt: Callable[[], object], number: int = 2000, repeat: int = 5) -> float:
    """Best time per call [s]."""
    return min(timeit.repeat(stmt, number=number, repeat=repeat)) / number


def time_walk(checkout: str | None, steps: int) -> dict[str, float]:
    """`_TIME_WALK`'s timings [ms per simulated second] of a checkout's walk (None: this one's)."""
    env = dict(os.environ)
    if checkout is not None:
        env["PYTHONPATH"] = os.pathsep.join([checkout, env.get("PYTHONPATH", "")])
    out = subprocess.run(
        [sys.executable, "-c", _TIME_WALK.format(steps=steps)],
        env=env,
        cwd=checkout,
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    timing = json.loads(out.strip().splitlines()[-1])
    if timing["status"] != "ok":
        raise SystemExit(f"the walk of {checkout or 'this checkout'} ended {timing['status']}")
    return timing


def controller(timings: list[dict[str, float]]) -> str:
    """ "; its controller's tick N, the rest M" of a checkout's fastest walk [ms per sim. s]."""
    fastest = min(timings, key=lambda timing: timing["wall"])
    tick = fastest["controller"]
    return f";  its controller's tick {tick:.0f}, the rest {fastest['wall'] - tick:.0f}"


def mujoco_loop(steps: int) -> Callable[[], float] | None:
    """The MuJoCo-driven loop's timer (ms per simulated second), or None without MuJoCo."""
    try:
        from bench_mujoco_loop import mujoco_loop_ms_per_sim_s
    except ImportError:
        return None
    from biped9.gait.walking_reference import build_walking_reference
    from biped9.model.robot import Robot

    reference = build_walking_reference(Robot())
    return lambda: mujoco_loop_ms_per_sim_s(reference, steps)


def controller_tick() -> tuple[float, float]:
    """(SMC tick, CRBA + C + G of its model) [s], best of 5."""
    from biped9.control.reference import Reference
    from biped9.control.registry import make_controller
    from biped9.model.robot import Robot

    kick = Robot().model("left", "kick")
    model, data = kick.model, kick.data
    q, v = np.full(8, 0.1), np.full(8, 0.2)
    smc = make_controller("smc")
    ref = Reference(q, np.zeros(8), np.zeros(8))
    tick = best(lambda: smc.torque(0.0, kick, q, v, ref))
    dyn = best(
        lambda: (
            pin.crba(model, data, q),
            pin.computeCoriolisMatrix(model, data, q, v),
            pin.computeGeneralizedGravity(model, data, q),
        )
    )
    return tick, dyn


def plant_substep() -> tuple[float, float, float]:
    """(a substep, its guards alone, `pin.aba` from Python) [s], best of 5, on the nominal robot
    with its left sole flat (`biped9.hybrid.substep`: compiled where it is built)."""
    from biped9.hybrid.contacts import CONTACT_POINTS, ContactSet
    from biped9.hybrid.plant import Plant
    from biped9.hybrid.substep import guard_terms, substep
    from biped9.model.robot import Robot

    plant = Plant(Robot())
    q_air = np.concatenate((np.zeros(4), np.full(7, 0.1)))
    mode = plant.mode_for(ContactSet.flat("left"), ("left",), q_air, "left")
    state = plant.from_air(mode, q_air, np.zeros(11), "left")
    tau = np.full(8, 5.0)
    tau_tree = plant.tree_torque(mode, tau, "left")
    in_air = tuple(p for p in CONTACT_POINTS if p not in mode.contacts)
    args = (plant, state, tau, "left", tau_tree, in_air)
    tree = plant.tree(mode)
    a = pin.aba(tree.model, tree.data, state.q, state.v, tau_tree)
    return (
        best(lambda: substep(*args, 1e-3, a)),
        best(lambda: guard_terms(*args)),
        best(lambda: pin.aba(tree.model, tree.data, state.q, state.v, tau_tree)),
    )


def time_cli(cache_dir: str) -> tuple[float, float]:
    """(wall of ``biped9 walk`` from the shell, the ``wall`` it prints) [s], cached in cache_dir."""
    env = dict(os.environ, BIPED9_CACHE_DIR=cache_dir)
    cli = os.path.join(os.path.dirname(sys.executable), "biped9")
    start = time.perf_counter()
    out = subprocess.run([cli, "walk"], env=env, check=True, capture_output=True, text=True)
    wall = time.perf_counter() - start
    loop = re.search(r"wall: ([0-9.]+) s", out.stdout)
    if loop is None:
        raise SystemExit(f"biped9 walk printed no wall time:\n{out.stdout}")
    return wall, float(loop.group(1))


def time_cli_runs(repeat: int) -> tuple[tuple[float, float], tuple[float, float]]:
    """The best of ``repeat`` `time_cli` runs: with the references cached, with an empty cache."""
    warm_runs, cold_runs = [], []
    with tempfile.TemporaryDirectory() as warm:
        time_cli(warm)  # fills the cache
        for _ in range(repeat):
            warm_runs.append(time_cli(warm))
            with tempfile.TemporaryDirectory() as cold:
                cold_runs.append(time_cli(cold))
    return min(warm_runs), min(cold_runs)


def time_imports() -> float:
    """Wall of an interpreter that starts and imports biped9's walk command [s]."""
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import biped9.cli.walk_command"], check=True)
    return time.perf_counter() - start


def main(argv: Sequence[str] | None = None) -> int:
    """Print the loops' costs per simulated second, best of ``--repeat``, and their ratios."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--against", action="append", default=[], help="another biped9 checkout to time"
    )
    parser.add_argument("--repeat", type=int, default=3, help="interleaved runs (default 3)")
    parser.add_argument("--steps", type=int, default=5, help="steps walked (default 5)")
    args = parser.parse_args(argv)
    mujoco = mujoco_loop(args.steps)
    runs: dict[str | None, list[dict[str, float]]] = {c: [] for c in [None, *args.against]}
    mujoco_runs: list[float] = []
    for _ in range(args.repeat):
        for checkout, timings in runs.items():
            timings.append(time_walk(checkout, args.steps))
        if mujoco is not None:
            mujoco_runs.append(mujoco())
    ours = min(r["wall"] for r in runs[None])
    ours_cpu = min(r["cpu"] for r in runs[None])
    print(
        f"load average {os.getloadavg()[0]:.1f}; best of {args.repeat}, {args.steps} steps, "
        f"ms of wall (cpu) per simulated second"
    )
    print(f"biped9 closed loop:        {ours:7.0f} ({ours_cpu:.0f}){controller(runs[None])}")
    for checkout in args.against:
        other = min(r["wall"] for r in runs[checkout])
        other_cpu = min(r["cpu"] for r in runs[checkout])
        print(
            f"{checkout} closed loop: {other:7.0f} ({other_cpu:.0f});  this / that = "
            f"{ours / other:.2f} wall, {ours_cpu / other_cpu:.2f} cpu{controller(runs[checkout])}"
        )
    if mujoco_runs:
        theirs = min(mujoco_runs)
        print(
            f"MuJoCo-driven loop:        {theirs:7.1f};  biped9 / MuJoCo = {ours / theirs:.2f} "
            f"(target <= 1)"
        )
    else:
        print("MuJoCo-driven loop: skipped (MuJoCo is not installed: pip install biped9[mujoco])")
    floor = pinocchio_floor(args.steps)
    print(
        f"its Pinocchio calls alone:  {floor['ms']:7.1f};  {floor['calls']:.0f} calls per tick "
        f"from Python and {floor['compiled']:.1f} of the compiled substep (the floor of a loop "
        f"that makes the same calls)"
    )
    warm, cold = time_cli_runs(args.repeat)
    imports = min(time_imports() for _ in range(args.repeat))
    print(
        f"biped9 walk from the shell: {warm[0]:.2f} s with the references cached (target <= "
        f"1.5 s; the walk {warm[1]:.2f} s of it, interpreter + imports {imports:.2f} s), "
        f"{cold[0]:.2f} s with an empty cache (the walk {cold[1]:.2f} s)"
    )
    tick, dyn = controller_tick()
    print(
        f"SMC controller tick: {tick * 1e6:.1f} us (target <= 20 us), "
        f"CRBA + C + G of its model {dyn * 1e6:.1f} us"
    )
    step, guards, aba = plant_substep()
    print(
        f"plant substep (RK4 and its guards, sole flat): {step * 1e6:.1f} us, its guards alone "
        f"{guards * 1e6:.1f} us; pin.aba called from Python {aba * 1e6:.1f} us"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
