"""Small stand-in objects for the console tests: a high-level controller, a SONQL object, a
simulator with ground truth, and (from the real IDL) a thruster.

They publish in the shapes docs/console.md documents, so the panels can be tested before (and
independently of) the real URIS objects.
"""

from __future__ import annotations

import abc
import math
import threading
from typing import Any, ClassVar

from idl.actuators.thruster import ThrusterFault, ThrusterReading, ThrusterSkeleton
from o2ca2.interface import InterfaceSpec, Skeleton, Tick
from o2ca2.testing.spec import attribute, interface, op

__all__ = ["FakeHighLevel", "FakeSimulator", "FakeSonql", "FakeThruster"]

HLC_IDL = """module controllers {
  interface HighLevelController {
    void teleoperate(in double surge, in double yaw);
    void enable_control();
    void disable_control();
    void set_behaviour_enabled(in string name, in boolean enabled);
    @published readonly attribute HighLevelState state;
  };
};"""

HIGH_LEVEL = interface(
    "controllers::HighLevelController",
    [
        op("teleoperate", (("surge", "in", float), ("yaw", "in", float))),
        op("enable_control"),
        op("disable_control"),
        op("set_behaviour_enabled", (("name", "in", str), ("enabled", "in", bool))),
        *attribute("state", dict[str, Any]),
    ],
    period_s=0.1,
    published=("state",),
    idl_text=HLC_IDL,
)

BEHAVIOURS = ("wall_avoidance", "teleoperation", "target_recovery", "target_following")


class _HighLevelSkeleton(Skeleton):
    interface: ClassVar[InterfaceSpec] = HIGH_LEVEL

    @abc.abstractmethod
    def teleoperate(self, surge: float, yaw: float) -> None: ...
    @abc.abstractmethod
    def enable_control(self) -> None: ...
    @abc.abstractmethod
    def disable_control(self) -> None: ...
    @abc.abstractmethod
    def set_behaviour_enabled(self, name: str, enabled: bool) -> None: ...
    @abc.abstractmethod
    def state(self) -> dict[str, Any]: ...


class FakeHighLevel(_HighLevelSkeleton):
    """Teleoperation behaviour active while commands are fresher than ``max_age_s``; it
    integrates the coordinated action into a pose (so a test sees the 'robot' move)."""

    def __init__(self, max_age_s: float = 0.5) -> None:
        self.max_age_s = max_age_s
        self.commands: list[tuple[float, float, float]] = []  # (time, surge, yaw)
        self.enabled = {b: True for b in BEHAVIOURS}
        self.control = True
        self.x = self.y = self.yaw = 0.0
        self._lock = threading.Lock()

    def teleoperate(self, surge: float, yaw: float) -> None:
        self.commands.append((self.clock.now(), surge, yaw))

    def enable_control(self) -> None:
        self.control = True

    def disable_control(self) -> None:
        self.control = False

    def set_behaviour_enabled(self, name: str, enabled: bool) -> None:
        self.enabled[name] = enabled

    def _teleop(self) -> tuple[float, float, float]:
        if not self.commands or not self.enabled["teleoperation"]:
            return 0.0, 0.0, 0.0
        stamp, surge, yaw = self.commands[-1]
        return (1.0, surge, yaw) if self.clock.now() - stamp <= self.max_age_s else (0.0, 0.0, 0.0)

    def state(self) -> dict[str, Any]:
        a, surge, yaw = self._teleop()
        behaviours = {
            b: {"activation": 0.0, "action": [0.0, 0.0, 0.0], "enabled": self.enabled[b]}
            for b in BEHAVIOURS
        }
        behaviours["teleoperation"] = {
            "activation": a,
            "action": [surge, 0.0, yaw],
            "enabled": self.enabled["teleoperation"],
        }
        return {
            "behaviours": behaviours,
            "coordinated": {"activation": a, "action": [surge, 0.0, yaw]},
            "pose": {"x": self.x, "y": self.y, "yaw": self.yaw},
            "teleop_active": a > 0,
        }

    def step(self, tick: Tick) -> None:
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


SIMULATOR = interface(
    "devices::Simulator",
    [*attribute("ground_truth", dict[str, Any])],
    period_s=0.1,
    published=("ground_truth",),
)


class _SimulatorSkeleton(Skeleton):
    interface: ClassVar[InterfaceSpec] = SIMULATOR

    @abc.abstractmethod
    def ground_truth(self) -> dict[str, Any]: ...


class FakeSimulator(_SimulatorSkeleton):
    """Ground truth: the robot on a small circle, the target fixed."""

    def __init__(self) -> None:
        self.t = 0.0

    def ground_truth(self) -> dict[str, Any]:
        return {
            "robot": {"pose": {"x": math.cos(self.t), "y": math.sin(self.t), "yaw": self.t}},
            "target": {"x": 1.5, "y": -0.5, "z": 0.5},
        }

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
