"""Perturbed robots: every link's mass, inertia, length and c.o.g. scaled by a relative amount.

The paper's uncertainty (Section 5) is a relative error per kind of parameter: em (mass),
eI (inertia), el (length) and ed (c.o.g. distance), 45 %, 45 %, 10 % and 20 %. The controller
keeps the nominal parameters; the plant gets "true" ones, drawn per link and per parameter in
the box [1 - e, 1 + e] x nominal, or set to a corner of it (the paper's second experiment has
the masses and inertias 200 % off: ``draw="upper"`` with em = eI = 2, i.e. x 3).

A perturbed robot is just other parameters: ``Robot(draw_parameters(...))`` has its own URDFs
and Pinocchio models. The heel's shape (its angles) is not perturbed; its c.o.g. keeps its
direction from M and moves with d (see `biped9.model.foot`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping

import numpy as np

from biped9.errors import ParameterError, UnknownNameError
from biped9.model.parameters import (
    LINK_FIELDS,
    LINK_NAMES,
    RobotParameters,
    heel_com_from_heel_point,
    validate,
)

#: How `draw_factors` draws a factor from a relative error e.
DRAWS = ("uniform", "log-uniform", "upper", "lower")

#: Factors per link and field, e.g. ``{"left_shin": {"mass": 1.2}}``; absent entries are 1.
Factors = Mapping[str, Mapping[str, float]]


@dataclasses.dataclass(frozen=True)
class ParameterErrors:
    """Relative parameter errors (fractions, >= 0): the paper's em, eI, el, ed.

    Attributes:
        mass: em, relative error of every link mass (0.45 is 45 %).
        inertia: eI, relative error of every moment of inertia.
        length: el, relative error of every link length.
        com: ed, relative error of every c.o.g. distance d.

    Raises:
        ParameterError: for a negative or non-finite error, naming the field.
    """

    mass: float = 0.0
    inertia: float = 0.0
    length: float = 0.0
    com: float = 0.0

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if (
                isinstance(value, bool)
                or not isinstance(value, int | float)
                or not math.isfinite(value)
                or value < 0.0
            ):
                raise ParameterError(
                    f"parameter errors, field {f.name!r}: expected a finite fraction >= 0, "
                    f"got {value!r}"
                )
            object.__setattr__(self, f.name, float(value))

    def of(self, field: str) -> float:
        """The relative error of link field ``field`` ("mass", "inertia", "length", "com")."""
        if field not in LINK_FIELDS:
            raise UnknownNameError("field", field, LINK_FIELDS)
        return float(getattr(self, field))


#: The paper's bounds (Section 5): em = eI = 45 %, el = 10 %, ed = 20 %.
PAPER_ERRORS = ParameterErrors(mass=0.45, inertia=0.45, length=0.10, com=0.20)


def scale_parameters(params: RobotParameters, factors: Factors) -> RobotParameters:
    """``params`` with each link's fields multiplied by ``factors[link][field]``.

    Args:
        params: the robot (nominal or not).
        factors: per link name, per field ("mass", "inertia", "length", "com"), a factor > 0;
            links and fields not given keep their value.

    Returns:
        validated new parameters (the input is not changed). The heel's d' is updated so the
        heel's c.o.g. keeps its direction from M, which `save_parameters` relies on.

    Raises:
        ParameterError: for an unknown link or field, a non-finite or non-positive factor, or a
            result that is not physical.
    """
    links = dict(params.links)
    for name, by_field in factors.items():
        if name not in LINK_NAMES:
            raise ParameterError(
                f"factors: unknown link {name!r}; links are: {', '.join(LINK_NAMES)}"
            )
        if not isinstance(by_field, Mapping):
            raise ParameterError(
                f"factors, link {name!r}: expected a mapping of field to factor, got {by_field!r}"
            )
        changes = {}
        for field, factor in by_field.items():
            where = f"factors, link {name!r}, field {field!r}"
            if field not in LINK_FIELDS:
                raise ParameterError(
                    f"{where}: unknown field; fields are: {', '.join(LINK_FIELDS)}"
                )
            if isinstance(factor, bool) or not isinstance(factor, int | float):
                raise ParameterError(f"{where}: expected a number, got {factor!r}")
            if not math.isfinite(factor) or factor <= 0.0:
                raise ParameterError(f"{where}: expected a finite factor > 0, got {factor!r}")
            changes[field] = float(getattr(links[name], field) * factor)
        links[name] = dataclasses.replace(links[name], **changes)
    heel = dataclasses.replace(
        params.heel, com_from_heel_point=heel_com_from_heel_point(params.heel, links["left_heel"])
    )
    return validate(dataclasses.replace(params, links=links, heel=heel))


def draw_factors(
    errors: ParameterErrors, seed: int | None, draw: str = "uniform"
) -> dict[str, dict[str, float]]:
    """Factors for every link and field, from the relative ``errors``.

    Args:
        errors: the relative errors e per field.
        seed: seed of ``numpy.random.default_rng`` (used by the random draws only). The draws
            are taken as one (9, 4) array, links in `LINK_NAMES` order by rows, fields in
            `LINK_FIELDS` order by columns, so a seed gives the same robot on every machine.
        draw: "uniform": each factor uniform in [1 - e, 1 + e] (the paper's box; needs e < 1);
            "log-uniform": each factor in [1/(1 + e), 1 + e], uniform in log, so it stays > 0 for
            any e (use it for sweeps to e >= 1: at e = 2 a factor lies in [1/3, 3]);
            "upper": every factor 1 + e; "lower": every factor 1 - e (needs e < 1).

    Returns:
        factors[link][field] for `scale_parameters`.

    Raises:
        UnknownNameError: for an unknown ``draw``.
        ParameterError: for "uniform" or "lower" with an e >= 1, which would make a mass,
            inertia, length or c.o.g. distance <= 0.
    """
    if draw not in DRAWS:
        raise UnknownNameError("draw", draw, DRAWS)
    e = np.array([errors.of(f) for f in LINK_FIELDS])
    if draw in ("uniform", "lower"):
        # every field (mass, inertia, length, c.o.g. distance) must stay > 0
        for field, value in zip(LINK_FIELDS, e, strict=True):
            if value >= 1.0:
                raise ParameterError(
                    f"parameter errors, field {field!r}: draw {draw!r} at e = {value:g} makes "
                    f"{field} 1 - e = {1.0 - value:g} times nominal, not > 0; use "
                    "draw='log-uniform' or 'upper' for e >= 1"
                )
    shape = (len(LINK_NAMES), len(LINK_FIELDS))
    if draw == "uniform":
        table = 1.0 + e * np.random.default_rng(seed).uniform(-1.0, 1.0, size=shape)
    elif draw == "log-uniform":
        log_e = np.log1p(e)
        table = np.exp(log_e * np.random.default_rng(seed).uniform(-1.0, 1.0, size=shape))
    elif draw == "upper":
        table = np.broadcast_to(1.0 + e, shape)
    else:
        table = np.broadcast_to(1.0 - e, shape)
    return {
        name: {f: float(table[i, k]) for k, f in enumerate(LINK_FIELDS)}
        for i, name in enumerate(LINK_NAMES)
    }


def draw_parameters(
    params: RobotParameters, errors: ParameterErrors, seed: int | None, draw: str = "uniform"
) -> RobotParameters:
    """A perturbed robot: ``params`` scaled by `draw_factors` (errors, seed, draw).

    Example:
        >>> from biped9.model import Robot, nominal_parameters
        >>> true = draw_parameters(nominal_parameters(), PAPER_ERRORS, seed=7)
        >>> plant = Robot(true)  # its own URDFs and Pinocchio models

    Raises:
        UnknownNameError: for an unknown ``draw``.
        ParameterError: see `draw_factors`.
    """
    return scale_parameters(params, draw_factors(errors, seed, draw))
