"""The closed-loop biped's step-to-step map P, on the section just after a touchdown.

P takes chart coordinates y of the section (`biped_section`) to the state just after the next
touchdown's exchange, in the same chart: the closed loop (`biped9.sim.simulator.walk`) walks one
step of the steady reference from the section's state. The next step's support is the other
foot; read in the chain rooted at it, the robot is the same if it is left-right symmetric, so P
maps the section to itself (a robot whose legs differ walks two steps per map, back onto the
same foot). A step that falls, scuffs, diverges, asks the ground for a force it cannot give, or
lands on other points than the section's raises `ReturnMapFailedError`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from biped9.hybrid.plant import Plant
from biped9.model.parameters import SIDES, RobotParameters
from biped9.model.robot import Robot
from biped9.sim.config import WalkConfig
from biped9.sim.simulator import StepStart, walk, walking_reference
from biped9.stability.biped_section import BipedSection, full_coordinates, mirrored
from biped9.stability.errors import ReturnMapFailedError, check_count

#: Steps walked from upright before the section is placed: the first step starts from standing
#: and lands differently; by the third the references are steady.
WARMUP_STEPS = 3
#: The biped's difference steps for the multipliers: the closed loop lands on its toe tip with
#: the sole within ~2e-5 rad of flat, its heel and metatarsal points ~1 um up, so a perturbation
#: of 1e-4 can put them into the ground (measured: the step 1e-4 fails, 1e-5 does not).
BIPED_MULTIPLIER_STEPS = (1e-6, 1e-5)


def is_symmetric(params: RobotParameters) -> bool:
    """Whether each left link has the same parameters as its right twin."""
    left, right = SIDES
    return all(
        params.links[name] == params.links[name.replace(left, right)]
        for name in params.links
        if name.startswith(left)
    )


@dataclass(frozen=True, eq=False)
class BipedReturnMap:
    """P on the section of a closed-loop walk (module doc); call it with y (m,).

    Attributes:
        config: the walk, with ``steps`` the steps per map (1, or 2 for an asymmetric robot).
        section: the section and its chart.
        index: the step index P walks (a steady step's, with the section's support).
    """

    config: WalkConfig
    section: BipedSection
    index: int

    def __call__(self, y: np.ndarray) -> np.ndarray:
        """(m,) P(y): the chart coordinates after one step (two for an asymmetric robot).

        Raises:
            ReturnMapFailedError: the step did not end on the section (module doc).
        """
        section = self.section
        start = StepStart(self.index, section.support, section.state(y))
        result = walk(self.config, start=start)
        metrics = result.metrics
        if metrics.status != "ok" or result.end is None:
            raise ReturnMapFailedError(f"{metrics.status}: {metrics.reason}")
        end = result.end
        expected = section.contacts
        if end.support != section.support:
            expected = mirrored(expected)
        if end.state.mode.contacts != expected:
            raise ReturnMapFailedError(
                f"the step landed resting on {', '.join(end.state.mode.contacts.points)}; the "
                f"section rests on {', '.join(expected.points)}"
            )
        return section.chart(full_coordinates(section.plant, end.state, end.support))


def biped_return_map(
    config: WalkConfig, warmup_steps: int = WARMUP_STEPS
) -> tuple[BipedReturnMap, np.ndarray]:
    """Walk ``warmup_steps`` from upright and place the section at the last landing.

    Args:
        config: the walk (robot, controller, plant); its ``steps`` and ``record`` are ignored.
        warmup_steps: steps walked before the section (>= 1).

    Returns:
        (P, y0): the map and the chart coordinates of the warm-up's last landing (the chart's
        origin, so zeros), the nominal start of a fixed-point search.

    Raises:
        ReturnMapFailedError: the warm-up walk failed (the robot cannot walk that far).
        StabilityError: ``warmup_steps`` < 1.
    """
    warmup_steps = check_count("warmup_steps", warmup_steps)
    warmup = walk(replace(config, steps=warmup_steps, record=False))
    if warmup.metrics.status != "ok" or warmup.end is None:
        raise ReturnMapFailedError(
            f"the walk failed before the section, in its {warmup_steps} warm-up steps: "
            f"{warmup.metrics.status}: {warmup.metrics.reason}"
        )
    true = config.plant_params
    plant = Plant(Robot(true))
    section = BipedSection.through(plant, warmup.end.support, warmup.end.state)
    steady = len(walking_reference(config).steps)
    index = warmup.end.index
    while index < steady:  # two steps on: the same support foot
        index += 2
    steps = 1 if is_symmetric(true) else 2
    p = BipedReturnMap(replace(config, steps=steps, record=False), section, index)
    return p, section.chart(section.origin)
