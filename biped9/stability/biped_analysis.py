"""Is the closed-loop biped's gait a stable limit cycle? `analyze_stability` on its return map.

The walk warms up from standing, the section is placed at the last landing (`biped_map`), and
the analysis starts there: Newton on P(y) - y, the multipliers of DP at two difference steps, and
the steps from the warm-up's landing to the fixed point, and on request the basin in the joint
rates (`biped_basin`). A robot that cannot walk the warm-up
has no section: its result says so (no fixed point, not stable), as a robot that falls during the
analysis does (`analyze_stability`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from biped9.sim.config import WalkConfig
from biped9.stability.analysis import analyze_stability
from biped9.stability.basin import BasinEstimate
from biped9.stability.biped_basin import BasinSettings, biped_basin
from biped9.stability.biped_map import WARMUP_STEPS, biped_return_map
from biped9.stability.errors import ReturnMapFailedError
from biped9.stability.result import StabilityResult
from biped9.stability.settings import StabilitySettings


@dataclass(frozen=True, eq=False)
class BipedStability:
    """The stability of a closed-loop walk's gait.

    Attributes:
        result: the analysis of P in the section's chart coordinates.
        support: the support foot of the section's steps ("" without a section).
        contacts: the points resting on the ground just after the section's touchdown.
        section_state: (21,) the fixed point's state just after touchdown, (q_air[1:], v_air)
            rooted at the support's toe [m, rad, m/s, rad/s] (the warm-up landing's when no
            fixed point was found; empty without a section).
        warmup_steps: the steps walked from standing before the section.
        basin: the basin in the joint rates [rad/s] (None: not asked for, or no stable fixed
            point).
    """

    result: StabilityResult
    support: str
    contacts: tuple[str, ...]
    section_state: np.ndarray
    warmup_steps: int
    basin: BasinEstimate | None = None

    @property
    def basin_rad_s(self) -> float | None:
        """The basin estimate (`BasinEstimate.minimum`) [rad/s], or None."""
        return self.basin.minimum if self.basin is not None else None

    def to_dict(self) -> dict[str, Any]:
        """The result's fields (`StabilityResult.to_dict`), the section's and the basin's."""
        return {
            **self.result.to_dict(),
            "section_dimension": int(self.result.fixed_point.size),
            "section_support": self.support,
            "section_contacts": list(self.contacts),
            "section_state": self.section_state.tolist(),
            "warmup_steps": self.warmup_steps,
            "basin_rad_s": self.basin_rad_s,
            **(self.basin.to_dict() if self.basin is not None else {}),
        }


def analyze_biped(
    config: WalkConfig,
    settings: StabilitySettings | None = None,
    warmup_steps: int = WARMUP_STEPS,
    progress: Callable[[int], None] | None = None,
    basin: BasinSettings | None = None,
) -> BipedStability:
    """The fixed point, multipliers and convergence of ``config``'s closed-loop gait.

    Args:
        config: the walk (robot, controller, plant); its ``steps`` and ``record`` are ignored.
        settings: the analysis' tolerances and steps (None: `StabilitySettings()`).
        warmup_steps: steps walked from standing before the section.
        progress: called with the count of map evaluations (steps walked) after each one
            (not the basin's).
        basin: also estimate the basin of a stable fixed point (`biped_basin`), at several
            times the analysis' cost.

    Returns:
        The stability; a robot that falls gives ``result.stable`` False and the reason.

    Raises:
        StabilityError: bad settings or ``warmup_steps``.
    """
    settings = StabilitySettings() if settings is None else settings
    try:
        return_map, y0 = biped_return_map(config, warmup_steps)
    except ReturnMapFailedError as failure:
        return BipedStability(
            StabilityResult.without_multipliers(settings.multiplier_steps, failure.reason),
            "",
            (),
            np.zeros(0),
            warmup_steps,
        )
    result = analyze_stability(return_map, y0, settings, progress=progress)
    section = return_map.section
    estimate = None
    if basin is not None and result.stable:
        estimate = biped_basin(return_map, result.fixed_point, basin)
    return BipedStability(
        result,
        section.support,
        section.contacts.points,
        section.point(result.fixed_point),
        warmup_steps,
        estimate,
    )
