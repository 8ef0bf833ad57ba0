"""Parameter-uncertainty sweeps: many perturbed robots, several controllers, one table.

A sweep is a table of cases (`SweepSpec.cases`: levels x samples x controllers) mapped through
the closed loop on any `concurrent.futures.Executor` (`run_sweep`), with each case's row
written to a Parquet dataset as it finishes, so an interrupted sweep resumes where it stopped.

Example:
    >>> from concurrent.futures import ProcessPoolExecutor
    >>> from biped9.sweep import SweepSpec, run_sweep, summarize
    >>> spec = SweepSpec(levels=(0.45, 2.0), controllers=("smc", "pd"), samples=4, steps=1)
    >>> with ProcessPoolExecutor(2) as pool:  # doctest: +SKIP
    ...     rows = run_sweep(spec, pool, "sweep-out")
    >>> summarize(rows)  # doctest: +SKIP
"""

from biped9.sweep.case import EVERY_GROUP, CaseOptions, SweepCase
from biped9.sweep.errors import ForeignSweepError, SweepBusyError, SweepError
from biped9.sweep.executors import dask_client, dask_local, local_pool
from biped9.sweep.manifest import read_manifest
from biped9.sweep.report import write_summary
from biped9.sweep.row import NONDETERMINISTIC_COLUMNS, row_schema, run_case
from biped9.sweep.runner import run_sweep
from biped9.sweep.spec import SWEEP_DRAWS, SweepSpec, resolve_draw, sample_seed
from biped9.sweep.store import stored_ids
from biped9.sweep.summary import summarize, summary_markdown, worst_case
from biped9.sweep.verify import load_rows

__all__ = [
    "EVERY_GROUP",
    "NONDETERMINISTIC_COLUMNS",
    "SWEEP_DRAWS",
    "CaseOptions",
    "ForeignSweepError",
    "SweepBusyError",
    "SweepCase",
    "SweepError",
    "SweepSpec",
    "dask_client",
    "dask_local",
    "load_rows",
    "local_pool",
    "read_manifest",
    "resolve_draw",
    "row_schema",
    "run_case",
    "run_sweep",
    "sample_seed",
    "stored_ids",
    "summarize",
    "summary_markdown",
    "worst_case",
    "write_summary",
]
