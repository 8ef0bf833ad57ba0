"""A sweep's grid: levels x controllers x samples, and the cases it expands to.

Seeds: sample ``k`` of a sweep seeded ``s`` draws its robot with the seed
``SeedSequence([s, k])`` gives, at every level and for every controller. So the controllers
meet the same robots (a paired comparison), and across levels sample ``k`` keeps the same
direction in parameter space, scaled by the level (common random numbers: the curves over the
levels are smoother than with independent robots).

Levels: a level scales the sweep's ``box`` of relative errors (mass, inertia, length, c.o.g.).
With the default box, `EVERY_GROUP`, a level is the relative error of every group; with the
paper's box (`biped9.model.PAPER_ERRORS`), level 1 is the paper's 45/45/10/20 %.

Draws: "auto" is uniform in [1 - e, 1 + e] (the paper's box) while every error e of the level
is below 1, and log-uniform in [1/(1 + e), 1 + e] from there on, where the box would reach zero
or negative masses and lengths. The log-uniform factor is symmetric in ratio (x 3 and / 3 are
as likely at e = 2), stays physical at any level, and is recorded per row (column ``draw``).
The robots are built symmetric (the left and right links share their factors) unless
``symmetric`` is False; ``mismatch`` then adds a left/right difference, the same at every level
(`biped9.model.UncertaintyModel`).

A level where every seed gives the same robot (level 0, or the deterministic draws "upper" and
"lower", without a mismatch) runs one case per controller (sample 0) instead of ``samples``
identical ones.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from biped9.control.registry import CONTROLLER_NAMES
from biped9.control.settings import ControllerSettings
from biped9.errors import ParameterError, UnknownNameError
from biped9.model.uncertainty import ParameterErrors, UncertaintyModel
from biped9.sweep.case import (
    LEGACY_DEFAULTS,
    CaseOptions,
    SweepCase,
    check_box,
    check_level,
    check_uncertainty,
    check_walk_options,
)
from biped9.sweep.errors import SweepError

#: Draw choices of a sweep: the draws of `biped9.model.DRAWS`, and "auto".
SWEEP_DRAWS = ("auto", "uniform", "log-uniform", "upper", "lower")


def sample_seed(seed: int, sample: int) -> int:
    """The seed of sample ``sample`` of a sweep seeded ``seed`` (a 32-bit integer)."""
    return int(np.random.SeedSequence([seed, sample]).generate_state(1)[0])


def resolve_draw(draw: str, errors: ParameterErrors) -> str:
    """The draw used for a level's ``errors``: "auto" resolves to "uniform" or "log-uniform".

    "auto" is "uniform" while every error is below 1 and "log-uniform" from there on; the other
    draws are themselves.

    Raises:
        UnknownNameError: for a draw not in `SWEEP_DRAWS`.
    """
    if draw not in SWEEP_DRAWS:
        raise UnknownNameError("draw", draw, SWEEP_DRAWS)
    if draw == "auto":
        return "log-uniform" if errors.largest >= 1.0 else "uniform"
    return draw


def level_label(level: float) -> str:
    """The level as it appears in case ids and tables: 0.45 -> "0.45", 2.0 -> "2"."""
    return format(level, "g")


@dataclass(frozen=True)
class SweepSpec(CaseOptions):
    """The definition of a sweep; `cases` expands it, the manifest records `to_dict`.

    The `CaseOptions` (keyword-only) are every case's, with the draw "auto" by default.

    Attributes:
        levels: the factors the box is scaled by (>= 0), e.g. (0, 0.2, 0.45, 1, 2).
        controllers: controller names (`CONTROLLER_NAMES`).
        samples: robots drawn per level (one at level 0 or with a deterministic draw).
        seed: the sweep's seed (see `sample_seed`).
        draw: one of `SWEEP_DRAWS` (default "auto").

    Raises:
        SweepError, UnknownNameError: for an invalid field, naming it and the valid choices.
    """

    levels: tuple[float, ...] = (0.0, 0.2, 0.45, 1.0, 2.0)
    controllers: tuple[str, ...] = ("smc", "computed-torque", "pd")
    samples: int = 10
    seed: int = 0
    draw: str = field(default="auto", kw_only=True)

    def __post_init__(self) -> None:
        super().__post_init__()
        levels = tuple(check_level(level) for level in self.levels)
        if not levels:
            raise SweepError("levels: expected at least one level, got none")
        labels = [level_label(level) for level in levels]
        if len(set(labels)) != len(labels):
            raise SweepError(f"levels: a level is repeated in {', '.join(labels)}")
        object.__setattr__(self, "levels", levels)
        controllers = tuple(self.controllers)
        if not controllers:
            raise SweepError("controllers: expected at least one controller, got none")
        for name in controllers:
            if name not in CONTROLLER_NAMES:
                raise UnknownNameError("controller", name, CONTROLLER_NAMES)
        if len(set(controllers)) != len(controllers):
            raise SweepError(f"controllers: a controller is repeated in {', '.join(controllers)}")
        object.__setattr__(self, "controllers", controllers)
        for name, low in (("samples", 1), ("seed", 0)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < low:
                raise SweepError(f"{name} must be an integer >= {low}, got {value!r}")
        check_box(self.box)
        for level in levels:
            self.uncertainty_at(level)
        check_walk_options(self.steps, controllers[0], self.settings, self.dt_control)

    def uncertainty_at(self, level: float) -> UncertaintyModel:
        """How the robots of ``level`` are drawn (the box scaled by it, the resolved draw).

        Raises:
            SweepError, UnknownNameError: for a draw, box or mismatch refused at ``level``.
        """
        draw = resolve_draw(self.draw, self.box.scaled(level))
        return check_uncertainty(level, self.box, draw, self.symmetric, self.mismatch)

    def samples_at(self, level: float) -> int:
        """How many robots are drawn at ``level`` (1 where every seed gives the same robot)."""
        return self.samples if self.uncertainty_at(level).depends_on_seed else 1

    def cases(self) -> tuple[SweepCase, ...]:
        """The cases, level by level, sample by sample, controller by controller.

        Case ids read ``e<level>-<controller>-<sample>``, e.g. ``e0.45-smc-0003``.
        """
        cases = []
        for level in self.levels:
            # the level's draw, "auto" resolved (typed: mypy 2.5 does not join the values' types)
            options: dict[str, Any] = {**self.options(), "draw": self.uncertainty_at(level).draw}
            for sample in range(self.samples_at(level)):
                seed = sample_seed(self.seed, sample)
                for controller in self.controllers:
                    cases.append(
                        SweepCase(
                            case_id=f"e{level_label(level)}-{controller}-{sample:04d}",
                            level=level,
                            controller=controller,
                            sample=sample,
                            seed=seed,
                            **options,
                        )
                    )
        return tuple(cases)

    def to_dict(self) -> dict[str, Any]:
        """The definition as JSON-ready data (what the manifest records and compares)."""
        data = super().to_dict()
        for name in ("levels", "controllers"):
            data[name] = list(data[name])
        return data

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> SweepSpec:
        """The spec of `to_dict`'s data (a sweep's manifest).

        Raises:
            SweepError: for data that is not a sweep definition.
        """
        try:
            return cls(
                levels=tuple(data["levels"]),
                controllers=tuple(data["controllers"]),
                samples=data["samples"],
                seed=data["seed"],
                steps=data["steps"],
                settings=ControllerSettings.from_dict(data["settings"]),
                draw=data["draw"],
                box=ParameterErrors(**data["box"]),
                symmetric=data["symmetric"],
                mismatch=data["mismatch"],
                dt_control=data["dt_control"],
                # options a sweep stored before them lacks
                **{name: data.get(name, value) for name, value in LEGACY_DEFAULTS.items()},
            )
        except (KeyError, TypeError, ParameterError) as error:
            raise SweepError(f"not a sweep definition: {error}") from None
