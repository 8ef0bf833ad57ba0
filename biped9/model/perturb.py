"""Perturbed robots: every link's mass, inertia, length and c.o.g. scaled by a factor.

The paper's uncertainty (Section 5) is a relative error per kind of parameter: em (mass),
eI (inertia), el (length) and ed (c.o.g. distance), 45 %, 45 %, 10 % and 20 %
(`biped9.model.PAPER_ERRORS`). The controller keeps the nominal parameters; the plant gets
"true" ones, drawn from an `UncertaintyModel` (the box, how factors are drawn in it, symmetric
or not, the left/right mismatch) and a seed, or set to a corner of the box (the paper's second
experiment has the masses and inertias 200 % off: ``draw="upper"`` with em = eI = 2, i.e. x 3).

A perturbed robot is just other parameters: ``Robot(draw_parameters(...))`` has its own URDFs
and Pinocchio models. The heel's shape (its angles) is not perturbed; its c.o.g. keeps its
direction from M and moves with d (see `biped9.model.foot`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping

import numpy as np

from biped9.errors import ParameterError
from biped9.model.parameters import (
    LEG_SEGMENTS,
    LINK_FIELDS,
    LINK_NAMES,
    RobotParameters,
    heel_com_from_heel_point,
    validate,
)
from biped9.model.uncertainty import UncertaintyModel

#: Factors per link and field, e.g. ``{"left_shin": {"mass": 1.2}}``; absent entries are 1.
Factors = Mapping[str, Mapping[str, float]]

#: The links a symmetric draw draws (the right ones copy their left counterparts): the left
#: half of `LINK_NAMES`, in its order.
SYMMETRIC_LINKS = tuple(name for name in LINK_NAMES if not name.startswith("right_"))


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


def _row(values: np.ndarray) -> dict[str, float]:
    """One link's factors, (4,) in `LINK_FIELDS` order, as a dict by field."""
    return {f: float(v) for f, v in zip(LINK_FIELDS, values, strict=True)}


def draw_factors(model: UncertaintyModel, seed: int | None) -> dict[str, dict[str, float]]:
    """Factors for every link and field, drawn from ``model`` with ``seed``.

    The random numbers a seed gives: ``rng = numpy.random.default_rng(seed)`` draws, in order,

    1. for a "uniform" or "log-uniform" draw, one array w of shape (links, 4), uniform in
       [-1, 1): its rows are the links drawn, in `LINK_NAMES` order (all nine; or, for a
       symmetric draw, `SYMMETRIC_LINKS`: left toe, heel, shin, thigh, trunk), its columns the
       fields in `LINK_FIELDS` order (inertia, mass, com, length). A factor is 1 + e w
       ("uniform") or (1 + e)^w ("log-uniform"). "upper" and "lower" draw nothing;
    2. with a mismatch (symmetric draws only), one array v of shape (4, 4), uniform in
       [-1, 1): rows the pairs in `LEG_SEGMENTS` order (toe, heel, shin, thigh), columns the
       fields. With u = mismatch v, the left link's factor is f (1 + u/2) and the right one's
       f (1 - u/2), f the pair's factor from step 1.

    So a seed gives the same robot on every machine, and a symmetric robot's left side and
    trunk (without a mismatch) are those of the independent draw with the same seed: w's first
    five rows.

    Args:
        model: the uncertainty model (box, draw, symmetric, mismatch).
        seed: seed of ``numpy.random.default_rng`` (None: fresh entropy).

    Returns:
        factors[link][field] for `scale_parameters`, links in `LINK_NAMES` order, fields in
        `LINK_FIELDS` order.
    """
    rng = np.random.default_rng(seed)
    e = np.array([model.errors.of(f) for f in LINK_FIELDS])
    drawn = SYMMETRIC_LINKS if model.symmetric else LINK_NAMES
    shape = (len(drawn), len(LINK_FIELDS))
    if model.draw == "uniform":
        table = 1.0 + e * rng.uniform(-1.0, 1.0, size=shape)
    elif model.draw == "log-uniform":
        table = np.exp(np.log1p(e) * rng.uniform(-1.0, 1.0, size=shape))
    elif model.draw == "upper":
        table = np.broadcast_to(1.0 + e, shape)
    else:
        table = np.broadcast_to(1.0 - e, shape)
    factors = {name: _row(row) for name, row in zip(drawn, table, strict=True)}
    if model.symmetric:
        pairs = (len(LEG_SEGMENTS), len(LINK_FIELDS))
        # without a mismatch both sides take the pair's factors, and no number is drawn
        split = (
            model.mismatch * rng.uniform(-1.0, 1.0, size=pairs)
            if model.mismatch
            else np.zeros(pairs)
        )
        for segment, u_pair in zip(LEG_SEGMENTS, split, strict=True):
            pair = np.array(list(factors[f"left_{segment}"].values()))
            factors[f"left_{segment}"] = _row(pair * (1.0 + u_pair / 2.0))
            factors[f"right_{segment}"] = _row(pair * (1.0 - u_pair / 2.0))
    return {name: factors[name] for name in LINK_NAMES}


def draw_parameters(
    params: RobotParameters, model: UncertaintyModel, seed: int | None
) -> RobotParameters:
    """A perturbed robot: ``params`` scaled by `draw_factors` (model, seed).

    Example:
        >>> from biped9.model import PAPER_ERRORS, Robot, UncertaintyModel, nominal_parameters
        >>> true = draw_parameters(nominal_parameters(), UncertaintyModel(PAPER_ERRORS), seed=7)
        >>> plant = Robot(true)  # its own URDFs and Pinocchio models

    Raises:
        ParameterError: for a result that is not physical (see `scale_parameters`).
    """
    return scale_parameters(params, draw_factors(model, seed))
