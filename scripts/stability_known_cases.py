"""The stability analysis on systems with known answers: the figures of docs/stability.md.

Linear maps x -> A x + b with chosen eigenvalues (`LINEAR_CASES`), and the simulated rimless
wheel (default `RimlessWheel`: l = 1 m, alpha = pi/8, gamma = 0.08 rad), whose fixed point,
multiplier cos^2(2 alpha) and basin (bounded by the stall rate) are known in closed form. Every
line prints what the analysis found next to the exact value.

Usage: ``python scripts/stability_known_cases.py``.
"""

from __future__ import annotations

import argparse

import numpy as np

from biped9.stability import (
    LINEAR_CASES,
    LinearMap,
    RimlessWheel,
    StabilitySettings,
    analyze_stability,
    central_difference_jacobian,
    estimate_basin,
    variational_step,
)
from biped9.stability.multipliers import match_eigenvalues
from biped9.stability.rimless_wheel import MAX_STANCE_S

#: Starts of the analyses: the linear maps from 0, the wheel from 1.5 rad/s.
WHEEL_START_RAD_S = 1.5


def linear_maps() -> None:
    """Newton and the multipliers on each linear case."""
    print("Linear maps x -> A x + b (seeded basis, seed 0), from x0 = 0")
    print(
        f"{'case':14s} {'n':>2s} {'|x*-exact|':>10s} {'residual':>9s} {'|lam-exact|':>11s} "
        f"{'agreement':>9s} {'max|lam|':>8s} {'stable':>6s} {'newton':>6s} {'P evals':>7s}"
    )
    for case, eigenvalues in LINEAR_CASES.items():
        linear = LinearMap(eigenvalues)
        n = linear.b.size
        result = analyze_stability(linear, np.zeros(n), StabilitySettings(max_steps=500))
        x_error = np.max(np.abs(result.fixed_point - linear.x_star))
        exact = match_eigenvalues(result.multipliers, linear.eigenvalues)
        lam_error = np.max(np.abs(result.multipliers - exact))
        expected = bool(np.max(np.abs(linear.eigenvalues)) < 1.0)
        print(
            f"{case:14s} {n:2d} {x_error:10.1e} {result.fixed_point_residual:9.1e} "
            f"{lam_error:11.1e} {result.multiplier_agreement:9.1e} "
            f"{result.max_abs_multiplier:8.4f} {result.stable!s:>6s} "
            f"{result.newton_iterations:6d} {result.map_evaluations:7d}"
            + ("" if result.stable is expected else "  <- WRONG")
        )


def rimless_wheel() -> None:
    """The wheel's fixed point, multiplier, convergence, difference steps, variational, basin."""
    wheel = RimlessWheel()
    omega_star, lam = wheel.analytic_fixed_point(), wheel.analytic_multiplier()
    print(f"\nRimless wheel {wheel}")
    print(
        f"exact: omega* = {omega_star:.12f} rad/s, multiplier cos^2(2 alpha) = {lam:.12f}, "
        f"stall rate {wheel.stall_rate():.12f} rad/s"
    )
    rate_map = wheel.rate_map()
    result = analyze_stability(rate_map, np.array([WHEEL_START_RAD_S]))
    print(
        f"analyze_stability from omega = {WHEEL_START_RAD_S} rad/s (section: omega after impact):"
    )
    print(
        f"  omega* error {result.fixed_point[0] - omega_star:+.1e} rad/s, residual "
        f"{result.fixed_point_residual:.1e}, Newton iterations {result.newton_iterations}"
    )
    print(
        f"  multiplier error {result.max_abs_multiplier - lam:+.1e} (steps "
        f"{result.multiplier_steps}), agreement {result.multiplier_agreement:.1e}, "
        f"stable {result.stable}"
    )
    print(
        f"  steps to converge (|omega_k - omega*| < 1e-6): {result.steps_to_converge}, "
        f"map evaluations {result.map_evaluations}"
    )

    print("  multiplier error against the central-difference step h:")
    x_star = result.fixed_point
    for h in (1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7):
        error = central_difference_jacobian(rate_map, x_star, h)[0, 0] - lam
        print(f"    h = {h:.0e}: {error:+.1e}")
    full_state = np.array([wheel.theta_post, x_star[0]])
    exact_jacobian = variational_step(wheel, full_state, MAX_STANCE_S).jacobian
    variational = np.max(np.linalg.eigvals(exact_jacobian).real)
    print(f"  variational equations + saltation: multiplier error {variational - lam:+.1e}")

    kept = analyze_stability(wheel.state_map(), full_state, tangent_basis=np.array([[0.0], [1.0]]))
    full = analyze_stability(wheel.state_map(), full_state)
    print(
        f"  full state (theta, omega): multipliers {_listed(full.multipliers)}; "
        f"with the tangent basis (0, 1): {_listed(kept.multipliers)}"
    )

    basin = estimate_basin(
        rate_map,
        x_star,
        np.array([[-1.0], [1.0]]),
        max_radius=2.0,
        radius_tol=1e-6,
        max_steps=100,
    )
    basin_exact = omega_star - wheel.stall_rate()
    print(
        f"  basin (bisection to 1e-6 rad/s, converge to 1e-6): slower by "
        f"{basin.radii[0]:.6f} rad/s (exact omega* - stall = {basin_exact:.6f}),"
        f" faster by >= {basin.radii[1]:.1f} rad/s (capped: {bool(basin.capped[1])})"
    )


def _listed(multipliers: np.ndarray) -> str:
    return ", ".join(f"{z.real:+.9f}{z.imag:+.1e}j" for z in multipliers)


def main(argv: list[str] | None = None) -> int:
    """Print the figures; returns 0."""
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args(argv)
    linear_maps()
    rimless_wheel()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
