"""The paper's experiments (Section 5), as plain functions of their settings."""
