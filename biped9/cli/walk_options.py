"""Options shared by ``biped9 walk``, ``reproduce`` and ``sweep``: the controller and the plant."""

from __future__ import annotations

import argparse
from pathlib import Path

from biped9.control.bounds import UncertaintyBounds
from biped9.control.registry import CONTROLLER_NAMES
from biped9.control.settings import ControllerSettings
from biped9.errors import ParameterError
from biped9.model.parameters import RobotParameters, load_parameters
from biped9.model.perturb import DRAWS, ParameterErrors, draw_parameters


def add_controller_options(parser: argparse.ArgumentParser) -> None:
    """--lambda, --phi, --eta, the assumed bounds, --dt-control."""
    defaults = ControllerSettings()
    group = parser.add_argument_group("controller")
    group.add_argument(
        "--lambda",
        dest="lambda_",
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
    bounds = UncertaintyBounds()
    for name, value in (
        ("mass", bounds.mass),
        ("inertia", bounds.inertia),
        ("length", bounds.length),
        ("com", bounds.com),
    ):
        group.add_argument(
            f"--assumed-{name}-error",
            type=float,
            default=value,
            help=f"the controller's assumed relative {name} error (default {value})",
        )
    group.add_argument(
        "--dt-control", type=float, default=0.002, help="control period [s] (default 0.002)"
    )


def controller_settings(args: argparse.Namespace) -> ControllerSettings:
    """The `ControllerSettings` of the parsed options."""
    bounds = UncertaintyBounds(
        args.assumed_mass_error,
        args.assumed_inertia_error,
        args.assumed_length_error,
        args.assumed_com_error,
    )
    fields = {"lambda_": args.lambda_, "eta": args.eta, "bounds": bounds}
    if args.phi is not None:
        fields["phi"] = _phi(args.phi)
    return ControllerSettings(**fields)


def _phi(text: str) -> float | str:
    try:
        return float(text)
    except ValueError:
        return text


#: The options that draw the true robot, which --true-params replaces.
_DRAW_OPTIONS = ("mass_error", "inertia_error", "length_error", "com_error", "draw", "seed")


def add_plant_options(parser: argparse.ArgumentParser) -> None:
    """The true robot: --mass-error ... --draw, --seed, or --true-params."""
    group = parser.add_argument_group(
        "true robot (the plant)", "drawn from the errors, or read with --true-params (not both)"
    )
    for name in ("mass", "inertia", "length", "com"):
        group.add_argument(
            f"--{name}-error",
            type=float,
            default=None,
            help=f"relative {name} error of the true robot (fraction, default 0)",
        )
    group.add_argument(
        "--draw",
        choices=DRAWS,
        default=None,
        help="how the true parameters are drawn from the errors (default: uniform in [1-e, 1+e])",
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


def true_parameters(args: argparse.Namespace, nominal: RobotParameters) -> RobotParameters:
    """The plant's parameters from the options.

    Raises:
        ParameterError: for --true-params together with an option of the draw, a negative
            seed, or an unreadable parameter file.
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
        return load_parameters(args.true_params)
    seed = check_seed(0 if args.seed is None else args.seed)

    def error(name: str) -> float:
        value = getattr(args, f"{name}_error")
        return 0.0 if value is None else value

    errors = ParameterErrors(error("mass"), error("inertia"), error("length"), error("com"))
    return draw_parameters(nominal, errors, seed, args.draw or "uniform")


def add_common_walk_options(parser: argparse.ArgumentParser) -> None:
    """--controller and --steps."""
    parser.add_argument(
        "--controller", choices=CONTROLLER_NAMES, default="smc", help="controller (default smc)"
    )
