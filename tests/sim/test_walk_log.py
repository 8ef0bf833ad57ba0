"""The walk's record: contacts judged, steps closed, the first failure kept."""

from __future__ import annotations

import numpy as np

from biped9.hybrid.contacts import ContactSet
from biped9.hybrid.energy import EnergyAudit
from biped9.hybrid.events import guards
from biped9.hybrid.plant import Plant
from biped9.model import Robot
from biped9.sim.walk_log import ENERGY_TOLERANCE, StepLog, WalkLog


def standing(robot: Robot):  # type: ignore[no-untyped-def]
    plant = Plant(robot)
    q = np.zeros(11)
    mode = plant.mode_for(ContactSet.flat("left"), ("left",), q, "left")
    state = plant.from_air(mode, q, np.zeros(11), "left")
    tau = np.concatenate(([0.0], robot.model("left", "foot_flat").gravity(np.zeros(7))))
    return plant, state, guards(plant, state, tau, "left"), tau


def test_a_step_whose_energy_does_not_close_is_inconsistent(robot: Robot) -> None:
    plant, state, g, tau = standing(robot)
    log = WalkLog(robot.model("left", "air"), 0.8, strict=False, record=False)
    step = StepLog(0, "left", 0.0, 0, EnergyAudit(700.0))
    world = plant.to_air(state, "left")
    j = world[0][3:]
    log.tick(
        0.0,
        step,
        "foot_flat",
        state,
        world,
        (j, j),
        (j, j),
        tau,
        np.ones(8, bool),
        g,
        0,
        0.0,
        700.0,
    )
    step.t_end = 0.002
    step.audit.add_work(np.array([1.0]), np.array([1.0]))  # 1 J of work, no energy change
    log.finish_step(step, 700.0)
    assert log.status == "inconsistent"
    assert "misses by +1.00e+00 J" in log.reason
    assert log.max_energy_residual > ENERGY_TOLERANCE
    log.fail("fell", "later")  # the first failure is the one kept
    assert log.status == "inconsistent"


def test_friction_beyond_mu_and_a_rolled_foot_are_infeasible(robot: Robot) -> None:
    plant, state, g, tau = standing(robot)
    log = WalkLog(robot.model("left", "air"), 1e-9, strict=True, record=False)
    step = StepLog(0, "left", 0.0, 0, EnergyAudit(700.0))
    g.forces["left_A"][0] = 5.0  # a tangential force: beyond mu = 1e-9
    log.check_contact(step, "foot_flat", True, state, g, 0.01)
    assert log.status == "infeasible-contact" and "friction ratio" in log.reason
    rolled = plant.with_contacts(state, ContactSet.of("left_M", "left_B"))
    log = WalkLog(robot.model("left", "air"), 0.8, strict=False, record=False)
    log.check_contact(step, "foot_flat", True, rolled, guards(plant, rolled, tau, "left"), 0.02)
    assert log.infeasible_ticks == 1 and "its A left the ground" in log.contact_violation
    assert log.status == "ok"  # reported, not stopped
