"""The hybrid system of the walk: contacts, events, impacts, the support exchange, the energy.

The robot on the ground is a hybrid system (Sections 3.2, 3.3): continuous dynamics while a set
of contacts holds, and discrete events where it changes.

- `contacts`: the contact points (heel A, metatarsal M, toe tip B of each sole), their heights
  and the constraint rows of a set of them.
- `plant`: the true robot's dynamics for every set of contacts, in one state (`Plant`,
  `PlantMode`, `PlantState`): fixed-base phase models where a toe is held, constraint rows
  solved with the dynamics elsewhere, the contact forces of every mode.
- `integrator`: the one RK4 and the one event locator (the walk, the references, the tests).
- `events`: the guards (touchdown: a point reaches the ground; lift-off: a load reaches zero),
  `advance` (integrate to the first event) and the transitions after one.
- `lcp`: the unilateral contact problem, solved by ProxQP (impacts and lift-offs).
- `impact`: the plastic impact maps (eqs. 3-6).
- `exchange`: the support exchange at a landing, and the relabelling of the support.
- `ground_reaction`: the ground reaction a fixed-base motion needs (what the references are
  held to).
- `energy`: the energy audit.
"""

from biped9.hybrid.contacts import (
    CONTACT_POINTS,
    SOLE_POINTS,
    ContactSet,
    sole_height,
    sole_heights,
)
from biped9.hybrid.energy import EnergyAudit, StepEnergy, mechanical_energy
from biped9.hybrid.events import Event, Guards, advance, guards, lift_off, settle, touch_down
from biped9.hybrid.exchange import exchange, joints
from biped9.hybrid.ground_reaction import (
    GroundReaction,
    GroundReactionModel,
    SupportInterval,
    support_interval,
)
from biped9.hybrid.impact import IMPACT_MODES, ImpactResult, ImpactStage, touchdown_impact
from biped9.hybrid.integrator import EVENT_TIME_TOL_S, locate_event, rk4_step
from biped9.hybrid.lcp import ContactSolveError, solve_contact_rows, solve_unilateral
from biped9.hybrid.plant import Plant, PlantMode, PlantState, PlantStateError

__all__ = [
    "CONTACT_POINTS",
    "EVENT_TIME_TOL_S",
    "IMPACT_MODES",
    "SOLE_POINTS",
    "ContactSet",
    "ContactSolveError",
    "EnergyAudit",
    "Event",
    "GroundReaction",
    "GroundReactionModel",
    "Guards",
    "ImpactResult",
    "ImpactStage",
    "Plant",
    "PlantMode",
    "PlantState",
    "PlantStateError",
    "StepEnergy",
    "SupportInterval",
    "advance",
    "exchange",
    "guards",
    "joints",
    "lift_off",
    "locate_event",
    "mechanical_energy",
    "rk4_step",
    "settle",
    "sole_height",
    "sole_heights",
    "solve_contact_rows",
    "solve_unilateral",
    "support_interval",
    "touch_down",
    "touchdown_impact",
]
