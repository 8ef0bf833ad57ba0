"""Helpers of the hybrid system's tests: robots drawn across the paper's box."""

from __future__ import annotations

from biped9.model import Robot, nominal_parameters
from biped9.model.perturb import PAPER_ERRORS, draw_factors, scale_parameters


def drawn_robot(seed: int, symmetric: bool) -> Robot:
    """A robot drawn uniformly in the paper's 45/45/10/20 % box: both legs alike, or every link
    on its own."""
    factors = draw_factors(PAPER_ERRORS, seed)
    if symmetric:
        for link in ("toe", "heel", "shin", "thigh"):
            factors[f"right_{link}"] = dict(factors[f"left_{link}"])
    return Robot(scale_parameters(nominal_parameters(), factors))
