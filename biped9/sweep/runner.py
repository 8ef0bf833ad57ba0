"""Map a sweep's cases through the closed loop on any executor, storing rows as cases finish.

`run_sweep` submits the pending cases to a `concurrent.futures.Executor` (a process pool, or a
Dask ``distributed.Client``, whose ``get_executor()`` is one), a bounded number at a time so
the parent's memory stays flat however many cases there are, and writes each row to the sweep
directory the moment its case finishes (`biped9.sweep.store`). Rows depend only on the cases,
never on the executor or the order the cases finish in.
"""

from __future__ import annotations

import sys
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from concurrent.futures import (
    FIRST_COMPLETED,
    BrokenExecutor,
    CancelledError,
    Executor,
    Future,
    wait,
)
from pathlib import Path
from typing import Any

import pandas as pd
from tqdm import tqdm

from biped9.sweep.case import SweepCase
from biped9.sweep.errors import SweepError
from biped9.sweep.row import CaseOutcome, execute_case, failed_row
from biped9.sweep.spec import SweepSpec
from biped9.sweep.store import DAMAGED, TRAJECTORIES, SweepStore, open_store
from biped9.sweep.verify import DamagedRow, load_rows


def as_executor(executor: Any) -> Executor:
    """``executor`` as a `concurrent.futures.Executor` (a Dask Client gives its ``get_executor()``).

    Raises:
        SweepError: for anything else.
    """
    if isinstance(executor, Executor):
        return executor
    if callable(getattr(executor, "get_executor", None)):
        return executor.get_executor()
    raise SweepError(
        f"expected a concurrent.futures.Executor or a dask distributed Client, got {executor!r}"
    )


def executor_width(executor: Any) -> int:
    """How many cases ``executor`` runs at once, as far as it tells (a guess of 4 otherwise)."""
    client = getattr(executor, "_client", None)  # distributed's ClientExecutor
    nthreads = getattr(executor if client is None else client, "nthreads", None)
    if callable(nthreads):
        try:
            return max(1, sum(nthreads().values()))
        except Exception:  # a client that lost its scheduler: fall back to the guess
            return 4
    workers = getattr(executor, "_max_workers", None)
    return workers if isinstance(workers, int) and workers > 0 else 4


def _outcome(future: Future, case: SweepCase) -> CaseOutcome:
    """The case's outcome; a failure of the worker itself is the case's "error" row."""
    try:
        outcome = future.result()
    except BrokenExecutor as error:
        raise SweepError(
            f"the executor broke while running {case.case_id} ({type(error).__name__}: {error}); "
            "the finished cases are stored, run again to resume"
        ) from None
    except CancelledError:
        raise SweepError(f"case {case.case_id} was cancelled by the executor") from None
    except Exception as error:  # e.g. Dask's KilledWorker: the case killed its worker
        return CaseOutcome(failed_row(case, error, "worker failure"))
    if not isinstance(outcome, CaseOutcome):
        raise SweepError(f"case {case.case_id}: the worker returned {type(outcome).__name__}")
    return outcome


def _store(store: SweepStore, case: SweepCase, outcome: CaseOutcome) -> str:
    """Write the case's trajectory (if any) and then its row, the mark that the case is done."""
    row = dict(outcome.row)
    if outcome.trajectory is not None:
        store.write_trajectory(case.case_id, outcome.trajectory)
        row["trajectory"] = f"{TRAJECTORIES}/{case.case_id}.npz"
    store.write_row(row, case.steps, case.stability)
    return str(row["status"])


def _say(progress: bool, message: str) -> None:
    if progress:
        tqdm.write(message, file=sys.stderr)


def run_sweep(
    cases: SweepSpec | Iterable[SweepCase],
    executor: Any,
    out_dir: str | Path,
    progress: bool = True,
    *,
    definition: Mapping[str, Any] | None = None,
    save_trajectories: bool = False,
    max_in_flight: int | None = None,
) -> pd.DataFrame:
    """Run every case not yet stored in ``out_dir`` on ``executor``; return all the rows.

    Args:
        cases: the sweep's cases, or a `SweepSpec` (its cases; its definition goes into the
            manifest).
        executor: a `concurrent.futures.Executor` (``ProcessPoolExecutor``, a Dask Client's
            ``get_executor()``) or a Dask ``distributed.Client``. It is not shut down here.
        out_dir: the sweep directory (created, or resumed: stored cases are skipped).
        progress: show a progress bar (cases done, rate, time left) and status lines on stderr.
        definition: what the manifest records (default: the spec's `SweepSpec.to_dict`).
        save_trajectories: store each case's trajectory as ``trajectories/<case_id>.npz``.
        max_in_flight: most cases submitted and not yet stored (default: twice the executor's
            width); bounds the parent's memory.

    Returns:
        one row per case, in the order of ``cases``; ``attrs["stored_before"]`` and
        ``attrs["ran"]`` count the cases found stored and the cases run now.

    Raises:
        ForeignSweepError: if ``out_dir`` holds a different sweep.
        SweepBusyError: if another process is writing into ``out_dir``.
        SweepError: if the executor breaks (the cases stored so far stay stored).
        KeyboardInterrupt: on Ctrl-C, after cancelling the cases not started.
    """
    if isinstance(cases, SweepSpec):
        definition = definition if definition is not None else cases.to_dict()
        cases = cases.cases()
    cases = list(cases)
    if not cases:
        raise SweepError("a sweep needs at least one case")
    pool = as_executor(executor)
    with open_store(out_dir, cases, definition) as store:
        for damaged in store.state.damaged:
            _say(progress, damaged_message(damaged))
        return run_cases(
            store,
            cases,
            pool,
            progress,
            save_trajectories=save_trajectories,
            max_in_flight=max_in_flight,
        )


def damaged_message(damaged: DamagedRow) -> str:
    """What a sweep says about a damaged row file it found (and moved aside)."""
    return f"{damaged.path} is damaged ({damaged.why}); moved to {DAMAGED}/, its case runs again"


def run_cases(
    store: SweepStore,
    cases: Sequence[SweepCase],
    executor: Any,
    progress: bool = True,
    *,
    save_trajectories: bool = False,
    max_in_flight: int | None = None,
) -> pd.DataFrame:
    """`run_sweep` into a store already open (`open_store`): run what is not stored yet.

    Returns and raises as `run_sweep`.
    """
    pool = as_executor(executor)
    out_dir = store.out_dir
    pending = store.pending(cases)
    stored_before = len(cases) - len(pending)
    if not pending:
        _say(progress, f"{out_dir}: all {len(cases)} cases already stored; nothing to run")
    else:
        if stored_before:
            _say(
                progress,
                f"{out_dir}: resuming, {stored_before} of {len(cases)} cases already "
                f"stored, {len(pending)} to run",
            )
        window = max_in_flight if max_in_flight is not None else 2 * executor_width(pool)
        _map(
            pending,
            pool,
            store,
            len(cases),
            stored_before,
            progress,
            save_trajectories,
            max(1, window),
        )
    fingerprint = store.manifest["fingerprint"]
    rows = load_rows(out_dir, cases, fingerprint).set_index("case_id")
    frame = rows.loc[[case.case_id for case in cases]].reset_index()
    frame.attrs.update(stored_before=stored_before, ran=len(pending))
    return frame


def _map(
    pending: list[SweepCase],
    pool: Executor,
    store: SweepStore,
    total: int,
    stored_before: int,
    progress: bool,
    save_trajectories: bool,
    window: int,
) -> None:
    """Submit ``pending`` through a window of ``window`` futures, storing each as it finishes."""
    queue = iter(pending)
    in_flight: dict[Future, SweepCase] = {}
    statuses: Counter[str] = Counter()
    bar = tqdm(
        total=total,
        initial=stored_before,
        unit="case",
        desc="sweep",
        disable=not progress,
        file=sys.stderr,
        dynamic_ncols=True,
        smoothing=0.1,
    )

    def fill() -> None:
        for case in queue:
            in_flight[pool.submit(execute_case, case, save_trajectories)] = case
            if len(in_flight) >= window:
                return

    try:
        fill()
        while in_flight:
            finished, _ = wait(list(in_flight), return_when=FIRST_COMPLETED)
            for future in finished:
                case = in_flight.pop(future)
                statuses[_store(store, case, _outcome(future, case))] += 1
                bar.update(1)
            bar.set_postfix_str(" ".join(f"{k}={v}" for k, v in sorted(statuses.items())))
            fill()
    except BaseException:
        for future in in_flight:
            future.cancel()
        raise
    finally:
        bar.close()
