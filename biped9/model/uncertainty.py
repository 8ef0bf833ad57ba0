"""The parameter-error box (the paper's em, eI, el, ed) and the uncertainty model a user states.

The paper (Sections 4 and 5) bounds every link's parameters by relative errors of the estimate:

    |m_i - m^_i| <= em m^_i,  |I_i - I^_i| <= eI I^_i,  |l_i - l^_i| <= el l^_i,
    |d_i - d^_i| <= ed d^_i,

with em = eI = 45 %, el = 10 %, ed = 20 % (`PAPER_ERRORS`). One `ParameterErrors` value is that
box, whichever side uses it: the sliding-mode controller computes its gain K from the box it
assumes (eq. 18, `biped9.control.ModelErrorBound`), and the plant is drawn from a box
(`biped9.model.draw_parameters`).

A drawn robot needs more than the box: how a factor is drawn in it, whether the left and right
links share their factors, and how much they may differ. `UncertaintyModel` states all of it;
with a seed it fixes one robot.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from biped9.errors import ParameterError, UnknownNameError
from biped9.model.parameters import LINK_FIELDS

#: How a factor is drawn from a relative error e (see `UncertaintyModel`).
DRAWS = ("uniform", "log-uniform", "upper", "lower")


def _fraction(value: object, where: str) -> float:
    """``value`` as a float, or `ParameterError` unless it is a finite number >= 0."""
    if (
        isinstance(value, bool)
        or not isinstance(value, int | float)
        or not math.isfinite(value)
        or value < 0.0
    ):
        raise ParameterError(f"{where}: expected a finite fraction >= 0, got {value!r}")
    return float(value)


@dataclasses.dataclass(frozen=True)
class ParameterErrors:
    """Relative parameter errors, fractions >= 0: the paper's em, eI, el, ed (Section 4).

    The fields are in the paper's order, which is also the order of ``--errors M,I,L,C``.

    Attributes:
        mass: em, of every link mass (0.45 is 45 %).
        inertia: eI, of every link's rotational inertia about its c.o.g.
        length: el, of every joint-to-joint vector (link length).
        com: ed, of every joint-to-c.o.g. distance d_i.

    Raises:
        ParameterError: for a negative, non-finite or non-numeric error, naming the field.
    """

    mass: float = 0.0
    inertia: float = 0.0
    length: float = 0.0
    com: float = 0.0

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            where = f"parameter errors, field {f.name!r}"
            object.__setattr__(self, f.name, _fraction(getattr(self, f.name), where))

    def of(self, field: str) -> float:
        """The relative error of link field ``field`` (one of `LINK_FIELDS`).

        Raises:
            UnknownNameError: for a field that is not one of `LINK_FIELDS`.
        """
        if field not in LINK_FIELDS:
            raise UnknownNameError("field", field, LINK_FIELDS)
        return float(getattr(self, field))

    def scaled(self, level: float) -> ParameterErrors:
        """Every error times ``level`` (a sweep's level scales its box).

        Raises:
            ParameterError: for a negative or non-finite level.
        """
        level = _fraction(level, "level")
        return ParameterErrors(*(level * getattr(self, f.name) for f in dataclasses.fields(self)))

    @property
    def largest(self) -> float:
        """The largest of the four errors."""
        return max(self.mass, self.inertia, self.length, self.com)


#: The paper's box (Section 5): em = eI = 45 %, el = 10 %, ed = 20 %.
PAPER_ERRORS = ParameterErrors(mass=0.45, inertia=0.45, length=0.10, com=0.20)


@dataclasses.dataclass(frozen=True)
class UncertaintyModel:
    """How a true robot is drawn around the nominal one; a seed then fixes the robot.

    Every link's mass, inertia, length and c.o.g. distance is the nominal one times a factor:

    - ``draw`` "uniform": the factor is uniform in [1 - e, 1 + e], the paper's box (needs e < 1);
      "log-uniform": in [1/(1 + e), 1 + e], uniform in log, so it stays > 0 at any e (at e = 2
      it lies in [1/3, 3]); "upper": 1 + e; "lower": 1 - e (needs e < 1).
    - ``symmetric`` (default): the left and right toe, heel, shin and thigh share one factor per
      field, so the robot is built symmetric; the trunk has its own. Otherwise each of the nine
      links is drawn on its own, and in the paper's box the legs of one robot differ in length
      by 4 cm in the median, up to 16 cm (14 cm at seed 0; 1000 seeds, docs/sweeps.md): a
      different robot, not an uncertain one.
    - ``mismatch`` e_lr (symmetric draws only): then each pair is split, left = f (1 + u/2),
      right = f (1 - u/2) with f the pair's factor and u uniform in [-e_lr, e_lr], per pair and
      field. So a link and its counterpart differ by at most e_lr relative to their mean,
      |left - right| / ((left + right) / 2) = |u| <= e_lr, and the pair's mean stays f, in the
      box. Each link may leave the box by the factor 1 +- e_lr/2.

    Attributes:
        errors: the box, per field.
        draw: one of `DRAWS`.
        symmetric: one draw per left/right pair of links (True) or per link (False).
        mismatch: the largest relative left/right difference e_lr, in [0, 2).

    Raises:
        ParameterError: for errors that are not `ParameterErrors`, "uniform" or "lower" with an
            e >= 1 (a factor <= 0), a mismatch outside [0, 2), or a mismatch with an
            independent draw.
        UnknownNameError: for a draw not in `DRAWS`.
    """

    errors: ParameterErrors
    draw: str = "uniform"
    symmetric: bool = True
    mismatch: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.errors, ParameterErrors):
            raise ParameterError(f"errors must be ParameterErrors, got {self.errors!r}")
        if self.draw not in DRAWS:
            raise UnknownNameError("draw", self.draw, DRAWS)
        if self.draw in ("uniform", "lower"):
            # every field (mass, inertia, length, c.o.g. distance) must stay > 0
            for field in LINK_FIELDS:
                e = self.errors.of(field)
                if e >= 1.0:
                    raise ParameterError(
                        f"parameter errors, field {field!r}: draw {self.draw!r} at e = {e:g} "
                        f"makes {field} 1 - e = {1.0 - e:g} times nominal, not > 0; use "
                        "draw 'log-uniform' or 'upper' for e >= 1"
                    )
        if not isinstance(self.symmetric, bool):
            raise ParameterError(f"symmetric must be True or False, got {self.symmetric!r}")
        mismatch = _fraction(self.mismatch, "mismatch")
        if mismatch >= 2.0:
            raise ParameterError(
                f"mismatch: expected a fraction < 2 (a right link 1 - e/2 times its pair's "
                f"factor must stay > 0), got {self.mismatch!r}"
            )
        if mismatch > 0.0 and not self.symmetric:
            raise ParameterError(
                "mismatch: needs a symmetric draw (an independent draw of every link already "
                f"makes the legs differ), got mismatch {self.mismatch!r} with symmetric=False"
            )
        object.__setattr__(self, "mismatch", mismatch)

    @property
    def depends_on_seed(self) -> bool:
        """Whether seeds give different robots (a random draw in a nonzero box, or a mismatch)."""
        random_draw = self.draw in ("uniform", "log-uniform") and self.errors.largest > 0.0
        return random_draw or self.mismatch > 0.0

    def to_dict(self) -> dict[str, Any]:
        """The model as JSON-ready data (what a run records)."""
        return dataclasses.asdict(self)
