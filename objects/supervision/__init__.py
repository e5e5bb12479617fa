"""Experiment and scenario code of the target-following task (supervision side)."""
