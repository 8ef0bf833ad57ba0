"""The walking pattern (Section 2): keyframes, C2 curves, the touchdown pose, per-step references."""
