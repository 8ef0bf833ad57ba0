"""``biped9 animate RUN_FILE``: a saved walk in meshcat, in the browser or as one HTML file.

``RUN_FILE`` is the ``trajectory.npz`` that ``biped9 walk --out DIR`` writes (or that ``DIR``).
Without ``--html`` the walk plays in a live meshcat viewer: its server listens on 127.0.0.1
only, the command prints the URL it got, opens it in the web browser and serves until Ctrl-C,
then stops the server. With ``--html FILE`` it writes the standalone page (meshcat's static
export, opens offline by double-click) and exits; no server is started.

`show` is the live half, also used by ``biped9 walk --animate``.
"""

from __future__ import annotations

import argparse
import webbrowser
from pathlib import Path

from biped9.cli import exit_codes
from biped9.cli.options import add_params_option, robot_from_args
from biped9.errors import Biped9Error
from biped9.model.parameters import RobotParameters
from biped9.model.robot import Robot
from biped9.sim.trajectory import Trajectory, TrajectoryFileError, load_trajectory
from biped9.viz._deps import require
from biped9.viz.animation import CAMERAS, animate, export_html
from biped9.viz.errors import BrowserNotFoundError
from biped9.viz.playback import check_trajectory
from biped9.viz.viewer import Viewer

#: The file ``biped9 walk --out DIR`` writes the trajectory to.
TRAJECTORY_FILE = "trajectory.npz"
#: Where a run file comes from, for the messages.
_SAVED_RUN = f" (RUN_FILE: the {TRAJECTORY_FILE} of 'biped9 walk --out DIR')"


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``animate`` subcommand."""
    parser = subparsers.add_parser(
        "animate",
        help="show a saved walk in meshcat in the browser, or write it as standalone HTML",
        description="Play a walk saved by 'biped9 walk --out DIR' in meshcat: in the browser "
        "(a server on 127.0.0.1; prints the URL and serves until Ctrl-C) or, with --html, as "
        "one standalone HTML file that opens offline.",
    )
    parser.add_argument(
        "run_file",
        metavar="RUN_FILE",
        type=Path,
        help=f"the {TRAJECTORY_FILE} of 'biped9 walk --out DIR' (or DIR)",
    )
    parser.add_argument(
        "--html",
        metavar="FILE",
        type=Path,
        default=None,
        help="write the animation as a standalone HTML file and exit (no server, no browser)",
    )
    parser.add_argument(
        "--port",
        type=int,
        default=None,
        help="web port of the viewer (default: 7000 or the next free one)",
    )
    parser.add_argument(
        "--no-browser",
        action="store_true",
        help="do not open a browser; print the URL and serve until Ctrl-C",
    )
    parser.add_argument(
        "--camera",
        choices=CAMERAS,
        default="follow",
        help="follow the hip, or frame the whole path (default: follow)",
    )
    add_params_option(parser)
    parser.epilog = (
        "--params gives the robot the walk was run with (default: the true_params.toml that "
        "biped9 walk --out wrote beside the trajectory, else Table I); a walk of a perturbed "
        "robot is drawn with its own link lengths.\n\n"
    ) + exit_codes.epilog("done (the HTML written, or the show ended with Ctrl-C)")
    parser.set_defaults(run=run)
    return parser


def load_run(path: Path) -> Trajectory:
    """The trajectory of ``RUN_FILE``: the file itself, or ``DIR/trajectory.npz``.

    Raises:
        TrajectoryFileError: for a missing file or one that is not a whole biped9 trajectory
            (the message says what RUN_FILE should be).
    """
    path = path / TRAJECTORY_FILE if path.is_dir() else path
    try:
        return load_trajectory(path)
    except TrajectoryFileError as error:
        raise TrajectoryFileError(f"{error}{_SAVED_RUN}") from None


def _browser() -> webbrowser.BaseBrowser:
    """The web browser `webbrowser` would open, or `BrowserNotFoundError`."""
    try:
        return webbrowser.get()
    except webbrowser.Error:
        raise BrowserNotFoundError(
            "no web browser found to show the meshcat viewer; set BROWSER, or run "
            "'biped9 animate RUN_FILE' with --no-browser (and open the URL it prints) or with "
            f"--html FILE{_SAVED_RUN}"
        ) from None


def check_can_show(open_browser: bool = True) -> webbrowser.BaseBrowser | None:
    """Check that a live show can start: meshcat installed and, if asked for, a browser.

    Returns:
        the browser to open (None without ``open_browser``).

    Raises:
        MissingDependencyError: without meshcat (pip install biped9[viz]).
        BrowserNotFoundError: with ``open_browser`` and no browser to open.
    """
    require("meshcat", "viz")
    return _browser() if open_browser else None


def show(
    trajectory: Trajectory,
    params: RobotParameters | None = None,
    *,
    port: int | None = None,
    open_browser: bool = True,
    camera: str = "follow",
) -> None:
    """Play ``trajectory`` in a live meshcat viewer until Ctrl-C, then stop its server.

    The server listens on 127.0.0.1 (``port``, or the first free one from 7000 on); the URL
    it got is printed. Ctrl-C, at any time once the server runs, ends the show normally.

    Args:
        trajectory: a walk's trajectory (``WalkResult.trajectory`` or `load_trajectory`).
        params: the parameters of the robot that walked (None: Table I).
        port: the web port; None takes the first free one from 7000 on.
        open_browser: open the URL in the web browser.
        camera: "follow" or "fixed" (see `biped9.viz.animate`).

    Raises:
        BrowserNotFoundError: with ``open_browser`` and no browser to open (checked before the
            server starts) or a browser that fails to open the URL.
        ViewerError: when the server cannot bind ``port`` or start.
        ShapeError, TrajectoryError, UnknownNameError: for a trajectory that cannot be played.
        MissingDependencyError: without meshcat (pip install biped9[viz]).
    """
    robot = Robot(params)
    # a bad trajectory or a missing browser fails before a server is started
    check_trajectory(
        trajectory.t, trajectory.q_world, trajectory.support, robot.model("left", "air").nq
    )
    browser = check_can_show(open_browser)
    with Viewer(port=port) as viewer:
        try:
            animate(
                robot,
                trajectory.t,
                trajectory.q_world,
                trajectory.support,
                viewer=viewer,
                camera=camera,
            )
            print(f"meshcat viewer at {viewer.url} (Ctrl-C to stop)", flush=True)
            if browser is not None and not browser.open(viewer.url, new=2):
                raise BrowserNotFoundError(
                    f"the web browser could not open {viewer.url}; run 'biped9 animate "
                    "RUN_FILE' with --no-browser (and open the URL yourself) or with "
                    f"--html FILE{_SAVED_RUN}"
                )
            viewer.serve_forever()
        except KeyboardInterrupt:
            pass  # Ctrl-C is how a show ends; the with block stops the server
    print("meshcat server stopped", flush=True)


#: What ``biped9 walk --out DIR`` writes beside the trajectory: the true robot's parameters.
PARAMS_FILE = "true_params.toml"


def _robot_of_run(args: argparse.Namespace) -> Robot:
    """The robot to draw: --params, else the run's own true_params.toml, else Table I."""
    if args.params is None:
        run_dir = Path(args.run_file)
        run_dir = run_dir if run_dir.is_dir() else run_dir.parent
        if (run_dir / PARAMS_FILE).is_file():
            return Robot.from_file(run_dir / PARAMS_FILE)
    return robot_from_args(args)


def run(args: argparse.Namespace) -> int:
    """Load the run file, then write the HTML or show it live; 0 when done."""
    if args.html is not None and (args.port is not None or args.no_browser):
        raise Biped9Error("--html writes a file and starts no viewer; drop --port/--no-browser")
    robot = _robot_of_run(args)
    trajectory = load_run(args.run_file)
    if args.html is None:
        show(
            trajectory,
            robot.params,
            port=args.port,
            open_browser=not args.no_browser,
            camera=args.camera,
        )
        return 0
    try:
        path = export_html(
            robot,
            trajectory.t,
            trajectory.q_world,
            trajectory.support,
            args.html,
            camera=args.camera,
        )
    except OSError as error:
        raise Biped9Error(f"cannot write {str(args.html)!r}: {error}") from None
    print(f"wrote {path}")
    return 0
