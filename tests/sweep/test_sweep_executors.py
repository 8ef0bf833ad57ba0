"""The real walk on real executors: the same cases give the same rows on a one-process pool
and on a Dask LocalCluster of two worker processes (only wall time and worker differ)."""

from __future__ import annotations

import os
import socket
from pathlib import Path

import pandas as pd
import pytest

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

#: One step, three controllers, the paper's box and the log-uniform draw at 200 %.
SPEC = SweepSpec(
    levels=(0.45, 2.0), controllers=("smc", "computed-torque", "pd"), samples=1, steps=1
)


def deterministic(rows: pd.DataFrame) -> pd.DataFrame:
    return rows.drop(columns=list(NONDETERMINISTIC_COLUMNS))


def test_rows_are_identical_across_executors_and_worker_counts(tmp_path: Path) -> None:
    with local_pool(1) as pool:
        by_pool = run_sweep(SPEC, pool, tmp_path / "pool", progress=False)
    with dask_local(2) as client:
        by_dask = run_sweep(SPEC, client, tmp_path / "dask", progress=False)
    assert len(by_pool) == len(SPEC.cases()) == 6
    assert set(by_pool["status"]) <= set(STATUSES)
    assert by_pool["step0_mean_abs_error_rad"].notna().any()  # the walk ran and was measured
    assert set(by_pool.loc[by_pool["level"] == 2.0, "draw"]) == {"log-uniform"}
    pd.testing.assert_frame_equal(deterministic(by_pool), deterministic(by_dask))
    # every case ran in a worker process ("host:pid"), none in this one; the pool has one
    here = str(os.getpid())
    for rows in (by_pool, by_dask):
        assert all(worker.rpartition(":")[2] not in ("", here) for worker in rows["worker"])
    assert by_pool["worker"].nunique() == 1
    assert set(by_dask["worker"]).isdisjoint(by_pool["worker"])


def test_local_workers_run_in_fresh_processes(tmp_path: Path) -> None:
    with local_pool(1) as pool:
        pid = pool.submit(os.getpid).result()
    assert pid != os.getpid()


def test_bad_worker_counts() -> None:
    with pytest.raises(SweepError, match="workers must be an integer >= 1, got 0"), local_pool(0):
        pass
    with pytest.raises(SweepError, match="dask-local workers must be"), dask_local(-1):
        pass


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
