"""One case of a sweep: a perturbed robot under one controller, as plain (picklable) data.

A case carries no robot and no model, only what defines it: the ``level`` that scales the
sweep's ``box`` of relative errors, how the true parameters are drawn in it (``draw``,
``symmetric``, ``mismatch``: `SweepCase.uncertainty`) and from which ``seed``, the controller
and its settings, the number of steps. The true parameters are drawn from them where the case
runs (`SweepCase.true_parameters`), so a worker on another machine needs nothing from the
process that made the case, and the same case gives the same robot everywhere.
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass, field
from typing import Any

from biped9.control.settings import ControllerSettings
from biped9.errors import ParameterError
from biped9.model.parameters import RobotParameters, nominal_parameters
from biped9.model.perturb import draw_factors, scale_parameters
from biped9.model.uncertainty import ParameterErrors, UncertaintyModel
from biped9.sim.config import WalkConfig
from biped9.sim.plants import check_plant
from biped9.sweep.errors import SweepError

#: The default box of a sweep: every group at the level, so a level is the relative error of
#: every mass, inertia, length and c.o.g. distance (pass the paper's box to make level 1 it).
EVERY_GROUP = ParameterErrors(mass=1.0, inertia=1.0, length=1.0, com=1.0)

#: The options added to a case after sweeps were first stored, with the value a sweep stored
#: before them stands for (filled in where an old manifest or row lacks them).
LEGACY_DEFAULTS: dict[str, Any] = {"stability": False, "basin_directions": 0, "plant": "ideal"}
#: The options each older version of a case's definition did not have yet, the newest version
#: first: before the MuJoCo plant, and before the stability columns
#: (`biped9.sweep.manifest.fingerprints`).
LEGACY_VERSIONS: tuple[tuple[str, ...], ...] = (
    ("plant",),
    ("plant", "stability", "basin_directions"),
)

#: Case ids name files, so they keep to these characters.
_CASE_ID = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")


def check_level(level: object) -> float:
    """A level (the factor a sweep's box is scaled by, >= 0) as a float.

    Raises:
        SweepError: unless it is a finite number >= 0.
    """
    if isinstance(level, bool) or not isinstance(level, int | float) or not math.isfinite(level):
        raise SweepError(f"level must be a finite number >= 0, got {level!r}")
    if level < 0:
        raise SweepError(f"level must be >= 0 (a relative error), got {level!r}")
    return float(level)


def check_box(box: object) -> None:
    """Raise `SweepError` unless ``box`` is `ParameterErrors`."""
    if not isinstance(box, ParameterErrors):
        raise SweepError(f"box must be ParameterErrors, got {box!r}")


def check_uncertainty(
    level: float, box: ParameterErrors, draw: str, symmetric: bool, mismatch: float
) -> UncertaintyModel:
    """The `UncertaintyModel` of a case at ``level``: the box scaled by the level.

    Raises:
        SweepError: for a box that is not `ParameterErrors`, or a draw, symmetry or mismatch
            that `UncertaintyModel` refuses at this level (e.g. "uniform" at level 2, where a
            factor 1 - e <= 0 would make a mass or length zero or negative), naming the level.
        UnknownNameError: for a draw not in `biped9.model.DRAWS`.
    """
    check_box(box)
    try:
        return UncertaintyModel(box.scaled(level), draw, symmetric, mismatch)
    except ParameterError as error:
        raise SweepError(f"level {level:g}: {error}") from None


def check_walk_options(
    steps: int, controller: str, settings: ControllerSettings, dt_control: float
) -> None:
    """Let `WalkConfig` check the options a case passes to the walk.

    Raises:
        ParameterError, UnknownNameError: as `WalkConfig` does (steps, controller, dt_control).
    """
    WalkConfig(steps=steps, controller=controller, settings=settings, dt_control=dt_control)


def check_stability_options(stability: object, basin_directions: object, plant: str) -> None:
    """A sweep's stability options: a bool, and a count >= 0 of basin directions that needs it.

    The analysis is the ideal plant's (its return map is built on the exact hybrid model), so
    it is refused on the MuJoCo plant.

    Raises:
        SweepError: naming the bad option.
    """
    if not isinstance(stability, bool):
        raise SweepError(f"stability must be True or False, got {stability!r}")
    if (
        isinstance(basin_directions, bool)
        or not isinstance(basin_directions, int)
        or basin_directions < 0
    ):
        raise SweepError(f"basin directions must be an integer >= 0, got {basin_directions!r}")
    if basin_directions and not stability:
        raise SweepError("a basin estimate needs the stability analysis (--stability)")
    if stability and plant != "ideal":
        raise SweepError(
            f"the stability analysis runs on the ideal plant only, not on {plant} (drop "
            "--stability, or sweep the ideal plant)"
        )


@dataclass(frozen=True, kw_only=True)
class CaseOptions:
    """The options of a sweep's walks, beside each case's level, controller and robot.

    `SweepSpec` holds them for all its cases and `SweepCase` for itself (with the spec's "auto"
    draw resolved at its level). They are keyword-only, and come after a case's or a spec's own
    fields in `to_dict`.

    Attributes:
        steps: steps to walk.
        settings: the controller's settings (gains and assumed bounds).
        draw: how the factors are drawn ("uniform", "log-uniform", "upper", "lower"; a spec also
            takes "auto", its default).
        box: the relative errors at level 1 (a group at 0 stays nominal; default `EVERY_GROUP`).
        symmetric: the left and right links share their factors (a robot built symmetric).
        mismatch: the largest relative left/right difference drawn on top (not scaled by the
            level; see `biped9.model.UncertaintyModel`).
        dt_control: control period [s].
        stability: also analyse the gait of a walk that is ok (`biped9.sweep.stability_columns`:
            the fixed point and multipliers, about 120 more steps walked).
        basin_directions: also estimate the basin along this many directions (0: not; needs
            ``stability``).
        plant: "ideal" or "mujoco" (`biped9.sim.plants`; the MuJoCo floor holds the support
            toe, its default stance).

    Raises:
        SweepError: for stability options that are not a bool and a count that needs it, or
            the stability analysis on another plant than the ideal one.
        UnknownNameError: for a plant not in `biped9.sim.plants.PLANTS`.
    """

    steps: int = 5
    settings: ControllerSettings = field(default_factory=ControllerSettings)
    draw: str = "uniform"
    box: ParameterErrors = EVERY_GROUP
    symmetric: bool = True
    mismatch: float = 0.0
    dt_control: float = 0.002
    stability: bool = False
    basin_directions: int = 0
    plant: str = "ideal"

    def __post_init__(self) -> None:
        check_plant(self.plant)
        check_stability_options(self.stability, self.basin_directions, self.plant)
        # (settings of another type are refused by the case's and the spec's own checks)
        unfiltered = (
            isinstance(self.settings, ControllerSettings) and not self.settings.contact_filter
        )
        if self.plant == "mujoco" and unfiltered:
            raise SweepError(
                "on the MuJoCo plant the held toe runs without the contact filter: "
                "--no-contact-filter changes nothing there"
            )

    def options(self) -> dict[str, Any]:
        """The `CaseOptions` fields by name (keyword arguments of a `SweepCase`)."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(CaseOptions)}

    def to_dict(self) -> dict[str, Any]:
        """As JSON-ready data (settings and box as nested dicts), the options last."""
        data = dataclasses.asdict(self)
        options = self.options()
        return {k: v for k, v in data.items() if k not in options} | {k: data[k] for k in options}


@dataclass(frozen=True)
class SweepCase(CaseOptions):
    """One closed-loop walk of a sweep, with its `CaseOptions` (keyword-only).

    Attributes:
        case_id: unique name within the sweep; it names the row's file, so letters, digits,
            ".", "_" and "-" only.
        level: the factor the box is scaled by (with the default box, the relative error of
            every group: 0.45 is 45 %).
        controller: a name in `biped9.control.CONTROLLER_NAMES`.
        sample: index of the robot drawn at this level (several controllers share it).
        seed: seed of the draw of the true parameters (`biped9.model.draw_factors`).

    Raises:
        SweepError, ParameterError, UnknownNameError: for an invalid field, naming it.
    """

    case_id: str
    level: float
    controller: str
    sample: int
    seed: int

    def __post_init__(self) -> None:
        super().__post_init__()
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
        uncertainty = check_uncertainty(
            self.level, self.box, self.draw, self.symmetric, self.mismatch
        )
        object.__setattr__(self, "mismatch", uncertainty.mismatch)
        # the walk's own checks (steps, controller name, control period), without a robot
        check_walk_options(self.steps, self.controller, self.settings, self.dt_control)

    @property
    def uncertainty(self) -> UncertaintyModel:
        """How the true robot is drawn: the box scaled by the level, the draw, the symmetry."""
        return UncertaintyModel(
            self.box.scaled(self.level), self.draw, self.symmetric, self.mismatch
        )

    def factors(self) -> dict[str, dict[str, float]]:
        """The factors of the true robot, per link and field (`biped9.model.draw_factors`)."""
        return draw_factors(self.uncertainty, self.seed)

    def true_parameters(self) -> RobotParameters:
        """The plant's parameters: Table I scaled by `factors`."""
        return scale_parameters(nominal_parameters(), self.factors())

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
