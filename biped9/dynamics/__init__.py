"""Dynamics beyond the phase models: the ground reaction that a fixed-base phase needs."""
