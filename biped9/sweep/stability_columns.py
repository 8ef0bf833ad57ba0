"""A sweep's stability margin per robot: the columns of a case's gait analysis (opt-in).

With ``SweepSpec(stability=True)`` (``biped9 sweep --stability``), every case whose walk is ok
gets the analysis of ``biped9 stability --newton-step 1e-6 --multiplier-steps 1e-6,1e-7``
(`analyze_biped`: 3 warm-up steps, Newton, the multipliers at two steps). The steps are smaller
than the command's defaults because the landing grazes the section: at 1e-5 computed torque's
nominal landing puts its heel 0.0138 um into the ground (measured, docs/stability.md).
``max_abs_multiplier`` is the robot's stability margin: near the cycle a perturbation keeps at
most that fraction of itself per step (below 1: stable). With ``basin_directions`` > 0 the case
also gets ``basin_rad_s``: the smallest change of the joint rates just after touchdown, over
that many directions seeded by the case's seed, from which the walk does not return
(`biped_basin`). A case that is not ok is not analysed (its columns are empty,
``stability_reason`` says why): its gait has no cycle to analyse.

Each analysis walks about 120 steps (20 minutes of a core for the 45 % upper corner), so these
columns are for small sweeps.
"""

from __future__ import annotations

from typing import Any

import pyarrow as pa

from biped9.sim.config import WalkConfig
from biped9.stability.biped_analysis import analyze_biped
from biped9.stability.biped_basin import BasinSettings
from biped9.stability.settings import StabilitySettings

#: The columns a stability sweep adds, with their Arrow types.
STABILITY_TYPES: dict[str, pa.DataType] = {
    "fixed_point_residual": pa.float64(),
    "max_abs_multiplier": pa.float64(),
    "multiplier_agreement": pa.float64(),
    "stable": pa.bool_(),
    "steps_to_converge": pa.int64(),
    "basin_rad_s": pa.float64(),
    "stability_reason": pa.string(),
}

#: The analysis a sweep runs (module doc).
SWEEP_STABILITY = StabilitySettings(newton_step=1e-6, multiplier_steps=(1e-6, 1e-7))


def stability_columns(
    config: WalkConfig, status: str, basin_directions: int, seed: int
) -> dict[str, Any]:
    """The stability columns of a case walked with ``config`` that ended with ``status``.

    Args:
        config: the case's walk.
        status: its walk's status (only "ok" is analysed).
        basin_directions: directions of the basin estimate (0: none).
        seed: the basin directions' seed (the case's).
    """
    if status != "ok":
        return {"stability_reason": f"not analysed: the walk ended {status}"}
    basin = BasinSettings(directions=basin_directions, seed=seed) if basin_directions else None
    stability = analyze_biped(config, SWEEP_STABILITY, basin=basin)
    result = stability.result
    return {
        "fixed_point_residual": result.fixed_point_residual,
        "max_abs_multiplier": result.max_abs_multiplier,
        "multiplier_agreement": result.multiplier_agreement,
        "stable": result.stable,
        "steps_to_converge": result.steps_to_converge,
        "basin_rad_s": stability.basin_rad_s,
        "stability_reason": result.reason,
    }
