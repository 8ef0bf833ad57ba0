"""The sweep scripts run, on threads with the stand-in walk (their physics is the CLI's)."""

from __future__ import annotations

import contextlib
import runpy
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

SCRIPTS = Path(__file__).resolve().parents[2] / "scripts"


def load(name: str) -> dict:
    return runpy.run_path(str(SCRIPTS / name), run_name="not_main")


@pytest.mark.slow
def test_sweep_robustness_writes_the_table(
    tmp_path: Path, cli_on_threads, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "robust"
    args = ["--out", str(out), "--samples", "2", "--steps", "1", "--no-progress"]
    assert load("sweep_robustness.py")["main"](args) == 0
    text = (out / "robustness.md").read_text()
    assert "| level | smc | computed-torque | pd |" in text
    for level in ("0 %", "45 %", "100 %", "200 %"):
        assert f"| {level} | 100 % of" in text
    assert "| 0 % | 100 % of 1 (" in text and "| 200 % | 100 % of 2 (" in text
    assert cli_on_threads.calls == 3 + 3 * 2 * 3 + 1  # and the worst case, recorded
    assert text in capsys.readouterr().out


def test_bench_sweep_reports_rates_and_speedup(
    fake_walk, capsys: pytest.CaptureFixture[str]
) -> None:
    @contextlib.contextmanager
    def threads(workers: int) -> Iterator[ThreadPoolExecutor]:
        with ThreadPoolExecutor(max_workers=workers) as pool:
            yield pool

    bench = load("bench_sweep.py")
    bench["main"].__globals__["local_pool"] = threads
    assert bench["main"](["--cases", "6", "--steps", "1", "--workers", "1,2"]) == 0
    out = capsys.readouterr().out
    assert "6 cases: smc, level 0, 1 steps" in out
    assert "speed-up 1 -> 2 workers: steady" in out
    assert "target: 1000 cases in <= 3 min = 333 cases/min" in out
