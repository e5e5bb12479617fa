"""Fixtures of the controller tests: the implementations the generated stub tests drive
(``*_impl``), on test doubles of their peers."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest

import o2ca2
from idl.common.types import Odometry, Pose, TimeStamp, Velocity
from idl.controllers.low_level_controller import ControlDof
from idl.sensors.target_tracking import TargetState
from objects.controllers.high_level_controller import HighLevelController
from objects.controllers.low_level_controller import LowLevelController
from objects.controllers.sonql_behaviour import SonqlBehaviour


@dataclass
class _Localization:
    def odometry(self) -> Odometry:
        stamp = TimeStamp(time_s=o2ca2.clock.now())
        return Odometry(stamp=stamp, pose=Pose(z=0.6), velocity=Velocity(), valid=True)


@dataclass
class _Leak:
    leak: bool = False

    def state(self) -> Any:
        return self


@dataclass
class _Thruster:
    commands: list[float] = field(default_factory=list)

    def set_velocity(self, rpm: float) -> None:
        self.commands.append(rpm)


class _Target:
    def target(self) -> TargetState:
        return TargetState(stamp=TimeStamp(time_s=o2ca2.clock.now()), detected=False)


@dataclass
class _LowLevel:
    setpoints: list[tuple[float, float, float]] = field(default_factory=list)

    def set_setpoint(self, surge: float, heave: float, yaw: float) -> None:
        self.setpoints.append((surge, heave, yaw))


class _Sonql:
    def new_sample(
        self, position: float, velocity: float, detected: bool, executed: float
    ) -> float:
        return 0.0


@pytest.fixture
def low_level_controller_impl() -> LowLevelController:
    """A controller on doubles of its peers; set_gains and set_setpoint_max_age get valid values
    (the default examples, all-zero gains and a 0 s age, are refused)."""
    thrusters = {name: _Thruster() for name in ("x1", "x2", "z1", "z2")}
    obj = LowLevelController(_Localization(), _Leak(), thrusters)
    dof = next(iter(ControlDof))
    obj.o2ca2_examples = {
        "set_gains": {"dof": dof, "gains": obj.get_gains(dof)},
        "set_setpoint_max_age": {"age_s": 1.0},
    }
    return obj


@pytest.fixture
def high_level_controller_impl() -> HighLevelController:
    return HighLevelController(_Localization(), _Target(), _LowLevel(), _Sonql(), _Sonql())


@pytest.fixture
def sonql_behaviour_impl(tmp_path: Path) -> SonqlBehaviour:
    """A fresh behaviour; save/load use a file under ``tmp_path`` (saved once, so load works),
    policy_map a small grid and set_parameters the current parameters (the default examples, an
    empty path, a 0 × 0 grid and all-zero parameters, are refused)."""
    obj = SonqlBehaviour("x", seed=3)
    saved = tmp_path / "agent"
    obj.save(str(saved))
    obj.o2ca2_examples = {
        "set_parameters": {"parameters": obj.get_parameters()},
        "save": {"path": str(saved)},
        "load": {"path": str(saved.with_suffix(".npz"))},
        "policy_map": {
            "position_min": -1.0,
            "position_max": 1.0,
            "n_position": 3,
            "velocity_min": -0.5,
            "velocity_max": 0.5,
            "n_velocity": 2,
        },
    }
    return obj
