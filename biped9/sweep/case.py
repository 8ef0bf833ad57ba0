"""One case of a sweep: a perturbed robot under one controller, as plain (picklable) data.

A case carries no robot and no model, only what defines it: the relative error ``level``
applied to the parameter groups in ``vary``, the ``seed`` and ``draw`` the true parameters are
drawn with, the controller and its settings, the number of steps. The true parameters are drawn
from them where the case runs (`SweepCase.true_parameters`), so a worker on another machine needs
nothing from the process that made the case, and the same case gives the same robot everywhere.
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass, field
from typing import Any

from biped9.control.settings import ControllerSettings
from biped9.errors import UnknownNameError
from biped9.model.parameters import RobotParameters, nominal_parameters
from biped9.model.perturb import DRAWS, ParameterErrors, draw_parameters
from biped9.sim.config import WalkConfig
from biped9.sweep.errors import SweepError

#: The parameter groups a level applies to (`ParameterErrors`' fields: em, eI, el, ed).
VARY_GROUPS = ("mass", "inertia", "length", "com")

#: Draws that give the same robot for every seed: one sample per level is enough.
DETERMINISTIC_DRAWS = ("upper", "lower")

#: Case ids name files, so they keep to these characters.
_CASE_ID = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")


def check_vary(vary: tuple[str, ...] | list[str]) -> tuple[str, ...]:
    """``vary`` as a tuple of distinct groups in `VARY_GROUPS` order.

    Raises:
        UnknownNameError: for a group that is not one of `VARY_GROUPS`.
        SweepError: for an empty or repeated list.
    """
    groups = tuple(vary)
    for group in groups:
        if group not in VARY_GROUPS:
            raise UnknownNameError("parameter group", group, VARY_GROUPS)
    if not groups:
        raise SweepError(f"vary: expected at least one of {', '.join(VARY_GROUPS)}, got none")
    if len(set(groups)) != len(groups):
        raise SweepError(f"vary: a group is repeated in {', '.join(groups)}")
    return tuple(g for g in VARY_GROUPS if g in groups)


def check_level(level: object) -> float:
    """A level (relative error, a fraction) as a float.

    Raises:
        SweepError: unless it is a finite number >= 0.
    """
    if isinstance(level, bool) or not isinstance(level, int | float) or not math.isfinite(level):
        raise SweepError(f"level must be a finite number >= 0, got {level!r}")
    if level < 0:
        raise SweepError(f"level must be >= 0 (a relative error), got {level!r}")
    return float(level)


def check_draw(draw: str, level: float) -> str:
    """``draw`` if it can draw at ``level``.

    Raises:
        UnknownNameError: for a draw not in `DRAWS`.
        SweepError: for "uniform" or "lower" at a level >= 1, where a factor 1 - e <= 0 would
            make a mass, inertia, length or c.o.g. distance zero or negative.
    """
    if draw not in DRAWS:
        raise UnknownNameError("draw", draw, DRAWS)
    if draw in ("uniform", "lower") and level >= 1.0:
        raise SweepError(
            f"draw {draw!r} at level {level:g} reaches a factor 1 - e = {1.0 - level:g}, "
            "which makes masses or lengths <= 0; use draw 'log-uniform' (factors in "
            "[1/(1+e), 1+e]) or 'auto' for levels >= 1"
        )
    return draw


def check_walk_options(
    steps: int, controller: str, settings: ControllerSettings, dt_control: float
) -> None:
    """Let `WalkConfig` check the options a case passes to the walk.

    Raises:
        ParameterError, UnknownNameError: as `WalkConfig` does (steps, controller, dt_control).
    """
    WalkConfig(steps=steps, controller=controller, settings=settings, dt_control=dt_control)


@dataclass(frozen=True)
class SweepCase:
    """One closed-loop walk of a sweep.

    Attributes:
        case_id: unique name within the sweep; it names the row's file, so letters, digits,
            ".", "_" and "-" only.
        level: relative error e applied to every group in ``vary`` (0.45 is 45 %).
        controller: a name in `biped9.control.CONTROLLER_NAMES`.
        sample: index of the robot drawn at this level (several controllers share it).
        seed: seed of the draw of the true parameters (`biped9.model.draw_parameters`).
        steps: steps to walk.
        settings: the controller's settings (gains and assumed bounds).
        draw: how the factors are drawn ("uniform", "log-uniform", "upper", "lower").
        vary: the parameter groups the level applies to; the others stay nominal.
        dt_control: control period [s].

    Raises:
        SweepError, ParameterError, UnknownNameError: for an invalid field, naming it.
    """

    case_id: str
    level: float
    controller: str
    sample: int
    seed: int
    steps: int = 5
    settings: ControllerSettings = field(default_factory=ControllerSettings)
    draw: str = "uniform"
    vary: tuple[str, ...] = VARY_GROUPS
    dt_control: float = 0.002

    def __post_init__(self) -> None:
        if not isinstance(self.case_id, str) or not _CASE_ID.match(self.case_id):
            raise SweepError(
                f"case id must be letters, digits, '.', '_' or '-' (it names a file), "
                f"got {self.case_id!r}"
            )
        object.__setattr__(self, "level", check_level(self.level))
        for name in ("sample", "seed"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise SweepError(
                    f"case {self.case_id}: {name} must be an integer >= 0, got {value!r}"
                )
        if not isinstance(self.settings, ControllerSettings):
            raise SweepError(
                f"case {self.case_id}: settings must be ControllerSettings, got {self.settings!r}"
            )
        object.__setattr__(self, "vary", check_vary(self.vary))
        check_draw(self.draw, self.level)
        # the walk's own checks (steps, controller name, control period), without a robot
        check_walk_options(self.steps, self.controller, self.settings, self.dt_control)

    @property
    def errors(self) -> ParameterErrors:
        """The relative errors of the true robot: ``level`` on the groups in ``vary``, else 0."""
        return ParameterErrors(**{group: self.level for group in self.vary})

    def true_parameters(self) -> RobotParameters:
        """The plant's parameters: Table I scaled by factors drawn from (errors, seed, draw)."""
        return draw_parameters(nominal_parameters(), self.errors, self.seed, self.draw)

    def walk_config(self, record: bool = False) -> WalkConfig:
        """The `WalkConfig` of this case (the controller keeps Table I's nominal parameters)."""
        return WalkConfig(
            steps=self.steps,
            controller=self.controller,
            settings=self.settings,
            true_params=self.true_parameters(),
            dt_control=self.dt_control,
            record=record,
        )

    def to_dict(self) -> dict[str, Any]:
        """The case as JSON-ready data (settings as a nested dict, vary as a list)."""
        data = dataclasses.asdict(self)
        data["vary"] = list(self.vary)
        return data
