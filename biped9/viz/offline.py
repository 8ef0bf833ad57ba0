"""meshcat's scene recording and static-HTML export, run in this process without a server.

`export_html` needs no port and no process: meshcat's server keeps a scene tree of the commands
it receives and, asked for ``get_scene``, writes them with the viewer's JavaScript bundle into
one HTML file. This module runs that very code (meshcat 0.3.2's ``ZMQWebSocketBridge``
handler) on commands handed over in-process, so the file is what ``Visualizer.static_html()``
gives with a live server (a test compares the two).
"""

from __future__ import annotations

from typing import Any

from biped9.viz._deps import require
from biped9.viz.errors import ViewerError


def _bridge_class() -> type:
    zmqserver = require("meshcat.servers.zmqserver", "viz")
    tree = require("meshcat.servers.tree", "viz")
    server_bridge: Any = zmqserver.ZMQWebSocketBridge

    class OfflineBridge(server_bridge):
        """The server's command handler with neither sockets nor event loop."""

        def __init__(self) -> None:  # no super(): it would bind the ZMQ and web ports
            self.tree = tree.SceneTree()
            self.websocket_pool: set[Any] = set()
            self.zmq_socket = self  # the handler answers through zmq_socket.send
            self._replies: list[bytes] = []

        def send(self, reply: bytes) -> None:
            self._replies.append(reply)

        def request(self, frames: list[bytes]) -> bytes:
            self.handle_zmq(frames)
            if len(self._replies) != 1:
                raise ViewerError(f"meshcat's handler gave {len(self._replies)} replies, not 1")
            return self._replies.pop()

    return OfflineBridge


class OfflineWindow:
    """Stands for meshcat's ``ViewerWindow``: takes the Visualizer's commands, keeps the scene."""

    web_url = None

    def __init__(self) -> None:
        self._umsgpack = require("umsgpack", "viz")
        self._bridge = _bridge_class()()

    def send(self, command: Any) -> None:
        """Record one meshcat command (``SetObject``, ``SetTransform``, ``SetAnimation``, ...)."""
        data = command.lower()
        reply = self._bridge.request(
            [
                data["type"].encode("utf-8"),
                data["path"].encode("utf-8"),
                self._umsgpack.packb(data),
            ]
        )
        if reply != b"ok":
            raise ViewerError(f"meshcat rejected a {data['type']} command: {reply!r}")

    def get_scene(self) -> str:
        """The static HTML of the recorded scene (meshcat's ``get_scene``)."""
        return self._bridge.request([b"get_scene"]).decode("utf-8")


def offline_visualizer() -> Any:
    """A ``meshcat.Visualizer`` that records into an `OfflineWindow` (``static_html()`` works).

    Raises:
        MissingDependencyError: when meshcat is not installed.
    """
    meshcat = require("meshcat", "viz")
    return meshcat.Visualizer(window=OfflineWindow())
