"""The support exchange (Section 3.2.3): the landed foot becomes the support; nothing moves.

In the paper the exchange is instantaneous: right after the swing foot's touchdown the old
support is in the air and the new one is the fixed base. Here the exchange is two things, both
without a jump in any point's place or velocity:

- the landing impact (`impact.touchdown_impact`) with the landing foot's contacts sticking (it
  is the support from its first touch: eq. 4 stops its toe in x and z) and the old support's, if
  it still rests on the ground, unilateral and frictionless until it lifts;
- a relabelling: the controller's joint angles are read in the chain rooted at the new support
  (`joints`, through `model.coordinates.swap_support`), and the plant's tree is rooted there
  when its toe is held.

The closed loop (`biped9.sim.simulator`) and the references' post-impact start
(`biped9.gait.walking_reference.post_impact_start`) both go through `exchange`.
"""

from __future__ import annotations

import numpy as np

from biped9.hybrid.events import touch_down
from biped9.hybrid.impact import ImpactResult
from biped9.hybrid.plant import Plant, PlantState


def exchange(
    plant: Plant,
    state: PlantState,
    landing: tuple[str, ...],
    new_support: str,
    impact_mode: str,
) -> tuple[PlantState, ImpactResult]:
    """The state after the ``landing`` points of ``new_support`` touch down and it takes over.

    Args:
        plant: the plant.
        state: the state at the touchdown (the old support's mode).
        landing: the new support's points that reach the ground now.
        new_support: the landing foot.
        impact_mode: how simultaneous touchdowns are stopped ("flat" or "paper").

    Returns:
        (the state in the mode of the points resting on the ground, the landing impact).
    """
    return touch_down(plant, state, landing, impact_mode, (new_support,))


def joints(plant: Plant, state: PlantState, support: str) -> tuple[np.ndarray, np.ndarray]:
    """(j, j') (8,) each: the joint angles and rates in the chain rooted at ``support``."""
    q_air, v_air = plant.to_air(state, support)
    return q_air[3:], v_air[3:]
