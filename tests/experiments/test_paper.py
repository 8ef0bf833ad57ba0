"""The paper's experiments: what they walk, the table beside the paper's, the files written."""

from __future__ import annotations

import csv
import errno
import os
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest
from walk_fakes import StandInWalk

from biped9.errors import OutputError, ParameterError, UnknownNameError
from biped9.experiments.paper import (
    PAPER_STEP_ERRORS_RAD,
    experiments,
    markdown_table,
    plants_of,
    reproduce,
    run_experiments,
    table_rows,
)
from biped9.model import nominal_parameters

FILES = {
    "table.md",
    "table.csv",
    "fig6_angles.png",
    "fig7_errors.png",
    "fig8_torques.png",
    "fig9_stick.png",
    "fig10_errors_200.png",
    "ground_reaction_45.png",
    "animation.html",
}


def test_the_experiments_are_the_paper_s() -> None:
    nominal, uniform, upper, heavy = experiments(steps=3, long_steps=7, seed=4)
    assert [e.name for e in (nominal, uniform, upper, heavy)] == [
        "nominal",
        "45% uniform",
        "45% upper",
        "200% mass+inertia",
    ]
    table1 = nominal_parameters()
    assert nominal.true_parameters(table1) == table1
    box = uniform.uncertainty.errors
    assert (box.mass, box.length, box.com) == (0.45, 0.10, 0.20)
    assert (uniform.uncertainty.draw, uniform.seed, uniform.steps) == ("uniform", 4, 3)
    assert upper.uncertainty.draw == "upper" and upper.uncertainty.errors == box
    heavy_box = heavy.uncertainty.errors
    assert (heavy_box.mass, heavy_box.inertia, heavy_box.length) == (2.0, 2.0, 0.0)
    assert heavy.steps == 7
    # x3 masses at the upper corner of a 200 % error
    assert heavy.true_parameters(table1).total_mass == pytest.approx(3 * table1.total_mass)
    assert f"{PAPER_STEP_ERRORS_RAD[0]} / {PAPER_STEP_ERRORS_RAD[1]} rad" == uniform.paper


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"steps": 1}, r"the 45 % walks need >= 2 steps .*got 1"),
        ({"long_steps": 0}, "200% mass\\+inertia: a walk needs at least one step, got 0"),
        ({"seed": -1}, "seed must be an integer >= 0, got -1"),
    ],
)
def test_bad_settings_are_refused(kwargs: dict[str, int], message: str) -> None:
    with pytest.raises(ParameterError, match=message):
        experiments(**kwargs)


def test_the_table_puts_our_errors_beside_the_paper_s(stand_in_experiments: StandInWalk) -> None:
    stand_in_experiments.status = lambda config: "ok" if config.steps == 2 else "scuffed"
    chosen = experiments(steps=2, long_steps=1)
    with ThreadPoolExecutor(2) as pool:
        results = run_experiments(chosen, pool)
    rows = table_rows(results, chosen)
    assert [row["experiment"] for row in rows] == [e.name for e in chosen]
    upper = rows[2]
    step1 = results["45% upper"].metrics.steps[0]
    assert upper["step 1 mean err [rad]"] == f"{step1.mean_abs_error_rad:.4f}"
    assert upper["paper"] == "0.017 / 0.062 rad" and upper["steps walked"] == "2/2"
    heavy = rows[3]
    assert heavy["status"] == "scuffed" and heavy["why not ok"] == "it fell"
    assert heavy["step 2 mean err [rad]"] == "-"  # a one-step walk has no step 2
    table = markdown_table(rows).splitlines()
    assert table[0].startswith("| experiment | plant | true robot | status |")
    assert len(table) == 2 + len(rows)


@pytest.mark.slow
def test_reproduce_writes_every_file_and_reports_each_walk(
    tmp_path: Path, stand_in_experiments: StandInWalk
) -> None:
    done: list[str] = []
    rows, results = reproduce(tmp_path / "out", steps=2, long_steps=1, progress=done.append)
    assert sorted(done) == sorted(results) and len(done) == 4
    assert {p.name for p in (tmp_path / "out").iterdir()} == FILES
    with (tmp_path / "out" / "table.csv").open() as handle:
        assert list(csv.DictReader(handle)) == rows
    assert (tmp_path / "out" / "table.md").read_text() == markdown_table(rows) + "\n"
    assert "<html" in (tmp_path / "out" / "animation.html").read_text()[:2000].lower()


def test_a_bad_output_directory_is_refused_before_the_walks(
    tmp_path: Path, stand_in_experiments: StandInWalk
) -> None:
    (tmp_path / "taken").write_text("")
    with pytest.raises(OutputError, match="is a file, not a directory"):
        reproduce(tmp_path / "taken", steps=2, long_steps=1)
    assert stand_in_experiments.calls == 0


def test_a_failed_write_leaves_nothing(
    tmp_path: Path, stand_in_experiments: StandInWalk, monkeypatch: pytest.MonkeyPatch
) -> None:
    import matplotlib.figure

    def full_disk(self: object, path: object, **kwargs: object) -> None:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", full_disk)
    with pytest.raises(OutputError, match=r"fig6_angles\.png: No space left on device"):
        reproduce(tmp_path / "out", steps=2, long_steps=1, animation=False)
    assert not (tmp_path / "out").exists()


def test_both_plants_run_every_walk_side_by_side(stand_in_experiments: StandInWalk) -> None:
    chosen = experiments(steps=2, long_steps=1, plants=plants_of("both"))
    assert [(e.name, e.plant) for e in chosen[:2]] == [("nominal", "ideal"), ("nominal", "mujoco")]
    assert [e.key for e in chosen[2:4]] == ["45% uniform", "45% uniform on mujoco"]
    with ThreadPoolExecutor(2) as pool:
        results = run_experiments(chosen, pool)
    assert list(results) == [e.key for e in chosen] and len(results) == 8
    assert stand_in_experiments.plants == ["mujoco"] * 4  # the other four on the ideal plant
    rows = table_rows(results, chosen)
    assert [row["plant"] for row in rows] == ["ideal", "mujoco"] * 4
    with pytest.raises(UnknownNameError, match="unknown plant 'rubber'"):
        experiments(plants=("rubber",))
    with pytest.raises(UnknownNameError, match="unknown plant 'rubber'"):
        plants_of("rubber")
    with pytest.raises(ParameterError, match="one or more plants, each once"):
        experiments(plants=("ideal", "ideal"))


@pytest.mark.slow
def test_reproduce_on_both_plants_writes_each_plant_s_figures(
    tmp_path: Path, stand_in_experiments: StandInWalk
) -> None:
    rows, _ = reproduce(tmp_path / "out", steps=2, long_steps=1, plants=("ideal", "mujoco"))
    mujoco = {name.replace(".", "_mujoco.", 1) for name in FILES if not name.startswith("table")}
    assert {p.name for p in (tmp_path / "out").iterdir()} == FILES | mujoco
    assert len(rows) == 8


@pytest.mark.slow
def test_the_real_walks(tmp_path: Path) -> None:
    """Two-step walks on threads (one for the x3 robot): all four walk with status ok, the 45 %
    upper corner at the errors `biped9 reproduce` gives (its heel and toe kept loaded by the
    contact filter; before, its heel rose for one tick after the first landing)."""
    chosen = experiments(steps=2, long_steps=1)
    with ThreadPoolExecutor(2) as pool:
        results = run_experiments(chosen, pool)
    status = {name: result.metrics.status for name, result in results.items()}
    assert set(status.values()) == {"ok"}, status
    upper = results["45% upper"].metrics
    assert upper.steps_completed == 2 and upper.infeasible_contact_ticks == 0
    assert upper.steps[0].mean_abs_error_rad == pytest.approx(0.00672, rel=0.15)
    assert upper.steps[1].mean_abs_error_rad == pytest.approx(0.00635, rel=0.15)
