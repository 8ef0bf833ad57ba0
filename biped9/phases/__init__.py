"""Phases, events and impacts of the walk (Sections 3.2, 3.3)."""
