"""The sweep scripts run, on threads with the stand-in walk (their physics is the CLI's)."""

from __future__ import annotations

import contextlib
import json
import runpy
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pandas as pd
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
    header = "| mass, inertia error | smc, filtered | smc, unfiltered | computed-torque, filtered |"
    assert header in text
    for level in ("0 %", "45 %", "100 %", "200 %"):
        assert f"| {level} | 100 % of" in text
    assert "| 0 % | 100 % of 1 (" in text and "| 200 % | 100 % of 2 (" in text
    # per filter: 3 nominal cases, 3 controllers x 2 robots at each of 3 levels
    walks = 2 * (3 + 3 * 3 * 2)
    assert walks <= cli_on_threads.calls <= walks + 8  # and each sweep's worst case, recorded
    assert text in capsys.readouterr().out
    # each level is the box e,e,0.1,0.2 (the paper's lengths and c.o.g. distances), at level 1
    definition = json.loads((out / "unfiltered" / "e2" / "manifest.json").read_text())["definition"]
    assert definition["box"] == {"mass": 2.0, "inertia": 2.0, "length": 0.1, "com": 0.2}
    assert definition["levels"] == [1.0] and definition["settings"]["contact_filter"] is False
    filtered = json.loads((out / "filtered" / "e0" / "manifest.json").read_text())["definition"]
    assert filtered["levels"] == [0.0] and filtered["settings"]["contact_filter"] is True
    summary = pd.read_csv(out / "robustness.csv")
    assert set(summary["filter"]) == {"filtered", "unfiltered"}
    assert sorted(set(summary["level"])) == [0.0, 0.45, 1.0, 2.0]


def test_sweep_mismatch_writes_the_curve(
    tmp_path: Path, cli_on_threads, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "mismatch"
    args = ["--out", str(out), "--mismatches", "0,0.05", "--samples", "3", "--steps", "1"]
    assert load("sweep_mismatch.py")["main"]([*args, "--no-progress"]) == 0
    text = (out / "mismatch.md").read_text()
    assert "| 0 % | 1/1, 100 % (" in text  # no mismatch at level 0: the nominal robot alone
    assert "| 5 % | 3/3, 100 % (" in text  # a mismatch draws a robot per seed
    assert "- smc: tolerates (success >= 95 %) a mismatch up to 5 %" in text
    assert (out / "mismatch.png").stat().st_size > 0
    definition = json.loads((out / "m0.05" / "manifest.json").read_text())["definition"]
    assert definition["mismatch"] == 0.05 and definition["levels"] == [0.0]
    assert text in capsys.readouterr().out


def test_a_mismatch_is_tolerated_up_to_the_first_that_fails() -> None:
    tolerated = load("sweep_mismatch.py")["tolerated"]
    summary = pd.DataFrame(
        {
            "controller": ["smc"] * 4,
            "mismatch": [0.0, 0.02, 0.05, 0.1],
            "success_rate": [1.0, 0.95, 0.9, 1.0],
        }
    )
    assert tolerated(summary, "smc") == 0.02  # 10 % succeeding again does not count
    assert tolerated(summary.assign(success_rate=0.5), "smc") is None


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
    # the workers' peak memory (here the test's own process, whose threads ran the cases)
    memory = [
        float(line.split(" MB")[0].split()[-1]) for line in out.splitlines() if " MB " in line
    ]
    assert len(memory) == 2 and all(50 < m < 20_000 for m in memory)


@pytest.mark.slow
def test_sweep_robustness_with_stability_writes_the_margin(
    tmp_path: Path, cli_on_threads, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``--stability --controllers smc --filters filtered``: one sweep per level, of SMC with
    the filter, whose ok walks are analysed (here by `FakeAnalysis`), and the margin table."""
    from test_sweep_stability import FakeAnalysis

    fake = FakeAnalysis()
    monkeypatch.setattr("biped9.sweep.stability_columns.analyze_biped", fake)
    out = tmp_path / "margin"
    args = ["--out", str(out), "--samples", "2", "--steps", "1", "--controllers", "smc"]
    args += ["--filters", "filtered", "--stability", "--no-progress", "--no-plots"]
    assert load("sweep_robustness.py")["main"](args) == 0
    assert sorted(p.name for p in (out / "filtered").iterdir()) == ["e0", "e0.45", "e1", "e2"]
    assert not (out / "unfiltered").exists()
    assert len(fake.basins) == 1 + 3 * 2  # every walk of the stand-in is ok
    summary = pd.read_csv(out / "margin.csv")
    assert summary["analysed"].tolist() == [1, 2, 2, 2]
    text = (out / "margin.md").read_text()
    assert "| 200 % | smc | filtered | 2 | 2 | 2 |" in text
    assert (out / "margin.png").stat().st_size > 10_000
    with pytest.raises(SystemExit):
        load("sweep_robustness.py")["main"](["--out", str(out), "--filters", "wet"])
