"""Robots drawn across the paper's box, for the property tests of every package."""

from __future__ import annotations

from biped9.model import PAPER_ERRORS, Robot, UncertaintyModel, draw_parameters, nominal_parameters


def drawn_robot(seed: int, symmetric: bool) -> Robot:
    """A robot drawn uniformly in the paper's 45/45/10/20 % box: both legs alike, or every link
    on its own."""
    model = UncertaintyModel(PAPER_ERRORS, "uniform", symmetric=symmetric)
    return Robot(draw_parameters(nominal_parameters(), model, seed))
