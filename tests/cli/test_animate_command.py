"""``biped9 animate``: standalone HTML of a saved walk, the live viewer until Ctrl-C, errors."""

from __future__ import annotations

import contextlib
import signal
import socket
import subprocess
import sys
import threading
import urllib.error
import urllib.request
import webbrowser
from collections.abc import Iterator
from pathlib import Path
from typing import ClassVar

import numpy as np
import pytest
from cli_helpers import one_error_line

from biped9.cli import animate_command
from biped9.cli.main import main
from biped9.sim.config import WalkConfig
from biped9.sim.simulator import walk
from biped9.sim.trajectory import Trajectory, load_trajectory
from biped9.viz import Viewer

pytestmark = pytest.mark.slow

#: meshcat's static page inlines each scene command as a data URL.
COMMAND_MARK = 'fetch("data:application/octet-binary;base64,'


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """What ``biped9 walk --steps 1 --out DIR`` leaves: a real one-step walk's trajectory.npz."""
    out = tmp_path_factory.mktemp("run")
    result = walk(WalkConfig(steps=1))
    assert result.trajectory is not None
    result.trajectory.save(out / "trajectory.npz")
    return out


@pytest.fixture(scope="module")
def run_file(run_dir: Path) -> Path:
    return run_dir / "trajectory.npz"


def served(url: str) -> bool:
    """Whether something answers HTTP at ``url``."""
    try:
        with urllib.request.urlopen(url, timeout=2) as response:
            return bool(response.status == 200)
    except (urllib.error.URLError, ConnectionError, TimeoutError):
        return False


# --- --html ----------------------------------------------------------------------------------
def test_html_of_a_saved_walk(
    run_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "walk.html"
    assert main(["animate", str(run_file), "--html", str(out)]) == 0
    assert capsys.readouterr().out.strip() == f"wrote {out}"
    html = out.read_text(encoding="utf-8")
    assert html.lstrip().lower().startswith("<!doctype html")
    # the scene's objects and transforms plus the animation: many commands, the viewer inlined
    assert html.count(COMMAND_MARK) > 20
    assert len(html) > 500_000


def test_html_from_the_run_directory_in_a_subprocess(run_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "walk.html"
    result = subprocess.run(
        [sys.executable, "-m", "biped9.cli.main", "animate", str(run_dir), "--html", str(out)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == f"wrote {out}"
    assert out.stat().st_size > 500_000


def test_html_into_a_missing_folder(
    run_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "no" / "such" / "walk.html"
    assert main(["animate", str(run_file), "--html", str(out)]) == 2
    one_error_line(capsys.readouterr().err, "cannot write", "walk.html")


def test_html_with_a_port_is_refused(
    run_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "walk.html"
    assert main(["animate", str(run_file), "--html", str(out), "--port", "7000"]) == 2
    one_error_line(capsys.readouterr().err, "--html")
    assert not out.exists()


# --- files that are not trajectories ---------------------------------------------------------
def _text_file(path: Path) -> Path:
    path.write_text('{"steps": []}')
    return path


def _npy_file(path: Path) -> Path:
    np.save(path, np.zeros(3))
    return path


def _foreign_npz(path: Path) -> Path:
    np.savez(path, t=np.zeros(3))
    return path


def _missing(path: Path) -> Path:
    return path


def _empty_folder(path: Path) -> Path:
    path.mkdir()
    return path  # a folder without trajectory.npz


@pytest.mark.parametrize(
    ("make", "name", "says"),
    [
        (_text_file, "metrics.json", "metrics.json: not a biped9 trajectory (not an npz archive"),
        (_npy_file, "array.npy", "array.npy: not a biped9 trajectory (not an npz archive"),
        (_foreign_npz, "other.npz", "not a biped9 trajectory (no 'biped9-trajectory-1' marker)"),
        (_missing, "missing.npz", "missing.npz: cannot read a biped9 trajectory"),
        (_empty_folder, "run", "trajectory.npz: cannot read a biped9 trajectory"),
    ],
)
def test_a_file_that_is_not_a_trajectory(
    make, name: str, says: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = make(tmp_path / name)
    out = tmp_path / "walk.html"
    assert main(["animate", str(path), "--html", str(out)]) == 2
    one_error_line(capsys.readouterr().err, says)
    assert not out.exists()


def test_a_bad_file_is_one_line_from_the_shell(tmp_path: Path) -> None:
    path = _text_file(tmp_path / "metrics.json")
    result = subprocess.run(
        [sys.executable, "-m", "biped9.cli.main", "animate", str(path)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert result.returncode == 2
    assert result.stdout == ""
    one_error_line(result.stderr, "metrics.json: not a biped9 trajectory")


def test_a_trajectory_too_short_to_play(
    run_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # a run that stopped at its first tick: one sample
    trajectory = load_trajectory(run_file)
    one = Trajectory(**{k: v[:1] for k, v in vars(trajectory).items()})
    path = one.save(tmp_path / "short.npz")
    assert main(["animate", str(path), "--html", str(tmp_path / "walk.html")]) == 2
    one_error_line(capsys.readouterr().err, "N >= 2")


# --- the live viewer -------------------------------------------------------------------------
class RecordingViewer(Viewer):
    """A real `Viewer` that remembers every instance, to check it was closed."""

    made: ClassVar[list[Viewer]] = []

    def __init__(self, *args, **kwargs) -> None:  # type: ignore[no-untyped-def]
        super().__init__(*args, **kwargs)
        RecordingViewer.made.append(self)


class CtrlCBrowser:
    """A browser that loads the page, then has Ctrl-C pressed in this process."""

    def __init__(self, opens: bool = True) -> None:
        self.opens = opens
        self.urls: list[str] = []
        self.served: list[bool] = []
        self.timer: threading.Timer | None = None

    def open(self, url: str, new: int = 0) -> bool:
        self.urls.append(url)
        self.served.append(served(url))
        if self.opens:
            self.timer = threading.Timer(0.3, signal.raise_signal, (signal.SIGINT,))
            self.timer.start()
        return self.opens


@pytest.fixture
def viewers(monkeypatch: pytest.MonkeyPatch) -> Iterator[list[Viewer]]:
    """Record the viewers `show` starts; make sure none is left running."""
    RecordingViewer.made = []
    monkeypatch.setattr(animate_command, "Viewer", RecordingViewer)
    # Ctrl-C must reach Python as KeyboardInterrupt, however pytest was started
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        yield RecordingViewer.made
    finally:
        signal.signal(signal.SIGINT, previous)
        for viewer in RecordingViewer.made:
            viewer.close()


@pytest.fixture
def browser(monkeypatch: pytest.MonkeyPatch) -> Iterator[CtrlCBrowser]:
    fake = CtrlCBrowser()
    monkeypatch.setattr(animate_command, "_browser", lambda: fake)
    yield fake
    if fake.timer is not None:
        fake.timer.cancel()


def test_live_viewer_serves_until_ctrl_c_then_stops(
    run_file: Path,
    viewers: list[Viewer],
    browser: CtrlCBrowser,
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["animate", str(run_file), "--camera", "fixed"]) == 0
    out = capsys.readouterr().out
    (viewer,) = viewers
    assert browser.urls == [viewer.url]
    assert viewer.url.startswith("http://127.0.0.1:")
    assert browser.served == [True]  # the page was there while the browser opened it
    assert f"meshcat viewer at {viewer.url} (Ctrl-C to stop)" in out
    assert "meshcat server stopped" in out
    assert viewer.closed and not viewer.is_running()
    assert not served(viewer.url)


def test_walk_animate_shows_the_walk(
    viewers: list[Viewer], browser: CtrlCBrowser, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["walk", "--steps", "1", "--animate"]) == 0
    (viewer,) = viewers
    assert browser.urls == [viewer.url] and browser.served == [True]
    assert "status: ok" in capsys.readouterr().out
    assert not viewer.is_running()


def test_a_browser_that_cannot_open_the_page(
    run_file: Path,
    viewers: list[Viewer],
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    fake = CtrlCBrowser(opens=False)
    monkeypatch.setattr(animate_command, "_browser", lambda: fake)
    assert main(["animate", str(run_file)]) == 2
    one_error_line(capsys.readouterr().err, "could not open", "--no-browser")
    (viewer,) = viewers
    assert not viewer.is_running()


def test_no_browser_fails_before_any_server(
    run_file: Path,
    viewers: list[Viewer],
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    # what webbrowser sees on a machine without a display or a terminal browser
    for name in ("DISPLAY", "WAYLAND_DISPLAY", "TERM", "BROWSER"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setattr(webbrowser, "_tryorder", None)
    monkeypatch.setattr(webbrowser, "_browsers", {})
    assert main(["animate", str(run_file)]) == 2
    one_error_line(capsys.readouterr().err, "no web browser", "--no-browser", "--html")
    assert viewers == []


@contextlib.contextmanager
def taken_port() -> Iterator[int]:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        sock.listen()
        yield sock.getsockname()[1]


def test_a_port_that_cannot_be_bound(
    run_file: Path, viewers: list[Viewer], capsys: pytest.CaptureFixture[str]
) -> None:
    with taken_port() as port:
        assert main(["animate", str(run_file), "--no-browser", "--port", str(port)]) == 2
    one_error_line(capsys.readouterr().err, f"cannot listen on 127.0.0.1:{port}")
    assert viewers == []  # the Viewer never came up


def test_a_port_out_of_range(run_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["animate", str(run_file), "--no-browser", "--port", "70000"]) == 2
    line = one_error_line(capsys.readouterr().err, "web port must be an integer in 1..65535")
    assert "or None" not in line  # a user cannot pass None


def test_the_run_s_own_true_parameters_are_drawn(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """biped9 walk --out writes true_params.toml; animate draws that robot unless --params."""
    import argparse

    from biped9.cli.animate_command import PARAMS_FILE, _robot_of_run
    from biped9.model import nominal_parameters
    from biped9.model.parameters import save_parameters
    from biped9.model.perturb import draw_parameters
    from biped9.model.uncertainty import ParameterErrors, UncertaintyModel

    model = UncertaintyModel(ParameterErrors(length=0.1), symmetric=False)
    true = draw_parameters(nominal_parameters(), model, seed=3)
    save_parameters(true, tmp_path / PARAMS_FILE)
    args = argparse.Namespace(run_file=tmp_path / "trajectory.npz", params=None)
    assert _robot_of_run(args).params == true
    assert _robot_of_run(argparse.Namespace(run_file=tmp_path, params=None)).params == true
    other = tmp_path / "elsewhere"
    other.mkdir()
    assert (
        _robot_of_run(argparse.Namespace(run_file=other, params=None)).params
        == nominal_parameters()
    )
