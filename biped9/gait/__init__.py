"""The walking pattern (Section 2): keyframes, C2 curves, touchdown pose, step references."""
