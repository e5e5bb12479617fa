"""Small stand-in objects for the console tests. The high-level controller, the ground truth and
the thrusters implement the real IDL interfaces (without their peers); the SONQL stand-in is a
hand-made interface publishing the generic shape docs/console.md documents.
"""

from __future__ import annotations

import abc
import math
from typing import Any, ClassVar

from idl.actuators.thruster import ThrusterFault, ThrusterReading, ThrusterSkeleton
from idl.common.types import Pose
from idl.controllers.high_level_controller import (
    Behaviour,
    HighLevelControllerSkeleton,
    HighLevelState,
    ResponseReport,
)
from idl.devices.ground_truth import GroundTruthSkeleton, Point, WorldState
from o2ca2.interface import InterfaceSpec, Skeleton, Tick
from o2ca2.testing.spec import attribute, interface, op

__all__ = ["FakeGroundTruth", "FakeHighLevel", "FakeSonql", "FakeThruster"]

BEHAVIOURS = ("wall_avoidance", "teleoperation", "target_recovery", "target_following")


class FakeHighLevel(HighLevelControllerSkeleton):
    """The real high-level controller interface without its peers: the teleoperation behaviour is
    active while commands are fresher than ``max_age_s``, and the coordinated action is
    integrated into a pose (so a test sees the 'robot' move and stop)."""

    def __init__(self, max_age_s: float = 0.5) -> None:
        self.max_age_s = max_age_s
        self.commands: list[tuple[float, float, float]] = []  # (time, surge, yaw)
        self.enabled = dict.fromkeys(BEHAVIOURS, True)
        self.control = True
        self.releases = 0
        self.x = self.y = self.yaw = 0.0
        self._step = 0

    def teleoperate(self, surge: float, yaw: float) -> None:
        self.commands.append((self.clock.now(), surge, yaw))

    def release_teleoperation(self) -> None:
        self.releases += 1
        self.commands.append((-1e9, 0.0, 0.0))

    def set_following_dofs(self, surge: bool, yaw: bool) -> None:
        pass

    def set_wall_band(self, t_min_m: float, t_max_m: float) -> None:
        pass

    def enable_controller(self) -> None:
        self.control = True

    def disable_controller(self) -> None:
        self.control = False

    def enable_behaviour(self, behaviour: Behaviour) -> None:
        self.enabled[BEHAVIOURS[int(behaviour)]] = True

    def disable_behaviour(self, behaviour: Behaviour) -> None:
        self.enabled[BEHAVIOURS[int(behaviour)]] = False

    def _teleop(self) -> tuple[float, float, float]:
        if not self.commands or not self.enabled["teleoperation"]:
            return 0.0, 0.0, 0.0
        stamp, surge, yaw = self.commands[-1]
        return (1.0, surge, yaw) if self.clock.now() - stamp <= self.max_age_s else (0.0, 0.0, 0.0)

    def state(self) -> HighLevelState:
        a, surge, yaw = self._teleop()
        reports = {b: ResponseReport(enabled=self.enabled[b]) for b in BEHAVIOURS}
        reports["teleoperation"] = ResponseReport(
            activation=a, surge=surge, yaw=yaw, enabled=self.enabled["teleoperation"]
        )
        return HighLevelState(
            controller_enabled=self.control,
            step=self._step,
            coordinated=ResponseReport(activation=a, surge=surge, yaw=yaw, enabled=True),
            pose_valid=True,
            pose=Pose(x=self.x, y=self.y, yaw=self.yaw),
            **reports,
        )

    def step(self, tick: Tick) -> None:
        self._step += 1
        a, surge, yaw = self._teleop()
        if a and self.control:
            self.yaw += yaw * 0.5 * tick.period_s
            self.x += surge * 0.3 * tick.period_s * math.cos(self.yaw)
            self.y += surge * 0.3 * tick.period_s * math.sin(self.yaw)


SONQL = interface(
    "controllers::SonqlBehaviour",
    [op("reset"), *attribute("learning", dict[str, Any])],
    period_s=0.1,
    published=("learning",),
)


class _SonqlSkeleton(Skeleton):
    interface: ClassVar[InterfaceSpec] = SONQL

    @abc.abstractmethod
    def reset(self) -> None: ...
    @abc.abstractmethod
    def learning(self) -> dict[str, Any]: ...


class FakeSonql(_SonqlSkeleton):
    """Publishes a reward that climbs from -1 to 1."""

    def __init__(self) -> None:
        self.iteration = 0

    def reset(self) -> None:
        self.iteration = 0

    def learning(self) -> dict[str, Any]:
        reward = -1.0 if self.iteration < 10 else 0.0 if self.iteration < 20 else 1.0
        return {"iteration": self.iteration, "reward": reward}

    def step(self, tick: Tick) -> None:
        self.iteration += 1


class FakeGroundTruth(GroundTruthSkeleton):
    """The simulator's ground truth (real IDL): the robot on a small circle, the target fixed."""

    def __init__(self) -> None:
        self.t = 0.0

    def state(self) -> WorldState:
        return WorldState(
            time_s=self.t,
            pose=Pose(x=math.cos(self.t), y=math.sin(self.t), yaw=self.t),
            target=Point(x=1.5, y=-0.5, z=0.5),
            scenario="static",
        )

    def world(self) -> WorldState:
        return self.state()

    def step(self, tick: Tick) -> None:
        self.t += 0.05


class FakeThruster(ThrusterSkeleton):
    """A thruster without a driver: records set-points and enable/disable calls."""

    def __init__(self, max_rpm: float = 1500.0) -> None:
        self._max = max_rpm
        self.rpm = 0.0
        self.is_enabled = True
        self.calls: list[str] = []

    def set_velocity(self, rpm: float) -> None:
        self.rpm = rpm if self.is_enabled else 0.0

    def enable(self) -> None:
        self.is_enabled = True
        self.calls.append("enable")

    def disable(self) -> None:
        self.is_enabled, self.rpm = False, 0.0
        self.calls.append("disable")

    def read(self) -> ThrusterReading:
        return ThrusterReading(
            setpoint_rpm=self.rpm,
            speed_rpm=self.rpm,
            current_a=0.1,
            expected_current_a=0.1,
            enabled=self.is_enabled,
            fault=ThrusterFault.FAULT_NONE,
            stamp_s=self.clock.now(),
        )

    def max_rpm(self) -> float:
        return self._max
