"""``biped9 sweep --out DIR``: a parameter-uncertainty sweep, resumable, local or on Dask.

Runs ``--samples`` perturbed robots per ``--levels`` entry under each of ``--controllers``,
writes one Parquet row per case into ``DIR/rows`` as cases finish, then the summary (markdown,
CSV) and its figures. The same command on the same DIR resumes; on a finished sweep it does
nothing. See docs/sweeps.md.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pandas as pd

from biped9.cli import exit_codes
from biped9.cli.walk_options import (
    ERRORS_METAVAR,
    add_controller_options,
    add_floor_options,
    controller_settings,
    errors_text,
    parse_errors,
)
from biped9.model.uncertainty import PAPER_ERRORS
from biped9.outputs import check_output_dir
from biped9.sim.plants import require_plant
from biped9.sweep.errors import SweepError
from biped9.sweep.executors import (
    CONNECT_TIMEOUT_S,
    WORKER_MEMORY_B,
    available_memory,
    dask_client,
    dask_local,
    default_workers,
    local_pool,
    workers_that_fit,
)
from biped9.sweep.report import SUMMARY_MD, write_summary
from biped9.sweep.runner import damaged_message, run_cases
from biped9.sweep.spec import SWEEP_DRAWS, SweepSpec
from biped9.sweep.store import check_dir, open_store, stored_ids
from biped9.sweep.summary import summarize, summary_markdown
from biped9.sweep.verify import load_rows

_DEFAULT_SPEC = SweepSpec()


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``sweep`` subcommand."""
    parser = subparsers.add_parser(
        "sweep",
        help="run a parameter-uncertainty sweep (resumable; local processes or Dask)",
        description="Walk many perturbed robots under several controllers and write one "
        "Parquet row per case into DIR as cases finish, then a summary (success rate and "
        "tracking error per level x controller, markdown + CSV) and plots. Running the same "
        "command again on DIR resumes where it stopped.",
        epilog=exit_codes.epilog(
            "every case ran and is stored; its statuses (ok, fell, scuffed, ...) are the "
            "sweep's findings, in the summary",
            "it ran, but some cases raised (status error: a bug, with its reason in the rows)",
        ),
    )
    parser.add_argument("--out", required=True, type=Path, metavar="DIR", help="sweep directory")
    grid = parser.add_argument_group("the sweep")
    grid.add_argument(
        "--samples",
        default=str(_DEFAULT_SPEC.samples),
        metavar="N",
        help=f"robots drawn per level (default {_DEFAULT_SPEC.samples}; one where every seed "
        "gives the same robot: level 0, or the draws upper/lower, without a mismatch)",
    )
    grid.add_argument(
        "--levels",
        default=",".join(format(e, "g") for e in _DEFAULT_SPEC.levels),
        metavar="E,E,...",
        help="the factors --box is scaled by (default %(default)s; with the default box a "
        "level is the relative error of every group, 2 is 200 %%)",
    )
    grid.add_argument(
        "--box",
        default=errors_text(_DEFAULT_SPEC.box),
        metavar=ERRORS_METAVAR,
        help="relative mass, inertia, length and c.o.g. errors at level 1, or 'paper' "
        f"({errors_text(PAPER_ERRORS)}: level 1 is the paper's box); a group at 0 stays "
        "nominal (default %(default)s)",
    )
    grid.add_argument(
        "--independent-links",
        action="store_true",
        help="draw each of the nine links on its own, so the legs differ (default: the left "
        "and right links share one draw, robots built symmetric)",
    )
    grid.add_argument(
        "--mismatch",
        default="0",
        metavar="E",
        help="largest relative difference |left - right| / their mean between a left link and "
        "its right counterpart, drawn around the symmetric robot, the same at every level "
        "(default 0)",
    )
    grid.add_argument(
        "--controllers",
        default=",".join(_DEFAULT_SPEC.controllers),
        metavar="NAMES",
        help="controllers to compare (default %(default)s)",
    )
    grid.add_argument(
        "--steps", default=str(_DEFAULT_SPEC.steps), help="steps per walk (default %(default)s)"
    )
    grid.add_argument(
        "--draw",
        default=_DEFAULT_SPEC.draw,
        metavar="DRAW",
        help=f"how factors are drawn, one of {', '.join(SWEEP_DRAWS)} (default auto: uniform in "
        "[1-e, 1+e] while every error e of the level is below 1, log-uniform in [1/(1+e), 1+e] "
        "from there on)",
    )
    grid.add_argument("--seed", default="0", help="the sweep's seed (default 0)")
    margin = parser.add_argument_group("stability margin (opt-in: ~120 more steps per robot)")
    margin.add_argument(
        "--stability",
        action="store_true",
        help="also analyse the gait of every walk that is ok (biped9 stability): columns "
        "max_abs_multiplier, stable, fixed_point_residual, ..., a margin table and figure",
    )
    margin.add_argument(
        "--basin",
        default="0",
        metavar="N",
        help="with --stability, also estimate the basin along N directions of the joint rates "
        "(column basin_rad_s; several times the analysis' cost; default 0: not)",
    )
    add_controller_options(parser)
    add_floor_options(parser, stance=False)
    where = parser.add_argument_group("where it runs (one of)")
    where.add_argument(
        "--workers",
        default=None,
        metavar="W",
        help=f"local worker processes (default: all cores, here {default_workers()})",
    )
    where.add_argument(
        "--scheduler", default=None, metavar="ADDRESS", help="an existing Dask scheduler"
    )
    where.add_argument(
        "--dask-local",
        default=None,
        metavar="N",
        help="start a Dask LocalCluster of N workers on 127.0.0.1",
    )
    where.add_argument(
        "--connect-timeout",
        default=str(CONNECT_TIMEOUT_S),
        metavar="S",
        help="seconds to wait for --scheduler (default %(default)s)",
    )
    out = parser.add_argument_group("output")
    out.add_argument(
        "--save-trajectories",
        action="store_true",
        help="also store each case's trajectory as DIR/trajectories/<case_id>.npz",
    )
    out.add_argument(
        "--no-plots", action="store_true", help="write the summary tables but no figures"
    )
    out.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.set_defaults(run=run)
    return parser


def _integer(option: str, text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise SweepError(f"{option}: expected an integer, got {text!r}") from None


def _number(option: str, text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise SweepError(f"{option}: expected a number, got {text!r}") from None


def _names(text: str) -> tuple[str, ...]:
    return tuple(name.strip() for name in text.split(",") if name.strip())


def spec_from_args(args: argparse.Namespace) -> SweepSpec:
    """The `SweepSpec` of the parsed options.

    Raises:
        SweepError, UnknownNameError, ParameterError: naming the bad option or value.
    """
    levels = tuple(_number("--levels", text) for text in _names(args.levels))
    return SweepSpec(
        levels=levels,
        controllers=_names(args.controllers),
        samples=_integer("--samples", args.samples),
        seed=_integer("--seed", args.seed),
        steps=_integer("--steps", args.steps),
        settings=controller_settings(args),
        draw=args.draw,
        box=parse_errors("--box", args.box),
        symmetric=not args.independent_links,
        mismatch=_number("--mismatch", args.mismatch),
        dt_control=args.dt_control,
        stability=args.stability,
        basin_directions=_integer("--basin", args.basin),
        plant=args.plant,
    )


def executor_choice(args: argparse.Namespace) -> tuple[str, Any]:
    """Which executor the options ask for, checked but not started.

    Returns:
        ("local", workers), ("scheduler", (address, timeout_s)) or ("dask-local", workers).

    Raises:
        SweepError: for more than one of --workers, --scheduler, --dask-local, or a bad number.
    """
    chosen = [
        name
        for name, value in (
            ("--workers", args.workers),
            ("--scheduler", args.scheduler),
            ("--dask-local", args.dask_local),
        )
        if value is not None
    ]
    if len(chosen) > 1:
        raise SweepError(f"give one of --workers, --scheduler, --dask-local, not {chosen}")
    if args.scheduler is not None:
        timeout = _number("--connect-timeout", args.connect_timeout)
        if not timeout > 0:
            raise SweepError(f"--connect-timeout must be > 0 s, got {args.connect_timeout!r}")
        return "scheduler", (args.scheduler, timeout)
    if args.dask_local is not None:
        kind, option, workers = "dask-local", "--dask-local", args.dask_local
    else:
        kind, option, workers = "local", "--workers", args.workers
    workers = default_workers() if workers is None else _integer(option, workers)
    if workers < 1:
        raise SweepError(f"{option} must be at least 1 worker, got {workers}")
    available = available_memory()
    fit = workers_that_fit(workers, available)
    if fit < workers and available is not None:
        print(
            f"biped9: warning: {option} {workers} would need ~{workers * WORKER_MEMORY_B / 1e9:.0f}"
            f" GB ({WORKER_MEMORY_B / 1e6:.0f} MB a worker), {available / 1e9:.1f} GB is "
            f"available: starting {fit}",
            file=sys.stderr,
        )
    return kind, fit


@contextlib.contextmanager
def start_executor(kind: str, value: Any) -> Iterator[tuple[Any, str]]:
    """Start the executor of `executor_choice`; yield it and a description for the user.

    Raises:
        SweepError: for an unreachable scheduler.
    """
    if kind == "scheduler":
        address, timeout = value
        with dask_client(address, timeout) as client:
            yield client, f"the Dask cluster at {address}"
    elif kind == "dask-local":
        with dask_local(value) as client:
            yield client, f"a Dask LocalCluster of {value} workers on 127.0.0.1"
    else:
        with local_pool(value) as pool:
            yield pool, f"{value} local worker process{'es' if value > 1 else ''}"


def _exit_code(rows: pd.DataFrame) -> int:
    """0 when every case ran to an answer, 1 when some raised (status "error")."""
    return exit_codes.NOT_OK if (rows["status"] == "error").any() else exit_codes.OK


def run(args: argparse.Namespace) -> int:
    """Run (or resume) the sweep, write the summary, print the summary table."""
    spec = spec_from_args(args)
    kind, value = executor_choice(args)
    require_plant(spec.plant)  # refused here, not once per case in the workers
    cases = spec.cases()
    definition = spec.to_dict()
    progress = not args.no_progress
    # refuse a foreign DIR, find damaged rows and a finished sweep, before starting anything
    check_output_dir(args.out)
    state = check_dir(args.out, cases, definition)
    for damaged in state.damaged:
        print(f"biped9: warning: {damaged_message(damaged)}", file=sys.stderr)
    if not state.pending:
        print(f"{args.out}: all {len(cases)} cases already stored; nothing to run", file=sys.stderr)
        rows = load_rows(args.out, cases)
        if not (args.out / SUMMARY_MD).exists():
            write_summary(args.out, rows, cases, None, plots=not args.no_plots)
        print(summary_markdown(summarize(rows)), end="")
        return _exit_code(rows)
    if kind != "scheduler":  # no more workers than cases to run
        value = min(value, len(state.pending))
    with (
        start_executor(kind, value) as (executor, where),
        open_store(args.out, cases, definition) as store,
    ):
        pending = store.pending(cases)
        if progress:
            print(
                f"{args.out}: {len(pending)} of {len(cases)} cases to run on {where}",
                file=sys.stderr,
            )
        try:
            rows = run_cases(
                store, cases, executor, progress, save_trajectories=args.save_trajectories
            )
        except KeyboardInterrupt:
            stored = len(stored_ids(args.out))
            print(
                f"{args.out}: {stored} of {len(cases)} cases stored; run the same command "
                "again to resume",
                file=sys.stderr,
            )
            raise
        written = write_summary(args.out, rows, cases, executor, plots=not args.no_plots)
    print(summary_markdown(summarize(rows)), end="")
    for path in written.values():
        print(f"wrote {path}", file=sys.stderr)
    return _exit_code(rows)
