"""run_sweep's machinery, on threads with the stand-in walk (the physics is not the subject)."""

from __future__ import annotations

from concurrent.futures import BrokenExecutor, Executor, Future, ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from sweep_helpers import row_files

from biped9.sim.trajectory import load_trajectory
from biped9.sweep import SweepError, SweepSpec, load_rows, run_sweep
from biped9.sweep.runner import executor_width


def test_one_row_per_case_in_the_order_of_the_cases(
    tmp_path: Path, small_spec: SweepSpec, fake_walk, threads
) -> None:
    rows = run_sweep(small_spec, threads, tmp_path, progress=False)
    assert list(rows["case_id"]) == [c.case_id for c in small_spec.cases()]
    assert rows.attrs == {"stored_before": 0, "ran": 8}
    assert set(rows["status"]) == {"ok"}
    assert len(row_files(tmp_path)) == 8
    on_disk = load_rows(tmp_path).set_index("case_id").loc[rows["case_id"]].reset_index()
    pd.testing.assert_frame_equal(on_disk, rows)


def test_an_interrupted_sweep_resumes_without_losing_or_repeating_a_case(
    tmp_path: Path, small_spec: SweepSpec, fake_walk, threads
) -> None:
    def ctrl_c_on_the_fourth(config) -> BaseException | None:
        return KeyboardInterrupt() if fake_walk.calls == 4 else None

    fake_walk.fail = ctrl_c_on_the_fourth
    with pytest.raises(KeyboardInterrupt):
        run_sweep(small_spec, threads, tmp_path, progress=False, max_in_flight=1)
    before = row_files(tmp_path)
    assert len(before) == 3
    fake_walk.fail = lambda config: None
    rows = run_sweep(small_spec, threads, tmp_path, progress=False)
    assert rows.attrs == {"stored_before": 3, "ran": 5}
    assert fake_walk.calls == 4 + 5
    after = row_files(tmp_path)
    assert len(after) == 8 and rows["case_id"].is_unique
    assert all(after[name] == mtime for name, mtime in before.items())  # not run again


def test_a_finished_sweep_run_again_does_nothing_and_says_so(
    tmp_path: Path, small_spec: SweepSpec, fake_walk, threads, capsys
) -> None:
    first = run_sweep(small_spec, threads, tmp_path, progress=False)
    files = row_files(tmp_path)
    calls = fake_walk.calls
    again = run_sweep(small_spec, threads, tmp_path, progress=True)
    assert fake_walk.calls == calls and row_files(tmp_path) == files
    assert again.attrs == {"stored_before": 8, "ran": 0}
    assert "all 8 cases already stored; nothing to run" in capsys.readouterr().err
    pd.testing.assert_frame_equal(first, again)


def test_a_crashing_case_is_stored_as_error_and_the_sweep_goes_on(
    tmp_path: Path, small_spec: SweepSpec, fake_walk, threads
) -> None:
    fake_walk.fail = lambda config: (
        ZeroDivisionError("bad luck") if config.controller == "pd" else None
    )
    rows = run_sweep(small_spec, threads, tmp_path, progress=False).set_index("case_id")
    pd_rows = rows[rows["controller"] == "pd"]
    assert set(pd_rows["status"]) == {"error"} and len(pd_rows) == 4
    assert pd_rows["reason"].str.startswith("ZeroDivisionError: bad luck").all()
    assert pd_rows["step0_mean_abs_error_rad"].isna().all()
    assert set(rows[rows["controller"] == "smc"]["status"]) == {"ok"}


class _FailingExecutor(Executor):
    """Runs nothing: every future fails with ``error`` (a worker lost, a broken pool)."""

    def __init__(self, error: BaseException) -> None:
        self.error = error

    def submit(self, fn, /, *args, **kwargs) -> Future:
        future: Future = Future()
        future.set_exception(self.error)
        return future


def test_a_worker_failure_is_that_cases_error_row(tmp_path: Path, small_spec: SweepSpec) -> None:
    rows = run_sweep(small_spec, _FailingExecutor(MemoryError("worker killed")), tmp_path, False)
    assert set(rows["reason"]) == {"worker failure: MemoryError: worker killed"}


def test_a_broken_executor_stops_the_sweep(tmp_path: Path, small_spec: SweepSpec) -> None:
    with pytest.raises(
        SweepError, match=r"the executor broke while running e.*run again to resume"
    ):
        run_sweep(small_spec, _FailingExecutor(BrokenExecutor("gone")), tmp_path, False)


def test_the_number_of_cases_in_flight_is_bounded(
    tmp_path: Path, small_spec: SweepSpec, fake_walk
) -> None:
    with ThreadPoolExecutor(max_workers=8) as pool:
        assert executor_width(pool) == 8
        run_sweep(small_spec, pool, tmp_path, progress=False, max_in_flight=2)
    assert fake_walk.most_running <= 2


def test_trajectories_are_saved_on_request(
    tmp_path: Path, small_spec: SweepSpec, fake_walk, threads
) -> None:
    rows = run_sweep(small_spec, threads, tmp_path, progress=False, save_trajectories=True)
    first = rows.iloc[0]
    assert first["trajectory"] == f"trajectories/{first['case_id']}.npz"
    trajectory = load_trajectory(tmp_path / first["trajectory"])
    np.testing.assert_allclose(trajectory.joints, 0.01)
    assert len(list((tmp_path / "trajectories").iterdir())) == 8


def test_no_trajectories_by_default(tmp_path: Path, small_spec: SweepSpec, fake_walk, threads):
    rows = run_sweep(small_spec, threads, tmp_path, progress=False)
    assert set(rows["trajectory"]) == {""} and not (tmp_path / "trajectories").exists()


def test_bad_inputs(tmp_path: Path, threads) -> None:
    with pytest.raises(SweepError, match="at least one case"):
        run_sweep([], threads, tmp_path)
    with pytest.raises(SweepError, match=r"expected a concurrent\.futures\.Executor"):
        run_sweep(SweepSpec(samples=1), object(), tmp_path)
