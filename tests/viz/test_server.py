"""The meshcat server process: which Host headers name this machine."""

from __future__ import annotations

import pytest

from biped9.viz._server import host_is_local


@pytest.mark.parametrize(
    "host", ["127.0.0.1", "127.0.0.1:7000", "localhost:7001", "LOCALHOST", "[::1]:7000"]
)
def test_this_machine(host: str) -> None:
    assert host_is_local(host)


@pytest.mark.parametrize(
    "host",
    [
        "evil.example",
        "evil.example:7000",
        "127.0.0.1.evil.example:7000",
        "10.0.0.5:7000",
        "[::2]:7000",
        "",
    ],
)
def test_other_machines(host: str) -> None:
    assert not host_is_local(host)
