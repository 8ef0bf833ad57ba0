"""Figures of a gait's stability: the multipliers in the unit circle.

The multipliers are the eigenvalues of the step-to-step map's Jacobian at its fixed point
(`biped9.stability`); a gait is stable when all lie inside the unit circle.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from matplotlib.axes import Axes

#: Markers of the sets of multipliers, in the order given.
MARKERS = ("o", "s", "^", "D", "v", "x")


def plot_multipliers(named: Mapping[str, np.ndarray], ax: Axes | None = None) -> Axes:
    """Each set of multipliers in the complex plane, with the unit circle.

    Args:
        named: label -> (m,) complex multipliers (a robot and controller, e.g. "nominal, smc").
        ax: the axes to draw on (None: a new figure).

    Returns:
        The axes.
    """
    if ax is None:
        import matplotlib.pyplot as plt  # the backend is the caller's

        ax = plt.figure(figsize=(6, 6)).add_subplot()
    angle = np.linspace(0.0, 2.0 * np.pi, 361)
    ax.plot(np.cos(angle), np.sin(angle), color="0.5", linewidth=1.0, label="|lambda| = 1")
    for (label, values), marker in zip(named.items(), MARKERS * len(named), strict=False):
        z = np.asarray(values, dtype=complex)
        largest = f"max |lambda| {np.abs(z).max():.3g}" if z.size else "no fixed point"
        ax.plot(z.real, z.imag, marker, fillstyle="none", label=f"{label} ({largest})")
    ax.set_aspect("equal")
    ax.set_xlim(-1.1, 1.1)
    ax.set_ylim(-1.1, 1.1)
    ax.axhline(0.0, color="0.85", linewidth=0.8)
    ax.axvline(0.0, color="0.85", linewidth=0.8)
    ax.set_xlabel("Re lambda")
    ax.set_ylabel("Im lambda")
    ax.set_title("multipliers of the step-to-step map")
    ax.legend(loc="lower left", fontsize="small")
    return ax


def multipliers_of(report: Mapping[str, object]) -> np.ndarray:
    """(m,) the complex multipliers of a ``biped9 stability --json`` report (its [re, im])."""
    pairs = np.asarray(report["multipliers"], dtype=float).reshape(-1, 2)
    return pairs[:, 0] + 1j * pairs[:, 1]
