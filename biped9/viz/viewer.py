"""A meshcat viewer whose server listens on 127.0.0.1 only, and stops when it is closed.

meshcat 0.3.2 would start its server listening on every interface and keep it until the Python
process exits; `Viewer` starts it itself (`biped9.viz._server`, loopback only), reports the URL
it really got (meshcat moves to the next port when one is taken), and stops it on `close`, at
the end of a ``with`` block, on Ctrl-C in `serve_forever`, at interpreter exit, or, if this
process dies without any of that, by itself (it watches its parent).
"""

from __future__ import annotations

import atexit
import os
import subprocess
import sys
import tempfile
import time
import webbrowser
from pathlib import Path
from types import TracebackType
from typing import Any

from biped9.viz._deps import require
from biped9.viz._server import LOOPBACK
from biped9.viz.errors import ViewerError

#: How long a command may wait for the server's answer before the viewer gives up [s].
REQUEST_TIMEOUT_S = 60.0


def _check_port(name: str, port: int | None) -> None:
    """Refuse a port that is not an integer in 1..65535 (None: the first free one)."""
    if port is not None and not (isinstance(port, int) and 0 < port < 65536):
        raise ViewerError(f"the {name} must be an integer in 1..65535, got {port!r}")


class Viewer:
    """A meshcat server on 127.0.0.1 and a Visualizer connected to it.

    Args:
        port: the web server's port; None takes the first free one from 7000 on.
        zmq_port: the port of the ZMQ socket the Visualizer sends its commands to; None takes
            the first free one from 6000 on.
        start_timeout_s: how long to wait for the server to listen [s].

    Raises:
        ViewerError: when the server cannot bind ``port`` (taken or not allowed), does not start
            in time, or exits.
        MissingDependencyError: when meshcat is not installed (pip install biped9[viz]).

    Example:
        >>> with Viewer() as viewer:  # doctest: +SKIP
        ...     animate(robot, t, q_world, support, viewer=viewer)
        ...     print(viewer.url)
        ...     viewer.serve_forever()  # until Ctrl-C
    """

    def __init__(
        self,
        port: int | None = None,
        *,
        zmq_port: int | None = None,
        start_timeout_s: float = 30.0,
    ) -> None:
        _check_port("web port", port)
        _check_port("ZMQ port", zmq_port)
        self._meshcat = require("meshcat", "viz")
        self._zmq = require("zmq", "viz")
        self._proc: subprocess.Popen[bytes] | None = None
        self._socket: Any = None
        self._closed = False
        fd, log_name = tempfile.mkstemp(prefix="biped9-meshcat-", suffix=".log")
        os.close(fd)
        self._log = Path(log_name)
        try:
            self._start(port, zmq_port, start_timeout_s)
            self.visualizer: Any = self._meshcat.Visualizer(window=_Window(self))
        except BaseException:  # Ctrl-C or a failure while starting: leave no process behind
            self.close()
            raise
        atexit.register(self.close)

    # --- the server process -------------------------------------------------------------------
    def _start(self, port: int | None, zmq_port: int | None, timeout_s: float) -> None:
        cmd = [sys.executable, "-u", "-m", "biped9.viz._server", "--parent-pid", str(os.getpid())]
        if port is not None:
            cmd += ["--port", str(port)]
        if zmq_port is not None:
            cmd += ["--zmq-port", str(zmq_port)]
        env = dict(os.environ)
        package_root = str(Path(__file__).resolve().parents[2])  # found also when not installed
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [package_root, env.get("PYTHONPATH")]))
        with self._log.open("wb") as log:
            # a new session: Ctrl-C in a terminal or a notebook reaches this process, which then
            # stops the server in order, instead of killing it under a running command
            self._proc = subprocess.Popen(
                cmd,
                stdin=subprocess.DEVNULL,
                stdout=log,
                stderr=subprocess.STDOUT,
                env=env,
                start_new_session=True,
            )
        deadline = time.monotonic() + timeout_s
        urls: dict[str, str] = {}
        while "web_url" not in urls:
            for line in self._log.read_text(errors="replace").splitlines():
                key, _, value = line.partition("=")
                if key in ("zmq_url", "web_url", "error"):
                    urls[key] = value.strip()
            if "error" in urls:
                where = f"{LOOPBACK}:{port}" if port is not None else LOOPBACK
                raise ViewerError(f"the meshcat server cannot listen on {where}: {urls['error']}")
            if self._proc.poll() is not None:
                raise ViewerError(
                    f"the meshcat server exited with status {self._proc.returncode}: "
                    f"{self._log_tail()}"
                )
            if time.monotonic() > deadline:
                raise ViewerError(f"the meshcat server did not start within {timeout_s:g} s")
            time.sleep(0.02)
        self.zmq_url: str = urls["zmq_url"]
        self.url: str = urls["web_url"]
        # the server keeps writing to its open file; nothing is left even if this process is
        # killed and never runs close()
        self._log.unlink(missing_ok=True)

    def _log_tail(self, n: int = 5) -> str:
        lines = self._log.read_text(errors="replace").strip().splitlines()
        return " | ".join(lines[-n:]) or "(no output)"

    @property
    def pid(self) -> int:
        """Process id of the meshcat server."""
        if self._proc is None:
            raise ViewerError("the viewer has no server process")
        return self._proc.pid

    @property
    def port(self) -> int:
        """The web server's port (what the URL says)."""
        return int(self.url.rsplit(":", 1)[1].split("/", 1)[0])

    @property
    def closed(self) -> bool:
        """Whether `close` has run."""
        return self._closed

    def is_running(self) -> bool:
        """Whether the server process is alive."""
        return self._proc is not None and self._proc.poll() is None

    def close(self) -> None:
        """Disconnect and stop the server (SIGTERM, then SIGKILL after 5 s); idempotent."""
        if self._closed:
            return
        self._closed = True
        atexit.unregister(self.close)
        if self._socket is not None:
            self._socket.close(linger=0)
            self._socket = None
        if self._proc is not None and self._proc.poll() is None:
            self._proc.terminate()
            try:
                self._proc.wait(timeout=5.0)
            except subprocess.TimeoutExpired:
                self._proc.kill()
                self._proc.wait()
        self._log.unlink(missing_ok=True)

    def __enter__(self) -> Viewer:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def serve_forever(self, poll_s: float = 0.2) -> None:
        """Keep the server up until Ctrl-C, then close it and return.

        Raises:
            ViewerError: when the server process exits by itself.
        """
        try:
            while self.is_running():
                time.sleep(poll_s)
        except KeyboardInterrupt:
            self.close()
            return
        if not self._closed:
            status = self._proc.returncode if self._proc is not None else None
            self.close()
            raise ViewerError(f"the meshcat server exited with status {status}")

    # --- talking to it ------------------------------------------------------------------------
    def _request(self, frames: list[bytes]) -> bytes:
        if self._closed:
            raise ViewerError("the viewer is closed")
        zmq = self._zmq
        if self._socket is None:
            self._socket = zmq.Context.instance().socket(zmq.REQ)
            timeout_ms = int(REQUEST_TIMEOUT_S * 1000)
            self._socket.setsockopt(zmq.RCVTIMEO, timeout_ms)
            self._socket.setsockopt(zmq.SNDTIMEO, timeout_ms)
            self._socket.setsockopt(zmq.LINGER, 0)
            self._socket.connect(self.zmq_url)
        try:
            self._socket.send_multipart(frames)
            return bytes(self._socket.recv())
        except zmq.Again as err:
            # a REQ socket that missed its answer cannot be reused
            self._socket.close(linger=0)
            self._socket = None
            state = "running" if self.is_running() else "not running"
            raise ViewerError(
                f"the meshcat server ({state}) did not answer within {REQUEST_TIMEOUT_S:g} s"
            ) from err

    def __getitem__(self, path: str) -> Any:
        """The meshcat Visualizer at ``path`` (``viewer["biped9/ground"]``)."""
        return self.visualizer[path]

    def static_html(self) -> str:
        """The current scene as one standalone HTML page (meshcat's ``static_html``)."""
        return str(self.visualizer.static_html())

    def jupyter_cell(self, height: int = 400) -> Any:
        """The live viewer in a Jupyter cell (an iframe on `url`); make it the cell's last line."""
        return self.visualizer.jupyter_cell(height=height)

    def _repr_html_(self) -> str:
        """Jupyter shows a viewer left as a cell's value inline (as `jupyter_cell`)."""
        return str(self.jupyter_cell().data)

    def render_static(self, height: int = 400) -> Any:
        """A snapshot of the scene in a Jupyter cell, needing no server once shown."""
        return self.visualizer.render_static(height=height)

    def open(self) -> Viewer:
        """Open `url` in the default web browser."""
        webbrowser.open(self.url, new=2)
        return self

    def __repr__(self) -> str:
        state = "closed" if self._closed else self.url
        return f"Viewer({state})"


class _Window:
    """meshcat's ViewerWindow interface (``send``, ``get_scene``, ``web_url``) over `Viewer`."""

    def __init__(self, viewer: Viewer) -> None:
        self._viewer = viewer
        self._umsgpack = require("umsgpack", "viz")
        self.web_url = viewer.url
        self.zmq_url = viewer.zmq_url

    def send(self, command: Any) -> None:
        data = command.lower()
        reply = self._viewer._request(
            [data["type"].encode("utf-8"), data["path"].encode("utf-8"), self._umsgpack.packb(data)]
        )
        if reply != b"ok":
            raise ViewerError(f"meshcat rejected a {data['type']} command: {reply!r}")

    def get_scene(self) -> str:
        return self._viewer._request([b"get_scene"]).decode("utf-8")

    def open(self) -> None:
        self._viewer.open()
