"""The walking robot as a meshcat animation: in a live viewer, or as one standalone HTML file.

The scene, under ``/meshcat/biped9``: the nine links as solid boxes from the URDF's visual
geometry (legs offset along y so both stay visible from the side), a ground plane, the support
foot marked (a green strip under its sole and green balls at its contact points A and B, shown
while that foot is the support) and the trunk's path (the hip point's trajectory) as a line.
Playback is meshcat's Animation, at real time: the time slider of the "Animations" panel scrubs,
"play" and "reset" replay. The camera looks at the robot's side (from -y, x to the right) and
either follows the hip ("follow") or frames the whole path ("fixed").

Trajectories are what the simulator gives: ``t`` (N,) [s], ``q_world`` (N, 11) configurations of
``robot.model("left", "air")``, ``support`` (N,) "left"/"right"; see `biped9.viz.playback`.
Animation time 0 is the trajectory's first sample.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from biped9.errors import UnknownNameError
from biped9.model.parameters import SIDES
from biped9.model.robot import Robot
from biped9.viz._deps import require
from biped9.viz.offline import offline_visualizer
from biped9.viz.playback import DEFAULT_FPS, Playback, resample, support_changes
from biped9.viz.scene import PointOnLink, RobotScene
from biped9.viz.viewer import Viewer

#: Where the scene lives in meshcat's tree (under its "/meshcat" root).
ROOT = "biped9"
#: Camera modes: follow the hip, or frame the whole path.
CAMERAS = ("follow", "fixed")
GROUND_RGB = 0xB4B4B4
SUPPORT_RGB = 0x2CA02C
PATH_RGB = 0x202020
#: Height the camera looks at [m] (about the middle of the 1.84 m robot).
_CAMERA_TARGET_Z = 0.9
_CAMERA_ELEVATION = 0.25
_FOLLOW_DISTANCE = 2.0
_CONTACT_RADIUS = 0.018
_SOLE_THICKNESS = 0.008
_SOLE_WIDTH = 0.05
_GROUND_THICKNESS = 0.02
#: Background gradient, rgb in [0, 1] (meshcat's default is blue, like the right leg). The viewer
#: that runs is the bundle's main.min.js, which takes [0, 1]; its main.js took 0-255.
_BACKGROUND_TOP = (1.0, 1.0, 1.0)
_BACKGROUND_BOTTOM = (0.8, 0.8, 0.8)


def animate(
    robot: Robot,
    t: object,
    q_world: object,
    support: object,
    viewer: Viewer | None = None,
    *,
    fps: float = DEFAULT_FPS,
    camera: str = "follow",
    play: bool = True,
) -> Viewer:
    """Show a trajectory in a live meshcat viewer, playing at real time.

    Args:
        robot: the robot (its URDF's visual geometry is drawn).
        t: (N,) sample times [s], non-decreasing.
        q_world: (N, 11) configurations of ``robot.model("left", "air")``.
        support: (N,) "left" or "right" per sample.
        viewer: the viewer to draw into (its previous biped9 scene is replaced); None starts a
            new one, which the caller closes (``with animate(...) as viewer:``).
        fps: display frames per second of the key frames.
        camera: "follow" (the camera moves with the hip) or "fixed" (frames the whole path).
        play: start playing at once.

    Returns:
        the viewer; open ``viewer.url`` in a browser, or ``viewer.jupyter_cell()`` in Jupyter.

    Raises:
        ShapeError, UnknownNameError, TrajectoryError: for a bad trajectory (before any server
            is started).
        ViewerError: when a new server cannot start.
    """
    playback = resample(t, q_world, support, robot.model("left", "air").nq, fps)
    _check_camera(camera)
    own = viewer is None
    live = Viewer() if viewer is None else viewer
    try:
        _draw(live.visualizer, RobotScene(robot), playback, camera, play)
    except BaseException:
        if own:
            live.close()
        raise
    return live


def draw_animation(
    vis: Any,
    robot: Robot,
    t: object,
    q_world: object,
    support: object,
    *,
    fps: float = DEFAULT_FPS,
    camera: str = "follow",
    play: bool = True,
) -> Playback:
    """Draw a trajectory's animation into any ``meshcat.Visualizer`` (see `animate`).

    Returns:
        the `Playback` that was drawn (the trajectory on the display clock).
    """
    playback = resample(t, q_world, support, robot.model("left", "air").nq, fps)
    _check_camera(camera)
    _draw(vis, RobotScene(robot), playback, camera, play)
    return playback


def animation_html(
    robot: Robot,
    t: object,
    q_world: object,
    support: object,
    *,
    fps: float = DEFAULT_FPS,
    camera: str = "follow",
) -> str:
    """The animation as one standalone HTML page (meshcat's static export; no server needed).

    The page inlines meshcat's viewer and the scene, so it works offline (``file://``).
    Arguments as for `animate`.
    """
    vis = offline_visualizer()
    draw_animation(vis, robot, t, q_world, support, fps=fps, camera=camera, play=True)
    return str(vis.static_html())


def export_html(
    robot: Robot,
    t: object,
    q_world: object,
    support: object,
    path: str | Path,
    *,
    fps: float = DEFAULT_FPS,
    camera: str = "follow",
) -> Path:
    """Write the animation as a standalone HTML file that opens offline (double-click).

    Args:
        robot: the robot.
        t: (N,) sample times [s], non-decreasing.
        q_world: (N, 11) configurations of ``robot.model("left", "air")``.
        support: (N,) "left" or "right" per sample.
        path: the file to write (its folder must exist).
        fps: display frames per second of the key frames.
        camera: "follow" or "fixed" (see `animate`).

    Returns:
        the path written.

    Raises:
        ShapeError, UnknownNameError, TrajectoryError: for a bad trajectory (nothing written).
    """
    html = animation_html(robot, t, q_world, support, fps=fps, camera=camera)
    out = Path(path)
    out.write_text(html, encoding="utf-8")
    return out


def _check_camera(camera: str) -> None:
    if camera not in CAMERAS:
        raise UnknownNameError("camera", camera, CAMERAS)


# --- the scene ------------------------------------------------------------------------------
def _hex(rgba: np.ndarray) -> int:
    r, g, b = (round(255 * float(c)) for c in rgba[:3])
    return (r << 16) | (g << 8) | b


def _translation(p: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T


def _draw(vis: Any, scene: RobotScene, playback: Playback, camera: str, play: bool) -> None:
    meshcat = require("meshcat", "viz")
    g = meshcat.geometry
    root = vis[ROOT]
    root.delete()
    poses = scene.link_poses(playback.q_world)
    hip = scene.frame_positions(playback.q_world, "trunk_hip")
    x_all = np.concatenate([T[:, 0, 3] for T in poses.values()])
    x_min, x_max = float(x_all.min()), float(x_all.max())

    # ground, under the whole path: its top face where the upright robot's soles are drawn
    # (the sole bars are centred on the sole line z = 0, so half a bar below it)
    top = scene.lowest_visual_z() - 0.001  # 1 mm lower: no z-fighting with the soles
    length = x_max - x_min + 2.0
    ground = root["ground"]
    ground.set_object(
        g.Box([length, 1.0, _GROUND_THICKNESS]), g.MeshLambertMaterial(color=GROUND_RGB)
    )
    ground.set_transform(
        _translation(np.array([(x_min + x_max) / 2, 0.0, top - _GROUND_THICKNESS / 2]))
    )
    vis["/Grid"].set_property("visible", False)  # it would cut through the ground's top face

    # the links, posed as in the first frame (the animation takes over from there)
    for i, box in enumerate(scene.boxes):
        node = root["robot"][box.link][f"box{i}"]
        material = g.MeshPhongMaterial(
            color=_hex(box.rgba), opacity=float(box.rgba[3]), transparent=bool(box.rgba[3] < 1)
        )
        node.set_object(g.Box(box.size.tolist()), material)
        node.set_transform(box.T_link_box)
    for link, T in poses.items():
        root["robot"][link].set_transform(T[0])

    # the support foot: a strip under each sole segment, a ball at A and at B
    marks: dict[str, list[str]] = {side: [] for side in SIDES}
    green = g.MeshPhongMaterial(color=SUPPORT_RGB)
    for side in SIDES:
        y = scene.leg_offset_y(side)
        A, M_heel, M_toe, B = scene.sole(side)
        for start, end, ball in ((A, M_heel, A), (M_toe, B, B)):
            mark = root["robot"][start.link]["support"]
            _draw_sole_strip(mark["sole"], start, end, y, g, green)
            mark["contact"].set_object(g.Sphere(_CONTACT_RADIUS), green)
            mark["contact"].set_transform(_translation(ball.p_in_link + np.array([0.0, y, 0.0])))
            mark.set_property("visible", playback.support[0] == side)
            marks[side].append(mark.path)

    # the trunk's path: the hip point over the whole motion
    root["trunk_path"].set_object(
        g.Line(g.PointsGeometry(hip.T.astype(np.float32)), g.LineBasicMaterial(color=PATH_RGB))
    )

    shift = _draw_camera(vis, camera, hip, x_min, x_max)
    _set_animation(vis, meshcat, playback, poses, marks, shift, play)


def _draw_sole_strip(
    node: Any, start: PointOnLink, end: PointOnLink, y: float, g: Any, material: Any
) -> None:
    """A thin box along the sole segment start -> end, in their link's frame.

    It is wider than the foot's bar, so it shows on both sides of it.
    """
    d = end.p_in_link - start.p_in_link
    along = d / np.linalg.norm(d)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2] = along, [0.0, 1.0, 0.0], np.cross(along, [0.0, 1.0, 0.0])
    T[:3, 3] = (start.p_in_link + end.p_in_link) / 2 + np.array([0.0, y, 0.0])
    node.set_object(g.Box([float(np.linalg.norm(d)), _SOLE_WIDTH, _SOLE_THICKNESS]), material)
    node.set_transform(T)


def _draw_camera(
    vis: Any, camera: str, hip: np.ndarray, x_min: float, x_max: float
) -> np.ndarray | None:
    """Set up the side view; return the scene's shift per frame when the camera follows.

    meshcat 0.3.2's orbit controls always look at the world origin (there is no command to
    move their target), so the camera stays put, looking at the origin from -y, and the scene
    is shifted instead: the framed point is brought to the origin, once ("fixed") or in every
    frame ("follow": the hip's x). Orbiting and zooming then turn about the robot.
    """
    if camera == "follow":
        distance = _FOLLOW_DISTANCE
        shift = np.column_stack(
            [-hip[:, 0], np.zeros(len(hip)), np.full(len(hip), -_CAMERA_TARGET_Z)]
        )
    else:
        distance = max(_FOLLOW_DISTANCE, (x_max - x_min + 0.8) / 2.0)
        shift = np.array([[-(x_min + x_max) / 2, 0.0, -_CAMERA_TARGET_Z]])
    vis[ROOT].set_transform(_translation(shift[0]))
    vis["/Cameras/default"].set_transform(np.eye(4))
    # the camera's position is in meshcat's y-up "rotated" frame: (a, b, c) is world (a, -c, b)
    vis["/Cameras/default/rotated/<object>"].set_property(
        "position", [0.0, _CAMERA_ELEVATION, distance]
    )
    # a plain light background and no axes: nothing there has the robot's colours
    vis["/Background"].set_property("top_color", list(_BACKGROUND_TOP))
    vis["/Background"].set_property("bottom_color", list(_BACKGROUND_BOTTOM))
    vis["/Axes"].set_property("visible", False)
    return shift if camera == "follow" else None


def _set_animation(
    vis: Any,
    meshcat: Any,
    playback: Playback,
    poses: dict[str, np.ndarray],
    marks: dict[str, list[Any]],
    shift: np.ndarray | None,
    play: bool,
) -> None:
    anim_mod = meshcat.animation
    fps = playback.fps
    frames = playback.frame_numbers.tolist()
    anim = anim_mod.Animation(default_framerate=fps)

    def clip(tracks: list[Any]) -> Any:
        return anim_mod.AnimationClip(tracks={t.name: t for t in tracks}, fps=fps)

    for link, T in poses.items():
        position = anim_mod.AnimationTrack("position", "vector3", frames, T[:, :3, 3].tolist())
        quaternion = anim_mod.AnimationTrack(
            "quaternion", "quaternion", frames, [anim_mod.js_quaternion(m) for m in T]
        )
        anim.clips[vis[ROOT]["robot"][link].path] = clip([position, quaternion])
    # the support marks: shown while their foot is the support (boolean tracks are stepwise)
    changes = support_changes(playback.support)
    keys = [*changes, playback.n_frames - 1]
    for side, paths in marks.items():
        values = [playback.support[k] == side for k in keys]
        for path in paths:
            track = anim_mod.AnimationTrack("visible", "bool", [frames[k] for k in keys], values)
            anim.clips[path] = clip([track])
    if shift is not None:  # the camera follows: the scene moves back under it
        track = anim_mod.AnimationTrack("position", "vector3", frames, shift.tolist())
        anim.clips[vis[ROOT].path] = clip([track])
    vis.set_animation(anim, play=play, repetitions=1)
