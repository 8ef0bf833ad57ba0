"""The paper's two experiments (Section 5) and the table that sets our numbers beside its own.

1. 45 % uncertainty (Figs. 6-9): the controller assumes em = eI = 0.45, el = 0.10, ed = 0.20
   (`PAPER_ERRORS`) and the true robot is drawn inside that box, (a) uniformly from a seed,
   built symmetric (`UncertaintyModel`), and (b) at its upper corner. The paper reports a mean
   tracking error of 0.017 rad in step 1 and 0.062 rad in step 2.
2. 200 % mass and inertia error (Fig. 10): the true masses and inertias are x3 while the
   controller still assumes 45 %; the paper says it still walks.

The nominal robot is run too, as the reference point.
"""

from __future__ import annotations

import csv
from concurrent.futures import Executor, ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from biped9.model.parameters import RobotParameters, nominal_parameters
from biped9.model.perturb import draw_parameters
from biped9.model.uncertainty import PAPER_ERRORS, ParameterErrors, UncertaintyModel
from biped9.sim.config import WalkConfig
from biped9.sim.metrics import StepMetrics
from biped9.sim.simulator import WalkResult, walk

#: The paper's mean tracking errors under 45 % uncertainty [rad], steps 1 and 2 (Section 5).
PAPER_STEP_ERRORS_RAD = (0.017, 0.062)


@dataclass(frozen=True)
class Experiment:
    """One closed-loop walk of the reproduction: a name, what the paper says, the true robot."""

    name: str
    description: str
    paper: str
    uncertainty: UncertaintyModel
    seed: int
    steps: int

    def true_parameters(self, nominal: RobotParameters) -> RobotParameters:
        """The plant of this experiment."""
        return draw_parameters(nominal, self.uncertainty, self.seed)


def experiments(steps: int = 5, long_steps: int = 10, seed: int = 0) -> tuple[Experiment, ...]:
    """The walks `reproduce` runs."""
    step_errors = f"{PAPER_STEP_ERRORS_RAD[0]} / {PAPER_STEP_ERRORS_RAD[1]} rad"
    return (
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


def run_experiment(experiment: Experiment) -> WalkResult:
    """Walk one experiment under the paper's sliding-mode controller (a pure function)."""
    nominal = nominal_parameters()
    config = WalkConfig(
        steps=experiment.steps,
        controller="smc",
        true_params=experiment.true_parameters(nominal),
        nominal_params=nominal,
    )
    return walk(config)


def table_rows(
    results: dict[str, WalkResult], chosen: tuple[Experiment, ...]
) -> list[dict[str, str]]:
    """One row per experiment: status, steps, per-step mean/max errors next to the paper's."""
    rows = []
    for experiment in chosen:
        metrics = results[experiment.name].metrics
        steps = metrics.steps

        def step_error(index: int, kind: str, steps: tuple[StepMetrics, ...] = steps) -> str:
            if index >= len(steps):
                return "-"
            return f"{getattr(steps[index], kind):.4f}"

        rows.append(
            {
                "experiment": experiment.name,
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


def reproduce(
    out_dir: str | Path,
    steps: int = 5,
    long_steps: int = 10,
    seed: int = 0,
    executor: Executor | None = None,
) -> tuple[list[dict[str, str]], dict[str, WalkResult]]:
    """Run the experiments and write table.md, table.csv and the figures into ``out_dir``.

    Args:
        out_dir: output directory (created).
        steps: steps of the 45 % walks (the paper shows two steps of 5 s of walking).
        long_steps: steps of the 200 % walk.
        seed: seed of the uniform draw.
        executor: where to run the walks (default: a process pool over the cores).

    Returns:
        (the table rows, the walk results by experiment name).
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    chosen = experiments(steps, long_steps, seed)
    own = executor is None
    pool = ProcessPoolExecutor() if executor is None else executor
    try:
        results = dict(zip((e.name for e in chosen), pool.map(run_experiment, chosen), strict=True))
    finally:
        if own:
            pool.shutdown()
    rows = table_rows(results, chosen)
    (out / "table.md").write_text(markdown_table(rows) + "\n")
    with (out / "table.csv").open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    write_figures(out, results, chosen)
    return rows, results


def write_figures(
    out: Path, results: dict[str, WalkResult], chosen: tuple[Experiment, ...]
) -> list[Path]:
    """Figs. 6-9 of the 45 % upper-corner walk, Fig. 10 of the 200 % walk, as PNG."""
    import matplotlib.pyplot as plt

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
    by_name = {e.name: e for e in chosen}
    paths = []
    main, heavy = results["45% upper"], results["200% mass+inertia"]
    assert main.trajectory is not None and heavy.trajectory is not None
    figures = {
        "fig6_angles.png": plot_angles(
            main.trajectory, coords, "Joint angles and references, 45 % upper corner (cf. Fig. 6)"
        ),
        "fig7_errors.png": plot_errors(
            main.trajectory, coords, "Tracking errors, 45 % upper corner (cf. Fig. 7)"
        ),
        "fig8_torques.png": plot_torques(
            main.trajectory, coords, "Driving torques, 45 % upper corner (cf. Fig. 8)"
        ),
        "fig9_stick.png": plot_stick(
            main.trajectory,
            Robot(by_name["45% upper"].true_parameters(nominal)),
            title="Stick diagram, 45 % upper corner (cf. Fig. 9)",
        ),
        "fig10_errors_200.png": plot_errors(
            heavy.trajectory, coords, "Tracking errors, masses and inertias x3 (cf. Fig. 10)"
        ),
        "ground_reaction_45.png": plot_ground_reaction(
            main.trajectory, "Ground reaction, 45 % upper corner"
        ),
    }
    for name, figure in figures.items():
        figure.savefig(out / name, dpi=110)
        plt.close(figure)
        paths.append(out / name)
    return paths
