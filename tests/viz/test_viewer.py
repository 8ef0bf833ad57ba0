"""The meshcat viewer: loopback only, the URL it really got, clean shutdown, clear errors."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import textwrap
import threading
import time
from collections.abc import Iterator

import meshcat.geometry
import pytest
from viz_helpers import child_pids, listening_sockets, non_loopback_ipv4, process_alive

from biped9.viz import Viewer, ViewerError

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def viewer() -> Iterator[Viewer]:
    with Viewer() as v:
        yield v


def _port_of(url: str) -> int:
    return int(url.rsplit(":", 1)[1].split("/")[0])


def _wait_gone(pid: int, timeout_s: float = 5.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if not process_alive(pid):
            return True
        time.sleep(0.05)
    return False


def test_server_listens_on_loopback_only(viewer: Viewer) -> None:
    sockets = listening_sockets(viewer.pid)
    assert len(sockets) == 2  # the web server and the ZMQ socket
    assert {address for address, _ in sockets} == {"127.0.0.1"}


def test_reported_urls_are_the_listening_ports(viewer: Viewer) -> None:
    ports = {port for _, port in listening_sockets(viewer.pid)}
    assert viewer.url == f"http://127.0.0.1:{viewer.port}/static/"
    assert viewer.port in ports
    assert _port_of(viewer.zmq_url) in ports
    assert viewer.zmq_url.startswith("tcp://127.0.0.1:")


def test_web_server_answers_on_loopback(viewer: Viewer) -> None:
    with socket.create_connection(("127.0.0.1", viewer.port), timeout=5) as conn:
        conn.sendall(b"GET /static/ HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n")
        reply = conn.recv(200)
    assert reply.startswith(b"HTTP/1.1 200")


def _upgrade(port: int, host: str) -> bytes:
    """The status line of a websocket upgrade to the viewer, sent with Host ``host``."""
    request = (
        f"GET / HTTP/1.1\r\nHost: {host}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
        "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n"
    )
    with socket.create_connection(("127.0.0.1", port), timeout=5) as conn:
        conn.sendall(request.encode())
        return conn.recv(200).split(b"\r\n")[0]


def test_the_websocket_refuses_a_host_that_is_not_this_machine(viewer: Viewer) -> None:
    """DNS rebinding: a page of evil.example that made its name resolve to 127.0.0.1."""
    assert _upgrade(viewer.port, f"evil.example:{viewer.port}") == b"HTTP/1.1 403 Forbidden"
    assert _upgrade(viewer.port, f"127.0.0.1.evil.example:{viewer.port}").startswith(
        b"HTTP/1.1 403"
    )
    for host in (f"127.0.0.1:{viewer.port}", f"localhost:{viewer.port}"):
        assert _upgrade(viewer.port, host) == b"HTTP/1.1 101 Switching Protocols", host


def test_the_page_refuses_a_host_that_is_not_this_machine(viewer: Viewer) -> None:
    with socket.create_connection(("127.0.0.1", viewer.port), timeout=5) as conn:
        conn.sendall(b"GET /static/ HTTP/1.0\r\nHost: evil.example\r\n\r\n")
        assert conn.recv(200).startswith(b"HTTP/1.1 403")


def test_web_server_refuses_other_addresses(viewer: Viewer) -> None:
    address = non_loopback_ipv4()
    if address is None:
        pytest.skip("this host has no non-loopback IPv4 address to try")
    with pytest.raises(ConnectionRefusedError):
        socket.create_connection((address, viewer.port), timeout=5).close()


def test_port_moves_when_taken() -> None:
    holder: socket.socket | None = socket.socket()
    try:
        holder.bind(("127.0.0.1", 7000))
        holder.listen()
    except OSError:  # taken by someone else: as good for this test
        holder.close()
        holder = None
    try:
        with Viewer() as v:
            assert v.port != 7000
            assert v.port in {port for _, port in listening_sockets(v.pid)}
    finally:
        if holder is not None:
            holder.close()


def test_a_port_that_cannot_be_bound_is_one_clear_error() -> None:
    with socket.socket() as holder:
        holder.bind(("127.0.0.1", 0))
        holder.listen()
        port = holder.getsockname()[1]
        before = child_pids()
        with pytest.raises(ViewerError, match=rf"cannot listen on 127\.0\.0\.1:{port}: .*in use"):
            Viewer(port=port)
    assert child_pids() <= before  # the failed server is gone


@pytest.mark.parametrize("port", [0, -1, 70000, "7000"])
def test_bad_port_values(port: object) -> None:
    with pytest.raises(ViewerError, match=r"port must be an integer in 1\.\.65535"):
        Viewer(port=port)  # type: ignore[arg-type]


def test_close_stops_the_server_and_is_idempotent() -> None:
    v = Viewer()
    pid = v.pid
    assert v.is_running()
    v.close()
    v.close()
    assert v.closed and not v.is_running()
    assert not process_alive(pid)
    with pytest.raises(ViewerError, match="closed"):
        v["x"].delete()


def test_context_manager_closes_on_error() -> None:
    with pytest.raises(RuntimeError, match="boom"), Viewer() as v:
        pid = v.pid
        raise RuntimeError("boom")
    assert not process_alive(pid)


def test_serve_forever_returns_on_ctrl_c() -> None:
    v = Viewer()
    pid = v.pid
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    t0 = time.monotonic()
    v.serve_forever(poll_s=0.05)
    assert time.monotonic() - t0 < 5
    assert v.closed and not process_alive(pid)


_CHILD = textwrap.dedent(
    """
    import sys
    from biped9.viz import Viewer
    v = Viewer()
    print(v.pid, flush=True)
    if sys.argv[1] == "serve":
        v.serve_forever(poll_s=0.05)
        print("closed", flush=True)
    elif sys.argv[1] == "hang":
        import time
        time.sleep(60)
    # "exit": leave without closing; atexit stops the server
    """
)


def _run_child(mode: str) -> tuple[subprocess.Popen[str], int]:
    proc = subprocess.Popen([sys.executable, "-c", _CHILD, mode], stdout=subprocess.PIPE, text=True)
    assert proc.stdout is not None
    line = proc.stdout.readline()
    assert line.strip().isdigit(), f"child printed {line!r}"
    return proc, int(line)


def test_ctrl_c_in_a_script_stops_the_server() -> None:
    proc, server = _run_child("serve")
    time.sleep(0.5)  # into serve_forever (the pid is printed just before)
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=10)
    assert proc.returncode == 0 and "closed" in out
    assert _wait_gone(server)


def test_exit_without_close_stops_the_server() -> None:
    proc, server = _run_child("exit")
    assert proc.wait(timeout=10) == 0
    assert _wait_gone(server)


def test_killed_parent_leaves_no_server() -> None:
    proc, server = _run_child("hang")
    proc.kill()  # SIGKILL: no atexit, no finally; the server notices its parent is gone
    proc.wait(timeout=10)
    assert _wait_gone(server, timeout_s=5.0)


def test_jupyter_cell_embeds_the_url(viewer: Viewer) -> None:
    cell = viewer.jupyter_cell(height=300)
    assert viewer.url in cell.data and "300px" in cell.data
    assert viewer.url in viewer._repr_html_()


def test_render_static_inlines_the_scene(viewer: Viewer) -> None:
    viewer["biped9_test/box"].set_object(meshcat.geometry.Box([0.1, 0.1, 0.1]))
    cell = viewer.render_static()
    assert "srcdoc=" in cell.data and "MeshCat.Viewer" in cell.data
    viewer["biped9_test"].delete()


def test_repr(viewer: Viewer) -> None:
    assert repr(viewer) == f"Viewer({viewer.url})"
