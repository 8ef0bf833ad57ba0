"""The plant's substep and its guards' dynamics, compiled around Pinocchio's library.

`events.advance` integrates a substep with the torques held, and at each state it watches it
reads the guards' dynamics (`guard_terms`): the tree's accelerations, the heights and vertical
rates of the points in the air, and the ground's force on the points on the ground
(`Plant.contact_forces`). In a mode without constraint rows (the support's toe held, the rest
of the robot free: most of a walk) both are a fixed sequence of Pinocchio calls: RK4's three
ABAs, one more ABA, forward kinematics and one RNEA, with RK4's arithmetic between them.

`_substep` (C++) makes those calls without returning to Python in between, and takes the
contact forces from the RNEA with the mode's solver (`Plant.force_solver`); `guard_terms_py`
and `substep_py`, its Python twins, make them through Pinocchio's bindings, with the same
arguments, and do the arithmetic in the same order (the forces' sums in `Plant.forces_of`, in
Python floats: no BLAS product on either path; the solver, once per mode, is LAPACK's). Forward
kinematics and RNEA are then the same compiled functions of Pinocchio's library; ABA and the
frames' placement and velocity are the same source compiled twice (in the bindings and in
`_substep`), which give the same bits where both builds do the same operations (x86-64 without
fused multiply-adds: the wheel's and this build; tests/hybrid/test_substep.py compares them on
drawn robots). Because that rests on how two builds came out, not on one function, each
kernel's calls in a process are checked against its twin until one has read the heights and the
forces (`_Compiled`); if it differs, or was compiled against another Pinocchio than the one
imported, the compiled substep is set aside with a warning and the twins run: the same results.
Modes with rows (their drift projection solves least squares with LAPACK) always take the
twins.
"""

from __future__ import annotations

import warnings

import numpy as np
import pinocchio  # loaded before the extension, which links to its libraries

from biped9 import native
from biped9.hybrid.contacts import heights_and_rates
from biped9.hybrid.integrator import rk4_step
from biped9.hybrid.plant import Plant, PlantState, forces_by_point


class _Compiled:
    """The compiled substep of this process: the extension, until it is set aside.

    Attributes:
        module: `_substep`, or None (not built, or set aside: the twins run).
        unchecked: its kernels not yet compared with their twins on a call that read heights
            and forces.
    """

    def __init__(self) -> None:
        self.module = native.load("biped9.hybrid._substep")
        self.unchecked = {"substep", "guard_terms"}
        built_for = getattr(self.module, "PINOCCHIO_VERSION", pinocchio.__version__)
        if built_for != pinocchio.__version__:
            self.set_aside(
                f"was compiled against Pinocchio {built_for}, and Pinocchio "
                f"{pinocchio.__version__} is imported (rebuild: pip install -e .)"
            )

    def set_aside(self, why: str) -> None:
        """Run the twins from now on, with a warning that says ``why``."""
        warnings.warn(
            f"biped9's compiled plant substep {why}; using its Python twins: the same results, "
            "a slower walk",
            RuntimeWarning,
            stacklevel=4,
        )
        self.module = None

    def agrees(
        self,
        name: str,
        kernel: tuple[PlantState, GuardTerms],
        twin: tuple[PlantState, GuardTerms],
    ) -> bool:
        """Whether kernel ``name`` gave its twin's bits (if not, the substep is set aside)."""
        (state, (a, heights, rates, forces)), (state_py, terms_py) = kernel, twin
        a_py, heights_py, rates_py, forces_py = terms_py
        arrays = [(state.q, state_py.q), (state.v, state_py.v), (a, a_py)]
        arrays += [(np.array(list(x.values())), np.array(list(y.values()))) for x, y in
                   ((heights, heights_py), (rates, rates_py))]  # fmt: skip
        arrays += [(forces[p], forces_py[p]) for p in forces_py if p in forces]
        same = list(forces) == list(forces_py) and all(
            x.shape == y.shape and np.array_equal(x.view(np.int64), y.view(np.int64))
            for x, y in arrays
        )
        if not same:
            self.set_aside(f"{name} does not give its twin's bits here (another build or CPU)")
        elif heights and forces:  # a call that read every kind of term
            self.unchecked.discard(name)
        return same


_compiled = _Compiled()

#: The guards' dynamics at a state: (the tree's accelerations, {point in the air: height [m]},
#: {point in the air: vertical velocity [m/s]}, {point on the ground: (F_x, F_z) [N]}).
GuardTerms = tuple[np.ndarray, dict[str, float], dict[str, float], dict[str, np.ndarray]]


def guard_terms(
    plant: Plant,
    state: PlantState,
    tau: np.ndarray,
    side_of_tau: str,
    tau_tree: np.ndarray,
    in_air: tuple[str, ...],
) -> GuardTerms:
    """The guards' dynamics at ``state`` under the held torques.

    Args:
        plant: the plant.
        state: the state.
        tau: (8,) the joint torques of the ``side_of_tau`` chain [N m].
        side_of_tau: the chain ``tau`` is ordered in.
        tau_tree: the tree's generalized forces of ``tau`` (`Plant.tree_torque`).
        in_air: the points whose heights and rates are read (none: not read).

    Returns:
        `GuardTerms`: those of `guard_terms_py`, to the bit.
    """
    kernel = _compiled.module
    if kernel is None or state.mode.rows:
        return guard_terms_py(plant, state, tau, side_of_tau, tau_tree, in_air)
    call = _Call(plant, state, tau, side_of_tau, tau_tree, in_air)
    terms = call.terms(plant, state, *kernel.guard_terms(*call.arguments))
    if "guard_terms" in _compiled.unchecked:
        twin = guard_terms_py(plant, state, tau, side_of_tau, tau_tree, in_air)
        return terms if _compiled.agrees("guard_terms", (state, terms), (state, twin)) else twin
    return terms


def substep(
    plant: Plant,
    state: PlantState,
    tau: np.ndarray,
    side_of_tau: str,
    tau_tree: np.ndarray,
    in_air: tuple[str, ...],
    h: float,
    a_start: np.ndarray,
) -> tuple[PlantState, GuardTerms]:
    """RK4 over ``h`` [s] from ``state`` with the torques held, and the guards' dynamics there.

    The arguments are `guard_terms`', then the step and the tree's accelerations at ``state``
    (RK4's first stage).

    Returns:
        (the state at the end, its `GuardTerms`): those of `substep_py`, to the bit.
    """
    mode, kernel = state.mode, _compiled.module
    if kernel is None or mode.rows:
        return substep_py(plant, state, tau, side_of_tau, tau_tree, in_air, h, a_start)
    call = _Call(plant, state, tau, side_of_tau, tau_tree, in_air)
    q_end, v_end = np.empty(len(state.q)), np.empty(len(state.v))
    heights, rates = kernel.substep(*call.arguments, a_start, h, q_end, v_end)
    end = PlantState(mode, q_end, v_end, state.x_base, state.snap)
    stepped = end, call.terms(plant, end, heights, rates)
    if "substep" in _compiled.unchecked:
        twin = substep_py(plant, state, tau, side_of_tau, tau_tree, in_air, h, a_start)
        return stepped if _compiled.agrees("substep", stepped, twin) else twin
    return stepped


def compiled(state: PlantState) -> bool:
    """Whether `substep` and `guard_terms` run compiled at ``state`` (its mode has no rows)."""
    return _compiled.module is not None and not state.mode.rows


class _Call:
    """The arrays a kernel call reads and writes (`_substep.cpp`'s arguments 0-16).

    The state's arrays and RK4's first stage are the plant's own float64 vectors (the kernel
    refuses any other, naming it); the torques come from a controller and are converted. The
    kernel returns the heights and rates as {point: value} dicts (built in C++, not zipped
    here at each call).

    Attributes:
        arguments: the kernel's first 17 arguments.
    """

    def __init__(
        self,
        plant: Plant,
        state: PlantState,
        tau: np.ndarray,
        side_of_tau: str,
        tau_tree: np.ndarray,
        in_air: tuple[str, ...],
    ) -> None:
        mode = state.mode
        tree = plant.tree(mode)
        self.points, self.a = mode.contacts.points, np.empty(tree.nv)
        self.air: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        air_model = air_data = tau_air = slots = solver = None
        if self.points:  # a fixed-base tree (an air mode's contacts are rows)
            plan = plant.force_plan(mode)
            air_model, air_data, n_air = plan.model, plan.data, plan.model.nv
            tau_air = np.ascontiguousarray(
                tau if side_of_tau == mode.side else -tau[::-1], dtype=float
            )
            slots, solver = plant.force_solver(state)
            self.air = (np.empty(n_air), np.empty(n_air), np.empty((len(self.points), 2)))
        q_air, v_air, forces = self.air if self.air is not None else (None, None, None)
        self.arguments = (
            tree.model, tree.data, state.q, state.v, np.ascontiguousarray(tau_tree, dtype=float),
            tree.frame_ids(in_air), air_model, air_data, state.x_base, tau_air, self.a, in_air,
            q_air, v_air, slots, solver, forces,
        )  # fmt: skip

    def terms(
        self, plant: Plant, state: PlantState, heights: dict[str, float], rates: dict[str, float]
    ) -> GuardTerms:
        """The `GuardTerms` the call wrote and returned (``heights``, ``rates``), at ``state``."""
        forces: dict[str, np.ndarray] = {}
        if self.air is not None:
            q_air, v_air, rows = self.air
            plant.remember_air(state, q_air, v_air)
            forces = forces_by_point(self.points, rows)
        return self.a, heights, rates, forces


def guard_terms_py(
    plant: Plant,
    state: PlantState,
    tau: np.ndarray,
    side_of_tau: str,
    tau_tree: np.ndarray,
    in_air: tuple[str, ...],
) -> GuardTerms:
    """`guard_terms` through Pinocchio's bindings: its twin, and the path of modes with rows."""
    a = plant.acceleration(state.mode, state.q, state.v, tau_tree)
    heights: dict[str, float] = {}
    rates: dict[str, float] = {}
    if in_air:
        heights, rates = heights_and_rates(plant.tree(state.mode), state.q, state.v, in_air)
    return a, heights, rates, plant.contact_forces(state, a, tau, side_of_tau)


def substep_py(
    plant: Plant,
    state: PlantState,
    tau: np.ndarray,
    side_of_tau: str,
    tau_tree: np.ndarray,
    in_air: tuple[str, ...],
    h: float,
    a_start: np.ndarray,
) -> tuple[PlantState, GuardTerms]:
    """`substep` through Pinocchio's Python bindings: its twin, and the path of modes with rows."""
    end = rk4_substep(plant, state, tau_tree, h, a_start)
    return end, guard_terms_py(plant, end, tau, side_of_tau, tau_tree, in_air)


def rk4_substep(
    plant: Plant, state: PlantState, tau_tree: np.ndarray, h: float, a_start: np.ndarray
) -> PlantState:
    """`substep_py`'s state alone, in Python: RK4 over ``h`` [s], then the rows' drift projected.

    The event locator's step where `substep` would not be compiled (`compiled`): a guard then
    computes only what it reads.
    """
    q, v = rk4_step(plant.dynamics(state.mode, tau_tree), 0.0, state.q, state.v, h, a_start)
    return plant.project(PlantState(state.mode, q, v, state.x_base, state.snap))
