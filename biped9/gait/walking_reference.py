"""The references of a whole walk: a first step from upright, then steady steps.

Each step starts from the relabelled touchdown pose of the last and from the nominal robot's
post-impact rates there, so the references agree with the nominal hybrid dynamics: positions are
continuous across steps and the rates jump exactly as the impact maps say (eqs. 4, 6). Condition
(8), "the same reference signals at each step", holds once the steps have converged: after the
first few steps the touchdown rate changes by less than ``tolerance`` and the last step is reused.
"""

from __future__ import annotations

import functools
import warnings
from dataclasses import dataclass, replace

import numpy as np

from biped9.disk_cache import cached_on_disk
from biped9.errors import ParameterError
from biped9.gait.pattern import GaitPattern
from biped9.gait.step_reference import StepPlan, StepReference
from biped9.gait.synthesis import synthesize_step
from biped9.gait.touchdown import TouchdownPose, solve_touchdown
from biped9.hybrid.contacts import ContactSet
from biped9.hybrid.exchange import exchange, joints
from biped9.hybrid.plant import Plant
from biped9.model.coordinates import air_state
from biped9.model.parameters import RobotParameters
from biped9.model.robot import Robot
from biped9.model.urdf import other_side


@dataclass(frozen=True)
class WalkingReference:
    """The nominal references of a walk.

    Attributes:
        steps: the synthesized steps: the first from upright, then each from the last one's
            touchdown until the steps converged; the last is reused from then on.
        touchdown: the solved touchdown pose.
        pattern: the walking pattern.
        params: the nominal robot they were built for.
        impact_mode: the impact map they anticipate.
        converged: whether the last two steps' touchdown rates agree within the tolerance.
    """

    steps: tuple[StepReference, ...]
    touchdown: TouchdownPose
    pattern: GaitPattern
    params: RobotParameters
    impact_mode: str
    converged: bool = True

    @property
    def first(self) -> StepReference:
        """The first step, from upright."""
        return self.steps[0]

    @property
    def steady(self) -> StepReference:
        """The converged step, reused for every step after the synthesized ones."""
        return self.steps[-1]

    def step(self, index: int) -> StepReference:
        """The reference of step ``index`` (0-based), in step-local time from 0.

        The curves live in the support-rooted chain, so they serve either foot; the support
        alternates from the first step's.
        """
        if index < 0:
            raise ParameterError(f"step index must be >= 0, got {index}")
        step = self.steps[min(index, len(self.steps) - 1)]
        support = self.first.support if index % 2 == 0 else other_side(self.first.support)
        return step if step.support == support else replace(step, support=support)

    def start_state(self, index: int) -> tuple[np.ndarray, np.ndarray]:
        """(j, j') of the reference at the start of step ``index``."""
        j, jd, _ = self.step(index).evaluate(0.0)
        return j, jd


def post_impact_start(
    robot: Robot, step: StepReference, impact_mode: str
) -> tuple[np.ndarray, np.ndarray]:
    """The next step's start (j, j') from a step's touchdown, by the walk's own exchange.

    At the references' touchdown the swing sole lands flat (A, M and B at once) while the
    support's toe (M, B) rests on the ground: `hybrid.exchange.exchange`, as in the walk.
    """
    support, swing = step.support, other_side(step.support)
    j, jd, _ = step.evaluate(step.duration)
    plant = Plant(robot)
    q_air, v_air = air_state(np.zeros(3), j, np.zeros(3), jd)
    toe = ContactSet.of(f"{support}_M", f"{support}_B")
    before = plant.from_air(plant.mode_for(toe, (support,), q_air, support), q_air, v_air, support)
    after, _ = exchange(plant, before, ContactSet.flat(swing).points, swing, impact_mode)
    return joints(plant, after, swing)


def build_walking_reference(
    robot: Robot,
    pattern: GaitPattern | None = None,
    first_support: str = "left",
    impact_mode: str = "flat",
    tolerance: float = 1e-3,
    max_steps: int = 8,
) -> WalkingReference:
    """Synthesize the first step, the second, and iterate to the steady step.

    Args:
        robot: the nominal robot.
        pattern: the walking pattern (default: `GaitPattern()`).
        first_support: the support foot of the first step.
        impact_mode: the impact map the references anticipate ("paper" or "flat").
        tolerance: touchdown-rate change [rad/s] below which the steps have converged.
        max_steps: steps synthesized at most while converging.
    """
    if max_steps < 1:
        raise ParameterError(f"max_steps must be >= 1, got {max_steps}")
    pattern = pattern if pattern is not None else GaitPattern()
    touchdown = solve_touchdown(robot, pattern, first_support)
    first = synthesize_step(
        robot, pattern, StepPlan.from_upright(first_support, touchdown.joints, pattern)
    )
    steps = [first]
    support = first_support
    last_rate = first.evaluate(first.duration)[1][0]
    converged = False
    for _ in range(max_steps):
        support = other_side(support)
        j0, jd0 = post_impact_start(robot, steps[-1], impact_mode)
        plan = StepPlan(support, 0.0, pattern.step_duration, j0, jd0, touchdown.joints)
        step = synthesize_step(robot, pattern, plan)
        steps.append(step)
        rate = step.evaluate(step.duration)[1][0]
        if len(steps) > 2 and abs(rate - last_rate) < tolerance:
            converged = True
            break
        last_rate = rate
    if not converged:
        warnings.warn(
            f"the walking references did not converge in {max_steps} steps (last touchdown-rate "
            f"change {abs(rate - last_rate):.2e} rad/s > {tolerance:g}); the last step is reused",
            RuntimeWarning,
            stacklevel=2,
        )
    return WalkingReference(
        steps=tuple(steps),
        touchdown=touchdown,
        pattern=pattern,
        converged=converged,
        params=robot.params,
        impact_mode=impact_mode,
    )


def cached_walking_reference(
    params: RobotParameters,
    pattern: GaitPattern,
    first_support: str = "left",
    impact_mode: str = "flat",
) -> WalkingReference:
    """`build_walking_reference` for the robot of ``params``, built once per process and machine.

    A sweep runs thousands of closed loops against the same nominal references; synthesizing
    them takes seconds, so a process keeps the last 8 it built (`functools.lru_cache`, safe in
    threads), and the disk keeps them for the next process (`biped9.disk_cache.cached_on_disk`:
    keyed by these arguments, biped9's version and source).
    """
    return _cached_walking_reference(params, pattern, first_support, impact_mode)


@functools.lru_cache(maxsize=8)
def _cached_walking_reference(
    params: RobotParameters, pattern: GaitPattern, first_support: str, impact_mode: str
) -> WalkingReference:
    """`cached_walking_reference` with every argument given (one cache key per reference)."""
    return cached_on_disk(
        "walking-reference",
        (repr(params), repr(pattern), first_support, impact_mode),
        lambda: build_walking_reference(Robot(params), pattern, first_support, impact_mode),
        WalkingReference,
    )
