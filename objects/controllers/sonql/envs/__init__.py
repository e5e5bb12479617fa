"""Environments for the SONQL benchmarks (mountain car, thesis §7.2)."""

from .mountain_car import ACTIONS, MountainCarEnv, random_starts, step

__all__ = ["ACTIONS", "MountainCarEnv", "random_starts", "step"]
