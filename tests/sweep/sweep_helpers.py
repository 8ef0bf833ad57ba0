"""Helpers of the sweep tests: a cheap stand-in for the walk, for tests about the machinery
(storing, resuming, refusing), not the physics. It runs in threads of the test process (a
ThreadPoolExecutor), where monkeypatching reaches it; the tests that must use the real walk
(determinism across executors, the CLI killed and resumed) use real processes."""

from __future__ import annotations

import contextlib
import socket
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

from walk_fakes import fake_result

from biped9.sim.config import WalkConfig
from biped9.sim.simulator import WalkResult


@dataclass
class FakeWalk:
    """The stand-in walk: counts its calls and the most that ran at once; can be told to fail.

    Called as `biped9.sim.plants.walk_on` is, with the plant first; ``plants`` counts them.
    """

    fail: Callable[[WalkConfig], BaseException | None] = lambda config: None
    calls: int = 0
    plants: dict[str, int] = field(default_factory=dict)
    running: int = 0
    most_running: int = 0
    lock: threading.Lock = field(default_factory=threading.Lock)

    def __call__(self, plant: str, config: WalkConfig) -> WalkResult:
        with self.lock:
            self.calls += 1
            self.plants[plant] = self.plants.get(plant, 0) + 1
            self.running += 1
            self.most_running = max(self.most_running, self.running)
        try:
            error = self.fail(config)
            if error is not None:
                raise error
            return fake_result(config)
        finally:
            with self.lock:
                self.running -= 1


def row_files(out_dir: Path) -> dict[str, int]:
    """Stored row file name -> modification time [ns] (not the temp files of rows being written)."""
    rows = (out_dir / "rows").glob("*.parquet")
    return {p.name: p.stat().st_mtime_ns for p in rows if not p.name.startswith(".tmp-")}


@contextlib.contextmanager
def server(kind: str) -> Iterator[str]:
    """A TCP server on 127.0.0.1 that accepts and never answers ("silent"), or answers as a web
    server ("http"); yields its address."""
    listener = socket.create_server(("127.0.0.1", 0))
    held: list[socket.socket] = []

    def serve() -> None:
        with contextlib.suppress(OSError):
            while True:
                connection, _ = listener.accept()
                held.append(connection)
                if kind == "http":
                    connection.sendall(b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n")

    threading.Thread(target=serve, daemon=True).start()
    try:
        yield f"tcp://127.0.0.1:{listener.getsockname()[1]}"
    finally:
        listener.close()
        for connection in held:
            connection.close()
