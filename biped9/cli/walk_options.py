"""Options shared by ``biped9 walk``, ``reproduce`` and ``sweep``: the controller and the plant.

A box of relative errors is one option of four comma-separated fractions in the paper's order,
mass, inertia, length, c.o.g. distance (em, eI, el, ed), or the word ``paper`` for its
45/45/10/20 %: ``--assumed-errors`` (the controller's), ``--errors`` (the true robot's) and
``biped9 sweep --box`` all read it with `parse_errors`.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path
from typing import Any

from biped9.control.registry import CONTROLLER_NAMES
from biped9.control.settings import ControllerSettings
from biped9.errors import ParameterError
from biped9.hybrid.impact import IMPACT_MODES
from biped9.model.parameters import RobotParameters, load_parameters
from biped9.model.perturb import draw_factors, scale_parameters
from biped9.model.uncertainty import DRAWS, PAPER_ERRORS, ParameterErrors, UncertaintyModel
from biped9.sim.config import CONTACT_MODES, KICK_TRIGGERS
from biped9.sim.plants import PLANTS

#: The fields of `ParameterErrors`, in the order an errors option lists them.
ERROR_FIELDS = tuple(f.name for f in dataclasses.fields(ParameterErrors))
#: What an errors option looks like, for --help and messages.
ERRORS_METAVAR = "M,I,L,C"


def errors_text(errors: ParameterErrors) -> str:
    """``errors`` as an errors option reads it: "0.45,0.45,0.1,0.2"."""
    return ",".join(format(getattr(errors, name), "g") for name in ERROR_FIELDS)


def parse_errors(option: str, text: str) -> ParameterErrors:
    """The box an errors option states: "paper", or four fractions mass,inertia,length,com.

    Raises:
        ParameterError: one line naming the option, for a wrong count, a non-number, or an
            error that is negative or not finite.
    """
    if text.strip() == "paper":
        return PAPER_ERRORS
    parts = [part.strip() for part in text.split(",")]
    if len(parts) != len(ERROR_FIELDS):
        raise ParameterError(
            f"{option}: expected 4 fractions mass,inertia,length,com (e.g. "
            f"{errors_text(PAPER_ERRORS)}) or 'paper', got {len(parts)} in {text!r}"
        )
    values = {}
    for name, part in zip(ERROR_FIELDS, parts, strict=True):
        try:
            value = float(part)
        except ValueError:
            raise ParameterError(
                f"{option}: {name} error: expected a number, got {part!r}"
            ) from None
        values[name] = value
    try:
        return ParameterErrors(**values)
    except ParameterError as error:  # negative or not finite: say which option
        raise ParameterError(f"{option}: {error}") from None


def parse_fraction(option: str, text: str) -> float:
    """A fraction option (``--mismatch``) as a float.

    Raises:
        ParameterError: one line naming the option, for a non-number.
    """
    try:
        return float(text)
    except ValueError:
        raise ParameterError(f"{option}: expected a number, got {text!r}") from None


def add_controller_options(parser: argparse.ArgumentParser) -> None:
    """--lambda, --phi, --eta, --assumed-errors, --dt-control."""
    defaults = ControllerSettings()
    group = parser.add_argument_group("controller")
    group.add_argument(
        "--lambda",
        dest="lambda_",
        metavar="LAMBDA",
        type=float,
        default=defaults.lambda_,
        help=f"control bandwidth lambda [rad/s] (eq. 10; default {defaults.lambda_})",
    )
    group.add_argument(
        "--phi",
        default=None,
        help="boundary-layer thickness Phi [rad/s] (eq. 21; default: the controller's)",
    )
    group.add_argument(
        "--eta",
        type=float,
        default=defaults.eta,
        help=f"sliding margin eta [N m] (eq. 18; default {defaults.eta})",
    )
    group.add_argument(
        "--assumed-errors",
        default="paper",
        metavar=ERRORS_METAVAR,
        help="the relative mass, inertia, length and c.o.g. errors the sliding-mode gain K "
        f"assumes (eq. 18), or 'paper' (default: {errors_text(defaults.bounds)})",
    )
    group.add_argument(
        "--dt-control", type=float, default=0.002, help="control period [s] (default 0.002)"
    )
    group.add_argument(
        "--no-contact-filter",
        dest="contact_filter",
        action="store_false",
        help="the controller as the paper writes it: no move of its torques to a ground "
        "reaction the support sole can give (default: filtered, biped9.control.contact_filter)",
    )


def controller_settings(args: argparse.Namespace) -> ControllerSettings:
    """The `ControllerSettings` of the parsed options.

    Raises:
        ParameterError: for a bad gain or --assumed-errors.
    """
    bounds = parse_errors("--assumed-errors", args.assumed_errors)
    fields: dict[str, Any] = {
        "lambda_": args.lambda_,
        "eta": args.eta,
        "bounds": bounds,
        "contact_filter": args.contact_filter,
    }
    if args.phi is not None:
        fields["phi"] = _phi(args.phi)
    return ControllerSettings(**fields)


def _phi(text: str) -> float | str:
    try:
        return float(text)
    except ValueError:
        return text


#: The options that draw the true robot, which --true-params replaces.
_DRAW_OPTIONS = ("errors", "draw", "independent_links", "mismatch", "seed")


def add_plant_options(parser: argparse.ArgumentParser) -> None:
    """The true robot's options: a draw (--errors, --draw, ..., --seed) or --true-params."""
    group = parser.add_argument_group(
        "true robot (the plant)", "drawn from the errors, or read with --true-params (not both)"
    )
    group.add_argument(
        "--errors",
        default=None,
        metavar=ERRORS_METAVAR,
        help="relative mass, inertia, length and c.o.g. errors of the true robot, fractions, "
        f"e.g. {errors_text(PAPER_ERRORS)} or 'paper' (default 0,0,0,0: the nominal robot)",
    )
    group.add_argument(
        "--draw",
        choices=DRAWS,
        default=None,
        help="how the true parameters are drawn from the errors (default: uniform in [1-e, 1+e])",
    )
    group.add_argument(
        "--independent-links",
        action="store_const",
        const=True,
        default=None,
        help="draw each of the nine links on its own, so the legs differ (default: the left "
        "and right links share one draw, a robot built symmetric)",
    )
    group.add_argument(
        "--mismatch",
        default=None,
        metavar="E",
        help="largest relative difference |left - right| / their mean between a left link and "
        "its right counterpart, drawn around the symmetric robot (fraction, default 0)",
    )
    group.add_argument("--seed", type=int, default=None, help="seed of the draw (default 0)")
    group.add_argument(
        "--true-params",
        type=Path,
        default=None,
        metavar="FILE",
        help="TOML file of the true robot (instead of the errors)",
    )


def check_seed(seed: int) -> int:
    """A seed of a draw, which numpy wants >= 0.

    Raises:
        ParameterError: for a negative seed.
    """
    if seed < 0:
        raise ParameterError(f"--seed must be an integer >= 0, got {seed}")
    return seed


def uncertainty_model(args: argparse.Namespace) -> UncertaintyModel:
    """The `UncertaintyModel` of --errors, --draw, --independent-links and --mismatch.

    Raises:
        ParameterError: one line naming the bad option or value.
    """
    return UncertaintyModel(
        errors=parse_errors("--errors", args.errors or "0,0,0,0"),
        draw=args.draw or "uniform",
        symmetric=not args.independent_links,
        mismatch=parse_fraction("--mismatch", args.mismatch or "0"),
    )


def true_robot(
    args: argparse.Namespace, nominal: RobotParameters
) -> tuple[RobotParameters, dict[str, Any]]:
    """The plant's parameters from the options, and the record of where they came from.

    Returns:
        (the parameters, the record): ``{"true_params": FILE}`` for --true-params, otherwise the
        uncertainty model (``errors``, ``draw``, ``symmetric``, ``mismatch``), the ``seed`` and
        the drawn ``factors`` per link and field.

    Raises:
        ParameterError: for --true-params together with an option of the draw, a negative
            seed, a bad option, or a file that cannot be read.
    """
    given = [
        f"--{name.replace('_', '-')}" for name in _DRAW_OPTIONS if getattr(args, name) is not None
    ]
    if args.true_params is not None:
        if given:
            raise ParameterError(
                f"--true-params gives the true robot, so {', '.join(given)} would be ignored; "
                "give either the file or the errors of a draw"
            )
        return load_parameters(args.true_params), {"true_params": str(args.true_params)}
    seed = check_seed(0 if args.seed is None else args.seed)
    model = uncertainty_model(args)
    factors = draw_factors(model, seed)
    record = {**model.to_dict(), "seed": seed, "factors": factors}
    return scale_parameters(nominal, factors), record


def add_floor_options(parser: argparse.ArgumentParser, stance: bool = True) -> None:
    """--plant and, with ``stance``, --stance (how MuJoCo's floor holds the support toe)."""
    from biped9.mujoco.mjcf import STANCES

    group = parser.add_argument_group("plant")
    group.add_argument(
        "--plant",
        choices=PLANTS,
        default="ideal",
        help="the plant: biped9's exact hybrid model (ideal, default) or MuJoCo's contact "
        "floor with the support toe held where it lands (mujoco: needs the mujoco extra)",
    )
    if stance:
        group.add_argument(
            "--stance",
            choices=STANCES,
            default="held",
            help="on the MuJoCo plant: the support toe welded where it lands, as the ideal "
            "plant's fixed base (held, default), or resting on the floor's contacts only (free)",
        )


def add_common_walk_options(parser: argparse.ArgumentParser) -> None:
    """--controller and --steps."""
    parser.add_argument(
        "--controller", choices=CONTROLLER_NAMES, default="smc", help="controller (default smc)"
    )


def add_contact_options(parser: argparse.ArgumentParser) -> None:
    """--impact, --contact, --friction, --kick-trigger: how the feet meet the ground."""
    parser.add_argument(
        "--impact",
        choices=IMPACT_MODES,
        default="flat",
        help="points that land at the same instant: stopped together (flat, default) or one "
        "after the other, toe, heel, metatarsal (paper: eqs. 4, 6)",
    )
    parser.add_argument(
        "--contact",
        choices=CONTACT_MODES,
        default="report",
        help="a contact the ground cannot hold (friction beyond mu, a support foot rolled): "
        "report it and go on, or stop (strict)",
    )
    parser.add_argument(
        "--friction", type=float, default=0.8, help="ground friction coefficient (default 0.8)"
    )
    parser.add_argument(
        "--kick-trigger",
        choices=KICK_TRIGGERS,
        default="reference",
        help="when the support heel rises (default: the reference's kick time)",
    )
