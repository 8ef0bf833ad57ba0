"""The numbers of the walking pattern (Section 2), kept in one place.

The paper fixes the posture rules (trunk upright, support knee straight, support ankle at 90 deg,
swing foot parallel to the ground, swing hip and knee at 27 deg before touchdown, no double
support) and the step times (first step 0 -> 1.3 s, then 2.0 s); its Figure 2 with the curves is
lost. The times inside a step below are our synthesis (docs/gait.md), chosen so that the ground
reaction of the nominal references stays feasible (see `biped9.hybrid.ground_reaction`).
"""

from __future__ import annotations

from dataclasses import dataclass

from biped9.errors import ParameterError

#: The fields of `GaitPattern` that are times inside a step, as fractions of the step.
STEP_FRACTIONS = (
    "swing_foot_flat_time",
    "swing_lift_time",
    "first_swing_lift_time",
    "swing_mid_time",
    "swing_hold_time",
    "kick_start_time",
    "knee_straight_time",
)


@dataclass(frozen=True)
class GaitPattern:
    """Walking-pattern parameters. Angles in rad, times in s from the start of the step.

    Attributes:
        swing_hip_touchdown: qrs5, swing hip flexion held before touchdown (paper: 0.471).
        swing_knee_touchdown: qrs6, swing knee flexion held before touchdown (paper: 0.471).
        first_step_duration: first step, from upright (paper: 1.3 s).
        step_duration: every later step (paper: 2.0 s).
        knee_straight_time: when the new support knee is straight again (fraction of the step).
        swing_foot_flat_time: when the swing foot is parallel to the ground (fraction).
        swing_lift_time: when the swing knee has flexed to lift the toe off (fraction).
        first_swing_lift_time: the same for the first step, from upright (fraction).
        swing_lift_knee: swing knee flexion at lift-off [rad].
        swing_mid_time: mid-swing (fraction).
        swing_mid_knee: swing knee flexion at mid-swing, for ground clearance (paper: > 27 deg).
        swing_hold_time: when the swing hip and knee reach qrs5, qrs6 and hold (fraction).
        kick_start_time: when the support heel starts to rise (fraction).
        kick_rate_touchdown: support metatarsal rate at touchdown [rad/s] (the forward fall).
        kick_accel_touchdown: its acceleration at touchdown [rad/s^2].
        com_lead: where the flat-foot phase brings the c.o.g. to rest, ahead of M [m], so the
            heel can rise (the support ankle is "free" until the kick, condition 3).
        capture_gain: gain of the capture-point law that places the CoP in foot flat.
        ankle_return_time: the support ankle is back at 90 deg this long after the kick starts [s].
        kick_cop: where the kick's CoP sits, as a fraction of the toe from M to B: the heel
            rises as a forward fall braked by the toe (0: unpowered toe joint).
        cop_margin: the references keep the CoP this fraction of the support length inside it.
    """

    swing_hip_touchdown: float = 0.471
    swing_knee_touchdown: float = 0.471
    first_step_duration: float = 1.3
    step_duration: float = 2.0
    knee_straight_time: float = 0.45
    swing_foot_flat_time: float = 0.25
    swing_lift_time: float = 0.15
    first_swing_lift_time: float = 0.2
    swing_lift_knee: float = 0.4
    swing_mid_time: float = 0.4
    swing_mid_knee: float = 0.9
    swing_hold_time: float = 0.7
    kick_start_time: float = 0.72
    kick_rate_touchdown: float = 1.2
    kick_accel_touchdown: float = 2.0
    com_lead: float = 0.07
    kick_cop: float = 0.35
    capture_gain: float = 1.0
    ankle_return_time: float = 0.4
    cop_margin: float = 0.15

    def __post_init__(self) -> None:
        for name in (
            "first_step_duration",
            "step_duration",
            "swing_mid_knee",
            "ankle_return_time",
            "capture_gain",
        ):
            if not getattr(self, name) > 0.0:
                raise ParameterError(
                    f"gait pattern, field {name!r}: must be > 0, got {getattr(self, name)!r}"
                )
        for name in STEP_FRACTIONS:
            if not 0.0 < getattr(self, name) < 1.0:
                raise ParameterError(
                    f"gait pattern, field {name!r}: must be a fraction of the step in (0, 1), "
                    f"got {getattr(self, name)!r}"
                )
        for name, high in (("kick_cop", 1.0), ("cop_margin", 0.5)):
            if not 0.0 <= getattr(self, name) < high:
                raise ParameterError(
                    f"gait pattern, field {name!r}: must be in [0, {high:g}), "
                    f"got {getattr(self, name)!r}"
                )
        if not self.swing_lift_time < self.swing_mid_time < self.swing_hold_time:
            raise ParameterError(
                "gait pattern: swing_lift_time < swing_mid_time < swing_hold_time is required"
            )
