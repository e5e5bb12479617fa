"""Fixtures of the actuator tests: the implementations the generated stub tests drive."""

from __future__ import annotations

from dataclasses import dataclass, field

import pytest

from objects.actuators.fault import CurrentModel
from objects.actuators.thruster import Thruster


@dataclass
class _Reading:
    speed_rpm: float
    current_a: float


@dataclass
class _Motor:
    """A motor driver double: the speed follows the set-point at once."""

    commands: list[float] = field(default_factory=list)
    model: CurrentModel = field(default_factory=CurrentModel)

    def set_speed(self, rpm: float) -> None:
        self.commands.append(rpm)

    def read(self) -> _Reading:
        rpm = self.commands[-1] if self.commands else 0.0
        return _Reading(rpm, self.model.normal_current_a(rpm))


@pytest.fixture
def thruster_impl() -> Thruster:
    """A fresh thruster on a motor driver double (for the generated stub tests)."""
    return Thruster(_Motor())
