"""The walk's tick-by-tick record, kept as lists while it runs and turned into arrays at the end."""

from __future__ import annotations

import numpy as np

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


class Recorder:
    """Rows of the walk, one per control tick."""

    def __init__(self) -> None:
        self.rows: dict[str, list] = {name: [] for name in FIELDS}

    def add(self, **values: object) -> None:
        """Append one tick (every field of `FIELDS`)."""
        for name, value in values.items():
            self.rows[name].append(value)

    def arrays(self, start: int = 0) -> dict[str, np.ndarray]:
        """The rows from ``start`` on, as arrays."""
        return {name: np.array(values[start:]) for name, values in self.rows.items()}

    def __len__(self) -> int:
        return len(self.rows["t"])
