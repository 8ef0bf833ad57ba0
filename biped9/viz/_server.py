"""The meshcat server process, listening on 127.0.0.1 only: ``python -m biped9.viz._server``.

meshcat 0.3.2's ``meshcat-server`` binds its ZMQ socket to 127.0.0.1 but its web server to every
interface (tornado's ``listen(port)`` with no address) and offers no option to change that
(``server_args`` is passed as a single argument). This entry point runs the same
``ZMQWebSocketBridge`` with a tornado application whose ``listen`` always binds to 127.0.0.1.

Both its handlers (the viewer's page and its websocket) refuse a request whose Host header does
not name this machine (`host_is_local`), so a web page cannot reach them by DNS rebinding.

It prints ``zmq_url=...`` and ``web_url=...`` once it listens (the ports it really got: meshcat
moves to the next free port when one is taken), or ``error=...`` and exits with status 2 when it
cannot bind. With ``--parent-pid`` it exits when that process is gone, so a parent that dies
without closing it (killed, crashed) leaves nothing behind.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from typing import Any

LOOPBACK = "127.0.0.1"
#: How often the server checks that its parent is alive [ms].
_PARENT_POLL_MS = 500


#: The names a request may give in its Host header: this machine's, never a web site's.
LOCAL_HOSTS = ("127.0.0.1", "localhost", "[::1]")


def host_is_local(host: str) -> bool:
    """Whether an HTTP Host header ("127.0.0.1:7000", "localhost", ...) names this machine.

    A page of another site can reach a server on 127.0.0.1 through a name of its own that it
    makes resolve to 127.0.0.1 (DNS rebinding); its requests then carry that name, which this
    refuses. The port is not compared: the name is what such a page cannot fake.
    """
    name = host.split("]")[0] + "]" if host.startswith("[") else host.rsplit(":", 1)[0]
    return name.lower() in LOCAL_HOSTS


def _loopback_bridge(port: int | None, zmq_port: int | None) -> Any:
    import tornado.web
    from meshcat.servers import zmqserver

    class LoopbackApplication(tornado.web.Application):
        def listen(self, port: int, address: str | None = None, **kwargs: Any) -> Any:
            # the point of this module: never the wildcard address
            return super().listen(port, address=LOOPBACK, **kwargs)

    class LocalStatic(zmqserver.StaticFileHandlerNoCache):
        def prepare(self) -> None:
            if not host_is_local(self.request.host):
                raise tornado.web.HTTPError(403, "Host %s is not this machine", self.request.host)

    class LocalWebSocket(zmqserver.WebSocketHandler):
        def prepare(self) -> None:  # before the upgrade: a refused page gets no websocket
            if not host_is_local(self.request.host):
                raise tornado.web.HTTPError(403, "Host %s is not this machine", self.request.host)

    class LoopbackBridge(zmqserver.ZMQWebSocketBridge):
        def make_app(self) -> tornado.web.Application:
            return LoopbackApplication(
                [
                    (
                        r"/static/(.*)",
                        LocalStatic,
                        {"path": zmqserver.VIEWER_ROOT, "default_filename": zmqserver.VIEWER_HTML},
                    ),
                    (r"/", LocalWebSocket, {"bridge": self}),
                ]
            )

    zmq_url = None if zmq_port is None else f"tcp://{LOOPBACK}:{zmq_port}"
    return LoopbackBridge(zmq_url=zmq_url, host=LOOPBACK, port=port)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the server until stopped (SIGTERM) or until the parent process is gone.

    Returns:
        the exit status: 2 when the server could not start.
    """
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--port", type=int, default=None, help="web port (default: 7000 or next)")
    parser.add_argument("--zmq-port", type=int, default=None, help="ZMQ port (6000 or next)")
    parser.add_argument("--parent-pid", type=int, default=None, help="exit when it is gone")
    args = parser.parse_args(argv)
    try:
        bridge = _loopback_bridge(args.port, args.zmq_port)
    except Exception as err:  # any failure to start is reported to the parent, then exit 2
        print(f"error={type(err).__name__}: {err}", flush=True)
        return 2
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    if args.parent_pid is not None:
        import tornado.ioloop

        def stop_if_orphaned() -> None:
            if os.getppid() != args.parent_pid:
                bridge.ioloop.stop()

        tornado.ioloop.PeriodicCallback(stop_if_orphaned, _PARENT_POLL_MS).start()
    bridge.run()
    return 0


if __name__ == "__main__":
    sys.exit(main())
