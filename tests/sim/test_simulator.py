"""The closed-loop walk: one consistent hybrid trajectory; failure is an answer, not an exception.

Figures are pinned to what the runs measure (in the docstrings), with a stated margin; the
paper's 0.017 / 0.062 rad belong to the docs.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from biped9.hybrid.contacts import CONTACT_POINTS
from biped9.model import Robot, nominal_parameters
from biped9.model.perturb import draw_parameters, scale_parameters
from biped9.model.uncertainty import PAPER_ERRORS, UncertaintyModel
from biped9.sim import simulator
from biped9.sim.config import WalkConfig
from biped9.sim.simulator import walk

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def nominal_walk():  # type: ignore[no-untyped-def]
    return walk(WalkConfig(steps=2))


def test_smc_walks_the_nominal_robot_with_near_zero_error(nominal_walk) -> None:  # type: ignore[no-untyped-def]
    """Exact model: the references are the nominal hybrid dynamics' own, so the errors are
    near zero. Measured: mean 2.17e-5 / 3.62e-5 rad, max 5.39e-4 / 3.77e-3 rad (the landing's
    microsecond impacts), pinned to 25 %; CoP margins 18 / 30 mm, F_z >= 456 N, friction
    ratio <= 0.25."""
    m = nominal_walk.metrics
    assert m.status == "ok", m.reason
    assert m.steps_completed == 2
    measured = ((2.17e-5, 5.39e-4), (3.62e-5, 3.77e-3))  # (mean, max) |error| [rad] per step
    for step, (mean, peak) in zip(m.steps, measured, strict=True):
        assert step.mean_abs_error_rad == pytest.approx(mean, rel=0.25)
        assert step.max_abs_error_rad == pytest.approx(peak, rel=0.25)
        assert step.min_normal_force_n > 400.0
        assert step.min_cop_margin_m > 0.015
        assert step.max_friction_ratio < 0.3
        assert step.sliding_violation_ticks == 0  # the true model is the nominal one
        assert step.touchdown
    assert [s.duration for s in m.steps] == pytest.approx([2.0559, 1.9097], abs=1e-3)
    # one step advances the support by the solved step length, 0.528 m
    assert m.distance_m == pytest.approx(2 * 0.528, abs=0.02)


def test_the_nominal_walk_is_one_consistent_hybrid_trajectory(nominal_walk) -> None:  # type: ignore[no-untyped-def]
    """No point below the ground beyond the touchdown depth (measured 1.1e-11 m), no change of
    coordinates that moves a point (measured 1.8e-10 m), and an energy balance per step that
    closes to 1e-8 of the step's energy (measured 3.2e-10): the torques' work equals the change
    of kinetic plus potential energy plus what the impacts took."""
    m = nominal_walk.metrics
    assert m.max_penetration_m < 1e-10
    assert m.max_relabel_jump_m < 1e-9
    assert m.max_energy_residual_rel < 1e-8
    for step in m.steps:
        assert step.energy_work_j == pytest.approx(
            step.energy_change_j + step.impact_energy_loss_j + step.energy_residual_j, abs=1e-12
        )
        assert 0.3 < step.impact_energy_loss_j < 2.0  # measured 1.14 and 0.48 J


def test_the_trajectory_keeps_the_world(nominal_walk) -> None:  # type: ignore[no-untyped-def]
    """q_world and v_world: every contact point at or above the ground at every tick, the
    c.o.g. moving continuously (at most its speed times a tick, measured 1.3 mm per 2 ms), and
    v_world the rate of q_world between ticks."""
    tr = nominal_walk.trajectory
    n = len(tr.t)
    assert tr.q_world.shape == tr.v_world.shape == (n, 11)
    assert tr.contact.shape == (n, 6) and tr.contact_force.shape == (n, 6, 2)
    assert np.all(np.diff(tr.t) > 0)
    air = Robot().model("left", "air")
    heights = np.array([[air.frame_position(q, p)[1] for p in CONTACT_POINTS] for q in tr.q_world])
    assert heights.min() > -1e-10
    com = np.array([air.center_of_mass(q) for q in tr.q_world])
    assert np.linalg.norm(np.diff(com, axis=0), axis=1).max() < 2e-3
    # the rate of q_world is v_world (midpoint differences, away from the impacts' jumps)
    dt = np.diff(tr.t)[:, None]
    mid = 0.5 * (tr.v_world[1:] + tr.v_world[:-1])
    smooth = np.abs(tr.v_world[1:] - tr.v_world[:-1]).max(axis=1) < 0.05
    np.testing.assert_allclose(
        np.diff(tr.q_world, axis=0)[smooth] / dt[smooth], mid[smooth], atol=2e-3
    )
    # the points on the ground take forces, those in the air none
    assert np.all(tr.contact_force[~tr.contact] == 0.0)


def test_the_support_alternates_and_the_flat_foot_shares_its_load(nominal_walk) -> None:  # type: ignore[no-untyped-def]
    """In foot flat the support metatarsal is not tracked and its torque shares the sole's load
    (`FlatFootSharing`): the heel and the toe tip always carry load. M may pull for a few ticks
    after a landing, as the sole's stop (measured down to -67 N, the first tick the sharing has
    no measurement yet), and carries load after."""
    tr = nominal_walk.trajectory
    assert list(dict.fromkeys(tr.support)) == ["left", "right"]
    flat = (tr.phase == "foot_flat") & tr.regular
    assert not np.any(tr.tracked[flat, 0])
    assert np.abs(tr.torque[flat, 0]).max() > 10.0
    for side, offset in (("left", 0), ("right", 3)):
        ticks = flat & (tr.support == side) & tr.contact[:, offset : offset + 3].all(axis=1)
        loads = tr.contact_force[ticks, offset : offset + 3, 1]
        assert np.all(loads[:, [0, 2]] > 0.0)
        assert loads[:, 1].min() > -100.0 and np.mean(loads[:, 1] > 0.0) > 0.95


def test_the_old_support_rests_on_the_ground_until_its_load_is_zero(nominal_walk) -> None:  # type: ignore[no-untyped-def]
    """After the landing the old support's toe stays on the ground, loaded, until its load
    reaches zero: its lift-off is an event of its own (measured: B lifts 14 ms after the
    landing), and it never goes below the ground."""
    result = nominal_walk
    landing = next(t for t, kind, points in result.events if kind == "touchdown" and t > 1.0)
    liftoffs = [
        t
        for t, kind, points in result.events
        if kind == "liftoff" and "left_B" in points and t > landing
    ]
    assert liftoffs and 0.0 < liftoffs[0] - landing < 0.1
    assert not result.metrics.steps[0].old_support_lifts_off


def test_a_robot_that_cannot_stand_is_reported_not_raised() -> None:
    # a right leg 2.5 x as long cannot stand beside the left however it bends
    longer = {f"right_{k}": {"length": 2.5} for k in ("shin", "thigh")}
    config = WalkConfig(steps=1, true_params=scale_parameters(nominal_parameters(), longer))
    m = walk(config).metrics
    assert m.status == "scuffed"
    assert "cannot stand" in m.reason
    assert m.steps_completed == 0


def test_strict_contact_stops_at_the_first_infeasible_contact() -> None:
    # friction 0.01: the first push-off already needs more
    report = walk(WalkConfig(steps=1, friction=0.01, record=False)).metrics
    strict = walk(WalkConfig(steps=1, friction=0.01, contact="strict", record=False)).metrics
    assert report.status == strict.status == "infeasible-contact"
    assert report.infeasible_contact_ticks > strict.infeasible_contact_ticks == 1
    assert "friction ratio" in strict.reason
    assert strict.sim_time_s < report.sim_time_s


def test_contact_modes_that_chatter_end_the_walk(monkeypatch: pytest.MonkeyPatch) -> None:
    """A plant that lifts a point off again and again at the same instant (no consistent contact
    mode) ends the walk "inconsistent" within one control interval, instead of never reaching
    the next tick (a 45 % robot under computed torque once did: a touchdown every 0.6 us)."""
    from biped9.hybrid.events import Event, guards

    def no_progress(plant, state, tau, side, h, start):  # type: ignore[no-untyped-def]
        at = start if start is not None else guards(plant, state, tau, side)
        return state, Event("liftoff", (f"{side}_A",), 0.0), 0.0, at

    monkeypatch.setattr(simulator, "advance", no_progress)
    monkeypatch.setattr(simulator, "lift_off", lambda plant, state, *args: state)
    m = walk(WalkConfig(steps=1, record=False)).metrics
    assert m.status == "inconsistent"
    assert f"{simulator.MAX_TICK_EVENTS + 1} contact events" in m.reason
    assert "chatter" in m.reason
    assert m.sim_time_s == 0.0


def test_a_landing_whose_energy_audit_fails_ends_the_walk(monkeypatch: pytest.MonkeyPatch) -> None:
    """The walk stops at the landing whose step does not balance ("inconsistent"), instead of
    starting a step with a failed log (a 45 % computed-torque robot crashed so, with an
    IndexError, on a step of no ticks)."""
    monkeypatch.setattr("biped9.sim.walk_log.ENERGY_TOLERANCE", -1.0)  # every audit fails
    m = walk(WalkConfig(steps=2, record=False)).metrics
    assert m.status == "inconsistent" and m.reason.startswith("step 1: the energy balance")
    assert m.steps_completed == 1 and len(m.steps) == 1


def test_a_foot_that_folds_over_ends_the_walk_diverged() -> None:
    """PD on a robot of the paper's box spins the light right foot about its metatarsal; past
    +-pi its segments fold through each other (the plant has no joint limits), and the walk
    ends "diverged" there, naming the joint (it used to raise PlantStateError at the next
    touchdown, a sweep's "error" row)."""
    from biped9.sweep import SweepSpec

    spec = SweepSpec(levels=(1.0,), controllers=("pd",), samples=20, steps=5, box=PAPER_ERRORS)
    case = {c.case_id: c for c in spec.cases()}["e1-pd-0014"]
    m = walk(case.walk_config(record=False)).metrics
    assert m.status == "diverged"
    # measured +3.14 rad at t = 0.987 s and +3.17 rad at 0.989 s: a diverging walk is not
    # reproducible to the bit (docs/sweeps.md), so the joint and the first second are pinned
    assert re.search(
        r"step 2: the right_mtp joint turned to [+-]3\.\d\d rad at t=0\.9\d\d s", m.reason
    )
    assert m.reason.endswith("beyond +-pi (its links folded)")


def test_a_heel_a_mode_change_left_below_the_ground_is_still_watched() -> None:
    """A robot 10 % mismatched left to right (seed 15): a landing's re-rooting snapped its
    released right heel A 2.9e-11 m below the ground, deeper than the two touchdown depths
    the guard allowed, so no touchdown was seen while A sank 0.12 mm through the floor and the
    walk ended "inconsistent" (the plant refused the state). Watched from where it starts, A
    touches down 3.9e-11 m deep, and the walk's outcome is the robot's own: it falls in step 2."""
    from biped9.sweep import SweepSpec

    spec = SweepSpec(levels=(0.0,), samples=20, steps=2, box=PAPER_ERRORS, mismatch=0.1)
    case = {c.case_id: c for c in spec.cases()}["e0-smc-0015"]
    m = walk(case.walk_config(record=False)).metrics
    assert m.steps_completed == 1 and m.status == "fell", m.reason
    assert m.max_penetration_m < 1e-10  # measured 3.9e-11 m
    assert m.max_energy_residual_rel < 1e-8


def test_without_recording_only_metrics_come_back() -> None:
    result = walk(WalkConfig(steps=1, controller="computed-torque", record=False))
    assert result.trajectory is None
    assert result.metrics.status == "ok"


@pytest.mark.slow
def test_the_upper_corners_first_step_lands_on_its_heel_consistently() -> None:
    """45 % box, every parameter at its upper bound: the first step walks (measured mean error
    6.7e-3 rad); its longer swing leg, its sole leveled in the swing (`SoleLeveling`), lands on
    its heel A first and turns down onto M and B; the walk is consistent through it (no point
    below the touchdown depth, the energy balanced). Toe-first landings: tests/hybrid."""
    true = draw_parameters(nominal_parameters(), UncertaintyModel(PAPER_ERRORS, "upper"), 0)
    m = walk(WalkConfig(steps=1, true_params=true, record=False)).metrics
    assert m.status == "ok", m.reason
    assert m.steps[0].landing == "right_A"
    assert m.steps[0].mean_abs_error_rad == pytest.approx(6.72e-3, rel=0.15)
    assert m.max_penetration_m < 1e-10
    assert m.max_energy_residual_rel < 1e-8


def test_a_walk_continues_from_where_the_last_one_ended() -> None:
    """Two steps, or one step and then one more from its end, are the same walk.

    The second walk's clock starts at 0, not at the touchdown's 2.06 s: the closed loop is
    time-invariant but for the rounding of the tick times (measured 9e-13 rad)."""
    config = WalkConfig(steps=1, record=False)
    first = walk(config)
    assert first.end is not None and first.end.index == 1 and first.end.support == "right"
    then = walk(config, start=first.end)
    both = walk(WalkConfig(steps=2, record=False))
    assert then.metrics.status == both.metrics.status == "ok"
    assert then.end is not None and both.end is not None
    assert then.end.index == both.end.index == 2 and then.end.support == both.end.support
    np.testing.assert_allclose(then.end.state.q, both.end.state.q, rtol=0, atol=1e-10)
    np.testing.assert_allclose(then.end.state.v, both.end.state.v, rtol=0, atol=1e-9)
    assert then.end.state.mode.describe() == both.end.state.mode.describe()


def test_walks_in_threads_are_the_walks_run_alone() -> None:
    """`walk` is a pure function of its config: two robots walked side by side in threads (a
    Dask worker's threads, with no lock) give exactly the metrics each gives alone."""
    from concurrent.futures import ThreadPoolExecutor
    from dataclasses import replace

    from drawn_robots import drawn_robot

    configs = [
        WalkConfig(steps=1, record=False),
        WalkConfig(steps=1, record=False, true_params=drawn_robot(7, symmetric=True).params),
    ]

    def figures(config: WalkConfig):  # type: ignore[no-untyped-def]
        return replace(walk(config).metrics, wall_time_s=0.0)

    alone = [figures(c) for c in configs]
    with ThreadPoolExecutor(2) as pool:
        together = list(pool.map(figures, configs))
    assert together == alone
    assert alone[0] != alone[1]


def test_a_prepared_reference_gives_the_walk_the_cache_gives() -> None:
    """References prepared once (`walking_reference`) and passed in walk a drawn robot exactly
    as the default does; references of another pattern, nominal robot or impact map, or that
    start on the right foot, are refused before the walk."""
    from dataclasses import replace

    from drawn_robots import drawn_robot

    from biped9.errors import ParameterError
    from biped9.gait.pattern import GaitPattern
    from biped9.gait.walking_reference import build_walking_reference
    from biped9.sim.simulator import walking_reference

    config = WalkConfig(steps=1, record=False, true_params=drawn_robot(3, symmetric=True).params)
    prepared = walking_reference(config)
    by_default = replace(walk(config).metrics, wall_time_s=0.0)
    assert replace(walk(config, reference=prepared).metrics, wall_time_s=0.0) == by_default
    other = replace(config, pattern=replace(config.pattern, step_duration=1.9))
    assert other.pattern != GaitPattern()
    with pytest.raises(ParameterError, match="another walking pattern"):
        walk(other, reference=prepared)
    right_first = build_walking_reference(Robot(), config.pattern, "right", max_steps=1)
    with pytest.raises(ParameterError, match="start on right"):
        walk(config, reference=right_first)
    with pytest.raises(ParameterError, match="another nominal robot"):
        walk(replace(config, nominal_params=config.true_params), reference=prepared)
    with pytest.raises(ParameterError, match="anticipate the 'flat' impact map"):
        walk(replace(config, impact="paper"), reference=prepared)


@pytest.mark.parametrize(
    ("limit", "value", "reason"),
    [
        ("TRUNK_LIMIT_RAD", 0.0, r"step 1: trunk pitched [+-]0\.\d\d rad at t=0\.010 s"),
        ("COM_HEIGHT_MIN_M", 2.0, r"step 1: c\.o\.g\. down to 1\.0\d m at t=0\.000 s"),
    ],
)
def test_a_robot_past_the_fall_limits_has_fallen(
    monkeypatch: pytest.MonkeyPatch, limit: str, value: float, reason: str
) -> None:
    """The fall checks (every FALL_CHECK_S): a trunk pitched past TRUNK_LIMIT_RAD, or the c.o.g.
    below COM_HEIGHT_MIN_M, end the walk "fell" at the first check that sees it."""
    monkeypatch.setattr(simulator, limit, value)
    m = walk(WalkConfig(steps=1, record=False)).metrics
    assert m.status == "fell"
    assert re.fullmatch(reason, m.reason), m.reason


def test_a_swing_foot_that_does_not_land_in_time_has_fallen(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A step gets its reference's duration plus LANDING_GRACE_S to land (2.056 s + 1 s for the
    first); with the grace at -1.5 s the first step's deadline, 0.556 s, comes before any
    touchdown."""
    monkeypatch.setattr(simulator, "LANDING_GRACE_S", -1.5)
    m = walk(WalkConfig(steps=1, record=False)).metrics
    assert m.status == "fell"
    assert re.fullmatch(r"step 1: no touchdown by t=0\.55\d s", m.reason), m.reason


def test_a_runaway_state_is_diverged() -> None:
    """A 200 % robot under computed torque (sweep case e2-computed-torque-0000): its torques
    reach 2.8e5 N m and its rates pass RATE_LIMIT within tens of ms.

    When depends on the machine's rounding, which the runaway amplifies: t = 0.027 s on the VM
    of 2026-12-17, 0.035 s on the AMD EPYC VM of 2026-12-22 (the same bits under any hash seed
    on one machine, tests/sweep/test_sweep_executors.py).
    """
    from biped9.sweep import SweepSpec

    case = SweepSpec(levels=(2.0,), controllers=("computed-torque",), samples=1, steps=1).cases()[0]
    m = walk(case.walk_config()).metrics
    assert m.status == "diverged"
    found = re.fullmatch(r"step 1: non-finite or runaway state at t=(0\.\d{3}) s", m.reason)
    assert found is not None, m.reason
    assert 0.02 <= float(found.group(1)) <= 0.05
