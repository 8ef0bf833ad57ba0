"""Benchmark: sweep throughput, cases per minute, at 1 and 2 local workers, and the speed-up.

Each case is a full closed-loop walk of ``--steps`` steps (default 5) through the real sweep
machinery (`run_sweep` on `local_pool`, rows written to Parquet). By default the cases are the
nominal robot under the sliding-mode controller, which walks all the steps, so every case costs
a whole walk; ``--controller`` and ``--level`` change that (perturbed robots that fall early are
cheap and say little about the cost of a sweep of walking robots).

For each worker count it reports: the end-to-end rate (pool start, each worker's one-off
warm-up of the nominal references, all cases), the steady rate (after every worker has finished
its first case, from the rows' completion times), the cost of a case in a warm worker (median
wall time) and per simulated second, the projected time of a 1,000-case sweep, and the largest
peak memory (VmHWM) of a worker. Target (issue 11): 1,000 five-step cases in <= 3 min on 2
cores, >= 1.8x from 1 to 2 workers, near-linear on a Dask LocalCluster of 2 -> 4 -> 8 workers
where the cores exist (``--executor dask-local --workers 2,4,8``; more workers than cores
measure the machine, not the sweep).

Usage: ``python scripts/bench_sweep.py [--cases 24] [--steps 5] [--workers 1,2]
[--executor local|dask-local]``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

from biped9.sweep import (
    EVERY_GROUP,
    SweepCase,
    load_rows,
    local_pool,
    resolve_draw,
    run_sweep,
    sample_seed,
)
from biped9.sweep.executors import dask_local, default_workers

TARGET_CASES, TARGET_S, TARGET_SPEEDUP = 1000, 180.0, 1.8


def bench_cases(n: int, steps: int, controller: str, level: float) -> list[SweepCase]:
    """``n`` distinct cases (their own ids and seeds) of the same kind."""
    return [
        SweepCase(
            case_id=f"bench-{i:04d}",
            level=level,
            controller=controller,
            sample=i,
            seed=sample_seed(0, i),
            steps=steps,
            draw=resolve_draw("auto", EVERY_GROUP.scaled(level)),
        )
        for i in range(n)
    ]


def peak_memory_mb(worker: str) -> float:
    """Peak resident memory (VmHWM) of a live worker "host:pid" of this machine [MB]."""
    pid = worker.rsplit(":", 1)[1]
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024
    raise RuntimeError(f"no VmHWM for worker {worker}")


def measure(cases: list[SweepCase], workers: int, executor: str) -> dict[str, float]:
    """Run ``cases`` on a fresh pool of ``workers``; the rates and costs of that run."""
    pool_of = local_pool if executor == "local" else dask_local
    with tempfile.TemporaryDirectory() as folder:
        started = time.perf_counter()
        with pool_of(workers) as pool:
            run_sweep(cases, pool, folder, progress=False)
            elapsed = time.perf_counter() - started
            rows = load_rows(folder)
            memory = max(peak_memory_mb(w) for w in rows["worker"].unique())
        done = sorted(p.stat().st_mtime for p in (Path(folder) / "rows").glob("*.parquet"))
    first = rows.sort_values("wall_time_s", ascending=False).drop_duplicates("worker")
    warm = rows.drop(first.index)
    cost = statistics.median(warm["wall_time_s"]) if len(warm) else float("nan")
    k = min(workers, len(done) - 1)
    steady = (len(done) - 1 - k) / (done[-1] - done[k]) * 60 if done[-1] > done[k] else 0.0
    warm_up = float(first["wall_time_s"].mean() - cost)
    return {
        "workers": workers,
        "elapsed_s": elapsed,
        "end_to_end_per_min": len(cases) / elapsed * 60,
        "steady_per_min": steady,
        "cost_s": cost,
        "sim_s": float(rows["sim_time_s"].median()),
        "warm_up_s": warm_up,
        "statuses": ", ".join(f"{k} {v}" for k, v in rows["status"].value_counts().items()),
        "memory_mb": memory,
    }


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", type=int, default=24)
    parser.add_argument("--steps", type=int, default=5)
    parser.add_argument("--workers", default="1,2", help="worker counts, e.g. 1,2")
    parser.add_argument("--controller", default="smc")
    parser.add_argument("--level", type=float, default=0.0)
    parser.add_argument(
        "--executor",
        choices=("local", "dask-local"),
        default="local",
        help="a process pool, or a Dask LocalCluster (needs biped9[distributed])",
    )
    args = parser.parse_args(argv)
    cases = bench_cases(args.cases, args.steps, args.controller, args.level)
    print(
        f"{args.cases} cases: {args.controller}, level {args.level:g}, {args.steps} steps "
        f"(each worker count on a fresh {args.executor} pool); {default_workers()} cores, "
        f"load average {os.getloadavg()[0]:.2f} (other work on the machine skews the speed-up)"
    )
    print(
        f"{'workers':>7} {'elapsed':>9} {'end-to-end':>12} {'steady':>12} {'per case':>9} "
        f"{'sim':>7} {'wall/sim':>9} {'warm-up':>8} {'1000 cases':>11} {'memory':>9}  statuses"
    )
    results = []
    for workers in (int(w) for w in args.workers.split(",")):
        r = measure(cases, workers, args.executor)
        results.append(r)
        projected = r["warm_up_s"] + TARGET_CASES / r["steady_per_min"] * 60
        print(
            f"{workers:>7} {r['elapsed_s']:>8.1f}s {r['end_to_end_per_min']:>7.1f}/min "
            f"{r['steady_per_min']:>7.1f}/min {r['cost_s']:>8.3f}s {r['sim_s']:>6.2f}s "
            f"{r['cost_s'] / r['sim_s']:>9.3f} {r['warm_up_s']:>7.1f}s {projected / 60:>7.1f} min"
            f" {r['memory_mb']:>6.0f} MB  {r['statuses']}"
        )
    if len(results) >= 2:
        one, two = results[0], results[-1]
        speedup = two["steady_per_min"] / one["steady_per_min"]
        speedup_e2e = two["end_to_end_per_min"] / one["end_to_end_per_min"]
        print(
            f"speed-up {one['workers']} -> {two['workers']} workers: steady {speedup:.2f}x, "
            f"end-to-end {speedup_e2e:.2f}x (target >= {TARGET_SPEEDUP}x)"
        )
    print(f"load average at the end: {os.getloadavg()[0]:.2f}")
    best = max(results, key=lambda r: r["steady_per_min"])
    print(
        f"target: {TARGET_CASES} cases in <= {TARGET_S / 60:.0f} min = "
        f"{TARGET_CASES / TARGET_S * 60:.0f} cases/min; best steady rate here "
        f"{best['steady_per_min']:.0f}/min at {best['workers']} workers; a warm case costs "
        f"{best['cost_s']:.2f} s for {best['sim_s']:.1f} s simulated"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
