"""Run one case and flatten what it reports into one row (a dict of scalars) of the sweep table.

A row holds the case (id, level, controller, sample, seed, steps, settings), how its robot was
drawn (the errors ``mass_error`` ... ``com_error`` of the box at this level, ``draw``,
``symmetric``, ``mismatch``, and the drawn ``factors`` as JSON), every true parameter
(``left_shin.mass``, ...), the run's status and reason, run-wide figures, the
figures of every step as ``step<i>_<figure>`` (``step0_mean_abs_error_rad``; empty for steps not
reached), with ``stability`` the gait's analysis (`biped9.sweep.stability_columns`), the wall
time and the worker. Every row of a case with ``steps`` steps (and the same ``stability``) has
the same columns with the same types (`row_schema`), whatever the run did, so the rows of a sweep
stack into one table.

A case that raises (a bug, a NaN turned exception) gives a row with status "error" and the
exception in ``reason``; the sweep goes on.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import socket
import time
import traceback
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa

from biped9.model.parameters import LINK_FIELDS, LINK_NAMES, RobotParameters
from biped9.sim.metrics import RunMetrics, StepMetrics
from biped9.sim.plants import walk_on
from biped9.sim.trajectory import Trajectory
from biped9.sweep.case import LEGACY_DEFAULTS, SweepCase
from biped9.sweep.stability_columns import STABILITY_TYPES, stability_columns

#: Columns whose values differ between runs of the same case (left out of comparisons).
NONDETERMINISTIC_COLUMNS = ("wall_time_s", "worker")

#: Run-wide figures that are aggregates over the steps (duration-weighted means, maxima).
_STEP_AGGREGATES = (
    "mean_abs_error_rad",
    "max_abs_error_rad",
    "peak_torque_nm",
    "rms_torque_nm",
    "chattering_nm_per_s",
)
#: RunMetrics fields that are not run-wide scalars of the row.
_RUN_SKIP = ("steps", "wall_time_s", "extra")

_PA_TYPES: dict[Any, pa.DataType] = {
    float: pa.float64(),
    int: pa.int64(),
    bool: pa.bool_(),
    str: pa.string(),
}


def _scalar_fields(cls: type, skip: tuple[str, ...]) -> dict[str, pa.DataType]:
    """The fields of a metrics dataclass with their Arrow types (others are stored as JSON)."""
    hints = typing.get_type_hints(cls)
    return {
        f.name: _PA_TYPES.get(hints[f.name], pa.string())
        for f in dataclasses.fields(cls)
        if f.name not in skip
    }


#: The columns that describe the case itself (`case_columns`), with their Arrow types.
_CASE_TYPES: dict[str, pa.DataType] = {
    "case_id": pa.string(),
    "level": pa.float64(),
    "controller": pa.string(),
    "sample": pa.int64(),
    "seed": pa.int64(),
    "mass_error": pa.float64(),
    "inertia_error": pa.float64(),
    "length_error": pa.float64(),
    "com_error": pa.float64(),
    "draw": pa.string(),
    "symmetric": pa.bool_(),
    "mismatch": pa.float64(),
    "factors": pa.string(),
    "steps": pa.int64(),
    "dt_control": pa.float64(),
    "lambda_": pa.float64(),
    "phi": pa.float64(),
    "eta": pa.float64(),
    "assumed_mass_error": pa.float64(),
    "assumed_inertia_error": pa.float64(),
    "assumed_length_error": pa.float64(),
    "assumed_com_error": pa.float64(),
    "settings": pa.string(),
    "plant": pa.string(),
}
#: Their names.
CASE_COLUMNS = tuple(_CASE_TYPES)
#: Case columns that rows stored by older versions lack, and the value they stood for.
LEGACY_CASE_VALUES = {k: v for k, v in LEGACY_DEFAULTS.items() if k in _CASE_TYPES}
#: What the MuJoCo floor measures over the walk (`biped9.mujoco.floor_log`; nan on the ideal
#: plant, whose support is held by its model): the support toe's largest pitch off the ground,
#: its largest slide, and the ticks its held toe needed the floor to pull.
_FLOOR_TYPES: dict[str, pa.DataType] = {
    "max_foot_rotation_rad": pa.float64(),
    "max_slip_m": pa.float64(),
    "toe_pull_ticks": pa.float64(),
}


def parameter_columns() -> list[str]:
    """The true-parameter columns: ``<link>.<field>`` for the nine links, and the heel's d'."""
    return [f"{link}.{f}" for link in LINK_NAMES for f in LINK_FIELDS] + [
        "heel.com_from_heel_point"
    ]


def row_schema(steps: int, stability: bool = False) -> pa.Schema:
    """The Arrow schema of the rows of cases with ``steps`` steps (one row per case).

    With ``stability``, the columns of `STABILITY_TYPES` come after the steps'.
    """
    columns: list[tuple[str, pa.DataType]] = list(_CASE_TYPES.items())
    run = _scalar_fields(RunMetrics, _RUN_SKIP)
    columns += [("status", run.pop("status")), ("reason", run.pop("reason"))]
    columns += list(run.items())
    columns += [(name, pa.float64()) for name in _STEP_AGGREGATES]
    columns += list(_FLOOR_TYPES.items())
    columns += [("extra", pa.string())]
    per_step = _scalar_fields(StepMetrics, ("index",))
    for i in range(steps):
        columns += [(f"step{i}_{name}", kind) for name, kind in per_step.items()]
    if stability:
        columns += list(STABILITY_TYPES.items())
    columns += [(name, pa.float64()) for name in parameter_columns()]
    columns += [("wall_time_s", pa.float64()), ("worker", pa.string()), ("trajectory", pa.string())]
    return pa.schema(columns)


def _gain(value: object) -> float:
    """A scalar gain, or nan for another kind (it is in the ``settings`` column)."""
    return float(value) if isinstance(value, float | int) else math.nan


def case_columns(case: SweepCase) -> dict[str, Any]:
    """The columns that describe the case itself, and how its robot is drawn."""
    s = case.settings
    uncertainty = case.uncertainty
    errors = uncertainty.errors
    return {
        "case_id": case.case_id,
        "level": case.level,
        "controller": case.controller,
        "sample": case.sample,
        "seed": case.seed,
        "mass_error": errors.mass,
        "inertia_error": errors.inertia,
        "length_error": errors.length,
        "com_error": errors.com,
        "draw": uncertainty.draw,
        "symmetric": uncertainty.symmetric,
        "mismatch": uncertainty.mismatch,
        "factors": json.dumps(case.factors()),
        "steps": case.steps,
        "dt_control": case.dt_control,
        "lambda_": _gain(s.lambda_),
        "phi": _gain(s.phi),
        "eta": _gain(s.eta),
        "assumed_mass_error": s.bounds.mass,
        "assumed_inertia_error": s.bounds.inertia,
        "assumed_length_error": s.bounds.length,
        "assumed_com_error": s.bounds.com,
        "settings": json.dumps(dataclasses.asdict(s), sort_keys=True),
        "plant": case.plant,
    }


def parameter_values(params: RobotParameters) -> dict[str, float]:
    """The true-parameter columns of ``params``."""
    values = {
        f"{link}.{f}": float(getattr(params.link(link), f))
        for link in LINK_NAMES
        for f in LINK_FIELDS
    }
    values["heel.com_from_heel_point"] = float(params.heel.com_from_heel_point)
    return values


def metrics_columns(metrics: RunMetrics) -> dict[str, Any]:
    """The run-wide and per-step columns of a run's metrics."""
    row: dict[str, Any] = {
        name: getattr(metrics, name) for name in _scalar_fields(RunMetrics, _RUN_SKIP)
    }
    steps = metrics.steps
    if steps:
        weight = np.array([s.duration for s in steps])
        weight = weight / weight.sum() if weight.sum() > 0 else np.full(len(steps), 1 / len(steps))

        def figure(name: str) -> np.ndarray:
            return np.array([getattr(s, name) for s in steps], dtype=float)

        row["mean_abs_error_rad"] = float(weight @ figure("mean_abs_error_rad"))
        row["max_abs_error_rad"] = float(figure("max_abs_error_rad").max())
        row["peak_torque_nm"] = float(figure("peak_torque_nm").max())
        row["rms_torque_nm"] = float(np.sqrt(weight @ figure("rms_torque_nm") ** 2))
        row["chattering_nm_per_s"] = float(weight @ figure("chattering_nm_per_s"))
    row.update(floor_columns(metrics.extra))
    row["extra"] = json.dumps(metrics.to_dict()["extra"], sort_keys=True)
    for step in steps:
        for name in _scalar_fields(StepMetrics, ("index",)):
            row[f"step{step.index}_{name}"] = getattr(step, name)
    return row


def floor_columns(extra: dict[str, Any]) -> dict[str, float]:
    """The floor's columns of a run's ``metrics.extra`` (nan where it has no floor)."""
    floor = extra.get("floor", {})
    rotation, slip = floor.get("foot_rotation_rad", []), floor.get("slip_m", [])
    return {
        "max_foot_rotation_rad": float(max(rotation)) if rotation else math.nan,
        "max_slip_m": float(max(slip)) if slip else math.nan,
        "toe_pull_ticks": float(floor.get("toe_pull_ticks", math.nan)),
    }


@dataclass(frozen=True)
class CaseOutcome:
    """What a worker sends back for one case: its row and, if asked for, its trajectory."""

    row: dict[str, Any]
    trajectory: Trajectory | None = None


def execute_case(case: SweepCase, record: bool = False) -> CaseOutcome:
    """Run ``case`` (drawing its true parameters here) and return its row, never raising.

    Args:
        case: the case.
        record: keep the trajectory (for ``--save-trajectories`` and the worst-case figure).

    Returns:
        the row (status "error" and the exception in ``reason`` if the case raised) and the
        trajectory (None unless recorded and the walk returned).
    """
    started = time.perf_counter()
    row = {**case_columns(case), "trajectory": ""}
    trajectory = None
    try:
        config = case.walk_config(record)  # draws the true parameters
        assert config.true_params is not None
        row.update(parameter_values(config.true_params))
        # pure: threaded workers (Dask's default) run walks side by side
        result = walk_on(case.plant, config)
        row.update(metrics_columns(result.metrics))
        trajectory = result.trajectory
    except Exception as error:  # a crashing case is an answer, stored as "error"
        row = {**row, **failed_row(case, error)}
    if case.stability and row["status"] != "error":
        try:
            row.update(stability_columns(config, row["status"], case.basin_directions, case.seed))
        except Exception as error:  # the walk's row stands; the analysis' crash is its note
            row["stability_reason"] = f"error: {type(error).__name__}: {error}"
    row["wall_time_s"] = time.perf_counter() - started
    row["worker"] = _worker()
    return CaseOutcome(row, trajectory)


def _worker() -> str:
    return f"{socket.gethostname()}:{os.getpid()}"


def failed_row(case: SweepCase, error: BaseException, where: str = "") -> dict[str, Any]:
    """The row of a case that raised ``error``: status "error", the exception as the reason.

    Args:
        case: the case.
        error: what it raised, in the case's own code (the reason says where), or what the
            executor raised for it (``where`` then says so, e.g. "worker failure").
        where: a prefix of the reason.
    """
    prefix = f"{where}: " if where else ""
    # the innermost frame of biped9 past the sweep machinery (else the innermost), to find the
    # bug without re-running the case
    frames = traceback.extract_tb(error.__traceback__)
    here = str(Path(__file__).parent)
    package = str(Path(__file__).parents[1])
    ours = [f for f in frames if f.filename.startswith(package) and not f.filename.startswith(here)]
    ours = ours or frames
    origin = ""
    if ours and not where:
        origin = f" (at {Path(ours[-1].filename).name}:{ours[-1].lineno} in {ours[-1].name})"
    return {
        **case_columns(case),
        "status": "error",
        "reason": f"{prefix}{type(error).__name__}: {error}{origin}",
        "trajectory": "",
    }


def run_case(case: SweepCase) -> dict[str, Any]:
    """Run one case and return its row (see the module docstring); never raises for the case.

    Example:
        >>> from biped9.sweep import SweepSpec
        >>> case = SweepSpec(levels=(0.45,), controllers=("pd",), samples=1, steps=1).cases()[0]
        >>> run_case(case)["case_id"]
        'e0.45-pd-0000'
    """
    return execute_case(case).row


def record_case(case: SweepCase) -> Trajectory | None:
    """Re-run ``case`` with the trajectory recorded (None if it raised)."""
    return execute_case(case, record=True).trajectory


def row_table(row: dict[str, Any], schema: pa.Schema) -> pa.Table:
    """One row as an Arrow table of ``schema`` (missing columns null)."""
    return pa.Table.from_pylist([{name: row.get(name) for name in schema.names}], schema=schema)
