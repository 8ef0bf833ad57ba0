"""The real walk on real executors: the same cases give the same rows on a one-process pool
and on a Dask LocalCluster of two worker processes (only wall time and worker differ)."""

from __future__ import annotations

import os
import re
import socket
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from sweep_helpers import server

from biped9.sim.metrics import STATUSES
from biped9.sweep import (
    NONDETERMINISTIC_COLUMNS,
    SweepError,
    SweepSpec,
    dask_client,
    dask_local,
    local_pool,
    run_sweep,
)
from biped9.sweep.executors import (
    WORKER_MEMORY_B,
    available_memory,
    probe_scheduler,
    workers_that_fit,
)
from biped9.sweep.row import execute_case

#: One step, three controllers, the paper's box and the log-uniform draw at 200 %.
SPEC = SweepSpec(
    levels=(0.45, 2.0), controllers=("smc", "computed-torque", "pd"), samples=1, steps=1
)


def deterministic(rows: pd.DataFrame) -> pd.DataFrame:
    return rows.drop(columns=list(NONDETERMINISTIC_COLUMNS))


@pytest.mark.dask
@pytest.mark.slow
def test_rows_are_identical_across_executors_and_worker_counts(tmp_path: Path) -> None:
    """The same cases and the same rows from one local worker and from two Dask workers,
    including the walks that diverge within tens of ms (see the hash-seed test below)."""
    with local_pool(1) as pool:
        by_pool = run_sweep(SPEC, pool, tmp_path / "pool", progress=False)
    with dask_local(2) as client:
        by_dask = run_sweep(SPEC, client, tmp_path / "dask", progress=False)
    assert len(by_pool) == len(SPEC.cases()) == 6
    assert set(by_pool["status"]) <= set(STATUSES)
    assert by_pool["step0_mean_abs_error_rad"].notna().any()  # the walk ran and was measured
    assert set(by_pool.loc[by_pool["level"] == 2.0, "draw"]) == {"log-uniform"}
    assert (by_pool["status"] == "ok").any() and (by_pool["status"] != "ok").any()
    pd.testing.assert_frame_equal(deterministic(by_pool), deterministic(by_dask))
    # every case ran in a worker process ("host:pid"), none in this one; the pool has one
    here = str(os.getpid())
    for rows in (by_pool, by_dask):
        assert all(worker.rpartition(":")[2] not in ("", here) for worker in rows["worker"])
    assert by_pool["worker"].nunique() == 1
    assert set(by_dask["worker"]).isdisjoint(by_pool["worker"])


_ONE_CASE = """
from biped9.sweep import SweepSpec
from biped9.sweep.row import execute_case
spec = SweepSpec(levels=(2.0,), controllers=("computed-torque",), samples=1, steps=1)
row = execute_case(spec.cases()[0]).row
print(row["case_id"], row["status"], repr(row["sim_time_s"]), repr(row["max_abs_error_rad"]))
"""


@pytest.mark.slow
def test_a_diverging_walk_is_the_same_bit_for_bit_under_any_hash_seed() -> None:
    """`e2-computed-torque-0000` diverges within 30 ms: it amplifies any difference of rounding.

    Under ProxQP its contact filter's answers differed by up to 4.5e-13 N m with where the
    solver's arrays landed in memory, and the walk diverged at t = 0.035 s under
    PYTHONHASHSEED=0 and 0.026 s under 2; quadprog's are the same bits every time.
    """
    lines = {
        subprocess.run(
            [sys.executable, "-c", _ONE_CASE],
            env={**os.environ, "PYTHONHASHSEED": seed},
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        for seed in ("0", "2")
    }
    assert len(lines) == 1
    assert "e2-computed-torque-0000 diverged" in lines.pop()


@pytest.mark.slow
def test_local_workers_run_in_fresh_processes(tmp_path: Path) -> None:
    with local_pool(1) as pool:
        pid = pool.submit(os.getpid).result()
    assert pid != os.getpid()


@pytest.mark.dask
def test_bad_worker_counts() -> None:
    with pytest.raises(SweepError, match="workers must be an integer >= 1, got 0"), local_pool(0):
        pass
    with pytest.raises(SweepError, match="dask-local workers must be"), dask_local(-1):
        pass


@pytest.mark.dask
def test_an_unreachable_scheduler_fails_fast() -> None:
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    with (
        pytest.raises(
            SweepError, match=f"cannot reach the Dask scheduler at 'tcp://127.0.0.1:{port}'"
        ),
        dask_client(f"tcp://127.0.0.1:{port}", timeout_s=1.0),
    ):
        pass


# --- servers that are not a Dask scheduler (real local sockets) --------------------------------
@pytest.mark.dask
@pytest.mark.parametrize(
    ("kind", "message"),
    [
        ("silent", "within 1 s (no answer)"),
        ("http", "does not answer as a Dask scheduler (MemoryError)"),
    ],
)
def test_a_server_that_is_not_a_scheduler_fails_in_time(kind: str, message: str) -> None:
    with server(kind) as address:
        started = time.monotonic()
        with pytest.raises(SweepError, match=re.escape(message)), dask_client(address, 1.0):
            pass
        assert time.monotonic() - started < 1.0 + 3.0


@pytest.mark.dask
def test_a_worker_is_not_a_scheduler() -> None:
    with dask_local(1) as client:
        worker = next(iter(client.scheduler_info()["workers"]))
        with pytest.raises(SweepError, match=r"is not a Dask scheduler .*'Worker'"):
            probe_scheduler(worker, 2.0)
        probe_scheduler(client.scheduler.address, 2.0)  # the scheduler itself answers


def test_workers_are_capped_by_the_memory_at_hand() -> None:
    gigabytes = 1e9
    assert workers_that_fit(1000, available=int(24 * gigabytes)) == int(24e9 // WORKER_MEMORY_B)
    assert workers_that_fit(4, available=int(24 * gigabytes)) == 4
    assert workers_that_fit(4, available=0) == 1  # one always runs
    assert (available_memory() or 1) > 0


@pytest.mark.slow
def test_a_worker_fits_in_its_memory_budget() -> None:
    """A local worker's peak resident memory after a 5-step case is within WORKER_MEMORY_B."""
    case = SweepSpec(levels=(0.0,), controllers=("smc",), samples=1, steps=5).cases()[0]
    with local_pool(1) as pool:
        assert pool.submit(execute_case, case).result().row["status"] == "ok"
        peak = pool.submit(_peak_memory).result()
    assert 0.5 * WORKER_MEMORY_B < peak < 1.1 * WORKER_MEMORY_B


def _peak_memory() -> int:
    """This process's peak resident memory [B] (VmHWM)."""
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) * 1024
    raise AssertionError("no VmHWM")
