"""Matplotlib figures of the model and of runs (one module per subject)."""

from biped9.plots.model import plot_foot, plot_pose

__all__ = ["plot_foot", "plot_pose"]
