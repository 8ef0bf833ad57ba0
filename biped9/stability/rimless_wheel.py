"""The rimless wheel down a slope: a simulated hybrid walker whose return map is known exactly.

McGeer (1990), Coleman, Chatterjee & Ruina (1997): a worked example of the stability analysis.

A point mass at the hub on massless spokes of length l, 2 alpha apart, rolls down a slope of
angle gamma. State x = (theta, omega): the stance spoke's angle from the vertical, positive
downhill [rad], and its rate [rad/s]. The stance is an inverted pendulum,
theta'' = (g / l) sin(theta); the next spoke touches down at theta = gamma + alpha; the impact
keeps the angular momentum about the new foot, so omega+ = cos(2 alpha) omega-, and the new
stance spoke starts at theta = gamma - alpha. The wheel fails (stalls and rolls back) if omega
reaches 0 before the hub passes over the foot.

Energy over the stance gives the step-to-step map of the post-impact rate,
P(omega) = cos(2 alpha) sqrt(omega^2 + 4 (g / l) sin(alpha) sin(gamma)), whose fixed point is
omega* = cot(2 alpha) sqrt(4 (g / l) sin(alpha) sin(gamma)) with multiplier cos^2(2 alpha).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from biped9.stability.errors import StabilityError
from biped9.stability.hybrid_system import HybridSystem, step_map
from biped9.stability.return_map import ReturnMap

#: The longest stance the simulation allows [s]: a start just above the stall rate creeps over
#: the vertical for a time that grows only like log(1 / (omega - omega_stall)).
MAX_STANCE_S = 100.0


@dataclass(frozen=True)
class RimlessWheel(HybridSystem):
    """The rimless wheel on a slope, as a hybrid system of state (theta [rad], omega [rad/s]).

    Attributes:
        leg_length_m: spoke length l [m].
        half_angle_rad: alpha, half the angle between neighbouring spokes, in (0, pi/4) [rad]
            (the impact then keeps a forward rate).
        slope_rad: gamma, the slope's angle, in [0, alpha) [rad].
        gravity_m_s2: g [m/s^2].

    Raises:
        StabilityError: a parameter outside its range.
    """

    leg_length_m: float = 1.0
    half_angle_rad: float = math.pi / 8
    slope_rad: float = 0.08
    gravity_m_s2: float = 9.81

    def __post_init__(self) -> None:
        if not self.leg_length_m > 0.0 or not self.gravity_m_s2 > 0.0:
            raise StabilityError("leg_length_m and gravity_m_s2 must be > 0")
        if not 0.0 < self.half_angle_rad < math.pi / 4:
            raise StabilityError(f"half_angle_rad must be in (0, pi/4), got {self.half_angle_rad}")
        if not 0.0 <= self.slope_rad < self.half_angle_rad:
            raise StabilityError(f"slope_rad must be in [0, half_angle_rad), got {self.slope_rad}")

    @property
    def omega_0(self) -> float:
        """sqrt(g / l), the stance pendulum's rate scale [rad/s]."""
        return math.sqrt(self.gravity_m_s2 / self.leg_length_m)

    @property
    def theta_post(self) -> float:
        """The stance angle just after an impact, gamma - alpha [rad]."""
        return self.slope_rad - self.half_angle_rad

    def flow(self, x: np.ndarray) -> np.ndarray:
        """(theta', omega') = (omega, (g / l) sin theta)."""
        return np.array([x[1], self.omega_0**2 * math.sin(x[0])])

    def flow_jacobian(self, x: np.ndarray) -> np.ndarray:
        """The flow's Jacobian [[0, 1], [(g / l) cos theta, 0]]."""
        return np.array([[0.0, 1.0], [self.omega_0**2 * math.cos(x[0]), 0.0]])

    def guard(self, x: np.ndarray) -> float:
        """The guard theta - (gamma + alpha): zero when the next spoke touches the slope."""
        return float(x[0] - (self.slope_rad + self.half_angle_rad))

    def guard_gradient(self, x: np.ndarray) -> np.ndarray:
        """(1, 0)."""
        return np.array([1.0, 0.0])

    def reset(self, x: np.ndarray) -> np.ndarray:
        """The impact and the new stance spoke: (theta - 2 alpha, cos(2 alpha) omega)."""
        return np.array([x[0] - 2.0 * self.half_angle_rad, self._impact_factor * x[1]])

    def reset_jacobian(self, x: np.ndarray) -> np.ndarray:
        """diag(1, cos(2 alpha))."""
        return np.diag([1.0, self._impact_factor])

    def fall(self, x: np.ndarray) -> float:
        """The rate omega: crossing zero downwards, the wheel stops short of the vertical."""
        return float(x[1])

    @property
    def _impact_factor(self) -> float:
        return math.cos(2.0 * self.half_angle_rad)

    def state_map(self) -> ReturnMap:
        """The simulated step on the full state: (theta, omega) -> (gamma - alpha, omega+)."""
        return step_map(self, MAX_STANCE_S)

    def rate_map(self) -> ReturnMap:
        """The simulated step on the section theta = gamma - alpha: (omega,) -> (omega+,)."""
        state_map = self.state_map()

        def return_map(omega: np.ndarray) -> np.ndarray:
            return state_map(np.array([self.theta_post, omega[0]]))[1:]

        return return_map

    def analytic_rate_map(self, omega: float) -> float:
        """P(omega) = cos(2 alpha) sqrt(omega^2 + 4 (g / l) sin alpha sin gamma) [rad/s].

        Valid for omega above `stall_rate` (below it the wheel does not pass the vertical).
        """
        return self._impact_factor * math.sqrt(omega**2 + self._energy_gain)

    def analytic_fixed_point(self) -> float:
        """omega* = cot(2 alpha) sqrt(4 (g / l) sin alpha sin gamma) [rad/s]."""
        return math.sqrt(self._energy_gain) / math.tan(2.0 * self.half_angle_rad)

    def analytic_multiplier(self) -> float:
        """dP/domega at omega*: cos^2(2 alpha)."""
        return self._impact_factor**2

    def stall_rate(self) -> float:
        """The least post-impact rate that carries the hub over the foot [rad/s].

        Energy: omega^2 / 2 > (g / l) (1 - cos(gamma - alpha)). Every rate above it converges to
        omega* (P is increasing and P(stall_rate) > stall_rate when omega* exceeds it), so the
        basin of omega* on the section is (stall_rate, inf).
        """
        return math.sqrt(2.0 * self.omega_0**2 * (1.0 - math.cos(self.theta_post)))

    @property
    def _energy_gain(self) -> float:
        """omega-^2 - omega+^2 over a stance: 4 (g / l) sin alpha sin gamma [rad^2/s^2]."""
        return 4.0 * self.omega_0**2 * math.sin(self.half_angle_rad) * math.sin(self.slope_rad)
