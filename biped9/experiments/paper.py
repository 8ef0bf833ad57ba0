"""The paper's two experiments (Section 5) and the table that sets our numbers beside its own.

1. 45 % uncertainty (Figs. 6-9): the controller assumes em = eI = 0.45, el = 0.10, ed = 0.20
   (`PAPER_ERRORS`) and the true robot is drawn inside that box, (a) uniformly from a seed,
   built symmetric (`UncertaintyModel`), and (b) at its upper corner. The paper reports a mean
   tracking error of 0.017 rad in step 1 and 0.062 rad in step 2.
2. 200 % mass and inertia error (Fig. 10): the true masses and inertias are x3 while the
   controller still assumes 45 %; the paper says it still walks.

The nominal robot is run too, as the reference point. Each walk runs on the ideal plant
(biped9's exact hybrid model, the paper's), on MuJoCo's floor, or on both side by side
(`biped9.sim.plants`).
"""

from __future__ import annotations

import csv
import io
from collections.abc import Callable
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from biped9.errors import ParameterError
from biped9.model.parameters import RobotParameters, nominal_parameters
from biped9.model.perturb import draw_parameters
from biped9.model.uncertainty import PAPER_ERRORS, ParameterErrors, UncertaintyModel
from biped9.outputs import Writer, check_output_dir, png_writer, write_files
from biped9.sim.config import WalkConfig
from biped9.sim.metrics import StepMetrics
from biped9.sim.plants import PLANTS, check_plant, require_plant, walk_on
from biped9.sim.simulator import WalkResult

#: The paper's mean tracking errors under 45 % uncertainty [rad], steps 1 and 2 (Section 5).
PAPER_STEP_ERRORS_RAD = (0.017, 0.062)


#: The ``--plant`` choices of `reproduce`: one plant, or both side by side.
PLANT_CHOICES = (*PLANTS, "both")


def plants_of(choice: str) -> tuple[str, ...]:
    """The plants a `PLANT_CHOICES` entry stands for ("both": every plant, the ideal first).

    Raises:
        UnknownNameError: for another choice.
    """
    return PLANTS if choice == "both" else (check_plant(choice),)


@dataclass(frozen=True)
class Experiment:
    """One walk of the reproduction: a name, what the paper says, the true robot, the plant."""

    name: str
    description: str
    paper: str
    uncertainty: UncertaintyModel
    seed: int
    steps: int
    plant: str = "ideal"

    def __post_init__(self) -> None:
        check_plant(self.plant)
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ParameterError(f"seed must be an integer >= 0, got {self.seed!r}")
        if self.steps < 1:
            raise ParameterError(f"{self.name}: a walk needs at least one step, got {self.steps}")

    @property
    def key(self) -> str:
        """The walk's key in `run_experiments`' results: its name, and the plant if not ideal."""
        return self.name if self.plant == "ideal" else f"{self.name} on {self.plant}"

    def true_parameters(self, nominal: RobotParameters) -> RobotParameters:
        """The plant of this experiment."""
        return draw_parameters(nominal, self.uncertainty, self.seed)


def experiments(
    steps: int = 5, long_steps: int = 10, seed: int = 0, plants: tuple[str, ...] = ("ideal",)
) -> tuple[Experiment, ...]:
    """The walks `reproduce` runs: each of the paper's on each of ``plants``, side by side.

    Args:
        steps: steps of the nominal and 45 % walks (>= 2: the table compares steps 1 and 2).
        long_steps: steps of the 200 % walk (>= 1).
        seed: seed of the uniform draw (>= 0).
        plants: the plants (`biped9.sim.plants.PLANTS`; `plants_of` reads ``--plant``).

    Raises:
        ParameterError: for fewer steps or a negative seed.
        UnknownNameError: for an unknown plant.
    """
    if steps < 2:
        raise ParameterError(
            f"the 45 % walks need >= 2 steps (the table compares steps 1 and 2), got {steps}"
        )
    step_errors = f"{PAPER_STEP_ERRORS_RAD[0]} / {PAPER_STEP_ERRORS_RAD[1]} rad"
    walks = (
        Experiment(
            "nominal",
            "true robot = Table I",
            "-",
            UncertaintyModel(ParameterErrors(), "upper"),
            seed,
            steps,
        ),
        Experiment(
            "45% uniform",
            f"45/45/10/20 % box, uniform symmetric draw, seed {seed}",
            step_errors,
            UncertaintyModel(PAPER_ERRORS, "uniform"),
            seed,
            steps,
        ),
        Experiment(
            "45% upper",
            "45/45/10/20 % box, every parameter at its upper bound",
            step_errors,
            UncertaintyModel(PAPER_ERRORS, "upper"),
            seed,
            steps,
        ),
        Experiment(
            "200% mass+inertia",
            "true masses and inertias x3, controller assumes 45 %",
            "walks (Fig. 10)",
            UncertaintyModel(ParameterErrors(mass=2.0, inertia=2.0), "upper"),
            seed,
            long_steps,
        ),
    )
    if not plants or len(set(plants)) != len(plants):
        raise ParameterError(f"expected one or more plants, each once, got {plants!r}")
    return tuple(replace(walk, plant=plant) for walk in walks for plant in plants)


def run_experiment(experiment: Experiment) -> WalkResult:
    """Walk one experiment under the paper's sliding-mode controller (a pure function)."""
    nominal = nominal_parameters()
    config = WalkConfig(
        steps=experiment.steps,
        controller="smc",
        true_params=experiment.true_parameters(nominal),
        nominal_params=nominal,
    )
    return walk_on(experiment.plant, config)


def table_rows(
    results: dict[str, WalkResult], chosen: tuple[Experiment, ...]
) -> list[dict[str, str]]:
    """One row per walk: plant, status, steps, per-step mean/max errors next to the paper's."""
    rows = []
    for experiment in chosen:
        metrics = results[experiment.key].metrics
        steps = metrics.steps

        def step_error(index: int, kind: str, steps: tuple[StepMetrics, ...] = steps) -> str:
            if index >= len(steps):
                return "-"
            return f"{getattr(steps[index], kind):.4f}"

        rows.append(
            {
                "experiment": experiment.name,
                "plant": experiment.plant,
                "true robot": experiment.description,
                "status": metrics.status,
                "steps walked": f"{metrics.steps_completed}/{experiment.steps}",
                "step 1 mean err [rad]": step_error(0, "mean_abs_error_rad"),
                "step 2 mean err [rad]": step_error(1, "mean_abs_error_rad"),
                "step 1 max err [rad]": step_error(0, "max_abs_error_rad"),
                "step 2 max err [rad]": step_error(1, "max_abs_error_rad"),
                "paper": experiment.paper,
                "distance [m]": f"{metrics.distance_m:.3f}",
                "why not ok": metrics.reason,
            }
        )
    return rows


def markdown_table(rows: list[dict[str, str]]) -> str:
    """The rows as a markdown table."""
    header = list(rows[0])
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row[h].replace("|", "/") for h in header) + " |" for row in rows]
    return "\n".join(lines)


def run_experiments(
    chosen: tuple[Experiment, ...],
    executor: Executor | None = None,
    progress: Callable[[str], None] | None = None,
) -> dict[str, WalkResult]:
    """Walk the experiments, at once on ``executor`` (default: a process pool over the cores).

    Args:
        chosen: the experiments (`experiments`).
        executor: where to run the walks.
        progress: called with a walk's `Experiment.key` when it is done.

    Returns:
        the walk results by `Experiment.key`, in the order of ``chosen``.
    """
    own = executor is None
    pool = ProcessPoolExecutor() if executor is None else executor
    try:
        futures = {pool.submit(run_experiment, e): e.key for e in chosen}
        done = {}
        for future in as_completed(futures):
            done[futures[future]] = future.result()
            if progress is not None:
                progress(futures[future])
    finally:
        if own:
            pool.shutdown(cancel_futures=True)
    return {e.key: done[e.key] for e in chosen}


def reproduce(
    out_dir: str | Path,
    steps: int = 5,
    long_steps: int = 10,
    seed: int = 0,
    executor: Executor | None = None,
    *,
    plants: tuple[str, ...] = ("ideal",),
    animation: bool = True,
    progress: Callable[[str], None] | None = None,
) -> tuple[list[dict[str, str]], dict[str, WalkResult]]:
    """Run the experiments; write the table, the figures and the animation into ``out_dir``.

    ``out_dir`` is checked before the walks; its files are written whole or not at all
    (`biped9.outputs.write_files`).

    Args:
        out_dir: output directory (created).
        steps: steps of the 45 % walks (the paper shows two steps of 5 s of walking).
        long_steps: steps of the 200 % walk.
        seed: seed of the uniform draw.
        executor: where to run the walks (default: a process pool over the cores).
        plants: the plants every walk runs on (the MuJoCo plant's figures and animation are
            written with the suffix ``_mujoco``).
        animation: also write animation.html (the 45 % upper-corner walk; needs meshcat).
        progress: called with a walk's `Experiment.key` when it is done.

    Returns:
        (the table rows, the walk results by `Experiment.key`).

    Raises:
        ParameterError: for fewer steps or a negative seed (before anything runs).
        UnknownNameError: for an unknown plant (before anything runs).
        OutputError: for an output directory that cannot be written (checked before the walks)
            or a file that cannot be written (``out_dir`` is then as it was).
        MissingDependencyError: with ``animation`` and no meshcat, or the MuJoCo plant and no
            mujoco (before the walks).
    """
    chosen = experiments(steps, long_steps, seed, plants)
    check_output_dir(out_dir)
    for plant in plants:
        require_plant(plant)  # before the walks, not in each worker
    if animation:
        from biped9.viz._deps import require

        require("meshcat", "viz")  # before the walks, not after
    results = run_experiments(chosen, executor, progress)
    rows = table_rows(results, chosen)
    write_files(out_dir, result_writers(rows, results, chosen, animation))
    return rows, results


def _csv(rows: list[dict[str, str]]) -> str:
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)
    return text.getvalue()


def result_writers(
    rows: list[dict[str, str]],
    results: dict[str, WalkResult],
    chosen: tuple[Experiment, ...],
    animation: bool = True,
) -> dict[str, Writer]:
    """What `reproduce` writes, by file name: table.md, table.csv, the figures, animation.html.

    Figs. 6-9 are of the 45 % upper-corner walk, Fig. 10 of the 200 % walk; those of a plant
    other than the ideal one carry its name (``fig6_angles_mujoco.png``, ...).
    """
    table, table_csv = markdown_table(rows) + "\n", _csv(rows)
    writers: dict[str, Writer] = {
        "table.md": lambda path: path.write_text(table),
        "table.csv": lambda path: path.write_text(table_csv),
    }
    for plant in dict.fromkeys(e.plant for e in chosen):
        walks = {e.name: e for e in chosen if e.plant == plant}
        suffix = "" if plant == "ideal" else f"_{plant}"
        writers.update(_plant_writers(walks, results, suffix, animation))
    return writers


def _plant_writers(
    walks: dict[str, Experiment], results: dict[str, WalkResult], suffix: str, animation: bool
) -> dict[str, Writer]:
    """The figures (and the animation) of one plant's walks, by experiment name."""
    from biped9.model.robot import Robot
    from biped9.plots.walk import (
        plot_angles,
        plot_errors,
        plot_ground_reaction,
        plot_stick,
        plot_torques,
    )

    nominal = nominal_parameters()
    coords = nominal.paper_coordinates
    upper_walk = walks["45% upper"]
    main = results[upper_walk.key].trajectory
    heavy = results[walks["200% mass+inertia"].key].trajectory
    assert main is not None and heavy is not None
    upper = Robot(upper_walk.true_parameters(nominal))
    on = "" if not suffix else f", on {upper_walk.plant}"
    figures: dict[str, Callable[[], Any]] = {
        "fig6_angles": lambda: plot_angles(
            main, coords, f"Joint angles and references, 45 % upper corner{on} (cf. Fig. 6)"
        ),
        "fig7_errors": lambda: plot_errors(
            main, coords, f"Tracking errors, 45 % upper corner{on} (cf. Fig. 7)"
        ),
        "fig8_torques": lambda: plot_torques(
            main, coords, f"Driving torques, 45 % upper corner{on} (cf. Fig. 8)"
        ),
        "fig9_stick": lambda: plot_stick(
            main, upper, title=f"Stick diagram, 45 % upper corner{on} (cf. Fig. 9)"
        ),
        "fig10_errors_200": lambda: plot_errors(
            heavy, coords, f"Tracking errors, masses and inertias x3{on} (cf. Fig. 10)"
        ),
        "ground_reaction_45": lambda: plot_ground_reaction(
            main, f"Ground reaction, 45 % upper corner{on}"
        ),
    }
    writers = {f"{name}{suffix}.png": png_writer(figure) for name, figure in figures.items()}
    if animation:
        from biped9.viz import animation_html

        writers[f"animation{suffix}.html"] = lambda path: path.write_text(
            animation_html(upper, main.t, main.q_world, main.support)
        )
    return writers
