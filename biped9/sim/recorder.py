"""The walk's tick-by-tick record, kept as lists while it runs and turned into arrays at the end."""

from __future__ import annotations

import numpy as np

from biped9.sim.metrics import StepMetrics, step_metrics

#: What a walk records at each control tick (the fields of `Trajectory`).
FIELDS = (
    "t",
    "step",
    "support",
    "phase",
    "joints",
    "rates",
    "joints_ref",
    "rates_ref",
    "torque",
    "tracked",
    "wrench",
    "cop",
    "cop_margin",
    "friction_ratio",
    "q_world",
    "v_world",
    "contact",
    "contact_force",
    "sliding_violations",
    "filter_change",
    "regular",
)


#: The fields a step's `StepMetrics` reads.
_STEP_FIELDS = (
    "t",
    "joints",
    "joints_ref",
    "tracked",
    "torque",
    "wrench",
    "friction_ratio",
    "cop_margin",
    "sliding_violations",
    "filter_change",
    "regular",
)


class Recorder:
    """Rows of the walk, one per control tick."""

    def __init__(self) -> None:
        self.rows: dict[str, list] = {name: [] for name in FIELDS}
        self._columns = tuple(self.rows.values())

    def append(self, *row: object) -> None:
        """Append one tick: a value for every field, in the order of `FIELDS`.

        Positional for the walk's every tick: 21 keywords cost more than the appends.
        """
        for column, value in zip(self._columns, row, strict=True):
            column.append(value)

    def arrays(self, start: int = 0, names: tuple[str, ...] = FIELDS) -> dict[str, np.ndarray]:
        """The rows from ``start`` on, as arrays: of the fields ``names`` (default: all)."""
        return {name: np.array(self.rows[name][start:]) for name in names}

    def step_metrics(
        self, index: int, support: str, start: int, duration: float, touchdown: bool
    ) -> StepMetrics:
        """The `StepMetrics` of the step whose ticks are the rows from ``start`` on.

        The contact figures leave out the ticks an impact cut short (not ``regular``).
        """
        rows = self.arrays(start, _STEP_FIELDS)  # not the world's poses: a step's cost
        regular = rows["regular"]
        return step_metrics(
            index,
            support,
            rows["t"],
            rows["joints"] - rows["joints_ref"],
            rows["tracked"],
            rows["torque"],
            rows["wrench"][regular, 1],
            rows["friction_ratio"][regular],
            rows["cop_margin"][regular],
            rows["sliding_violations"],
            rows["filter_change"],
            duration,
            touchdown,
        )

    def __len__(self) -> int:
        return len(self.rows["t"])
