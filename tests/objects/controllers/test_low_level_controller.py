"""The low-level controller object through its generated stub, with test doubles of its peers."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import pytest

import o2ca2
from idl.common.types import Odometry, TimeStamp, Velocity
from idl.controllers.low_level_controller import (
    ControlDof,
    InvalidGains,
    InvalidSetpoint,
    LowLevelControllerStub,
    LowLevelState,
    PidSettings,
    StopReason,
)
from idl.devices.motor_driver import MotorDriverSkeleton, MotorState
from idl.devices.simulation import SimulationStub
from idl.sensors.localization import LocalizationSkeleton, LocalizationState
from o2ca2.testing import check_object, memory_system
from objects.actuators.thruster import Thruster
from objects.controllers.low_level_controller import LowLevelController
from objects.sensors.water_leakage import WaterLeakage
from simulator.objects import SimulatorObject, WaterSensorsDevice

PERIOD_S = 0.02


@dataclass
class FakeLocalization:
    velocity: Velocity = field(default_factory=Velocity)
    valid: bool = True
    down: bool = False
    age_s: float = 0.0

    def odometry(self) -> Odometry:
        if self.down:
            raise o2ca2.CallTimeout("localization", "odometry", "no reply within 0.2 s")
        stamp = TimeStamp(time_s=o2ca2.clock.now() - self.age_s)
        return Odometry(stamp=stamp, velocity=self.velocity, valid=self.valid)


@dataclass
class FakeLeak:
    leak: bool = False

    def state(self) -> Any:
        return self


@dataclass
class FakeThruster:
    commands: list[float] = field(default_factory=list)

    def set_velocity(self, rpm: float) -> None:
        self.commands.append(rpm)


@dataclass
class Rig:
    stub: LowLevelControllerStub
    loc: FakeLocalization
    leak: FakeLeak
    thrusters: dict[str, FakeThruster]
    notes: list[o2ca2.Notification]

    def wait(self, predicate: Callable[[LowLevelState], bool], timeout_s: float = 2.0) -> Any:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            state = self.stub.state()
            if predicate(state):
                return state
            time.sleep(PERIOD_S / 2)
        raise AssertionError(f"condition not reached; last state {self.stub.state()}")

    def last(self, name: str) -> float:
        return self.thrusters[name].commands[-1]


@pytest.fixture
def rig() -> Any:
    loc, leak = FakeLocalization(), FakeLeak()
    thrusters = {name: FakeThruster() for name in ("x1", "x2", "z1", "z2")}
    notes: list[o2ca2.Notification] = []
    with memory_system() as h:
        obj = LowLevelController(loc, leak, thrusters)
        stub = h.serve_and_connect(obj, "low_level", LowLevelControllerStub, period_s=PERIOD_S)
        h.client.watch("low_level", "notifications", notes.append)
        yield Rig(stub, loc, leak, thrusters, notes)


def test_check_object() -> None:
    assert check_object(LowLevelController(FakeLocalization(), FakeLeak(), _fakes())) == []


def _fakes() -> dict[str, Any]:
    return {name: FakeThruster() for name in ("x1", "x2", "z1", "z2")}


def test_surge_setpoint_drives_both_x_thrusters_forward(rig: Rig) -> None:
    rig.stub.set_setpoint(0.2, 0.0, 0.0)
    state = rig.wait(lambda s: s.rpm_x1 > 0)
    assert state.stop_reason == StopReason.STOP_NONE
    assert state.rpm_x1 == pytest.approx(state.rpm_x2)
    assert state.rpm_z1 == pytest.approx(0.0) and state.rpm_z2 == pytest.approx(0.0)
    assert state.surge.error == pytest.approx(0.2)
    assert rig.last("x1") == pytest.approx(rig.last("x2")) and rig.last("x1") > 0


def test_yaw_setpoint_is_a_differential(rig: Rig) -> None:
    rig.stub.set_setpoint(0.0, 0.0, 0.3)
    state = rig.wait(lambda s: s.rpm_x1 > 0)
    assert state.rpm_x2 < 0  # turning to starboard: port forward, starboard backward
    assert state.yaw.output > 0 and state.surge.output == 0


def test_heave_setpoint_drives_both_z_thrusters(rig: Rig) -> None:
    rig.stub.set_setpoint(0.0, -0.1, 0.0)  # up
    state = rig.wait(lambda s: s.rpm_z1 < 0)
    assert state.rpm_z2 == pytest.approx(state.rpm_z1)
    assert state.rpm_x1 == pytest.approx(0.0)


def test_pitch_rate_feedback_uses_the_z_differential(rig: Rig) -> None:
    rig.loc.velocity = Velocity(q=0.2)  # bow pitching up: the PID pushes the bow down
    state = rig.wait(lambda s: s.rpm_z1 > 0)
    assert state.rpm_z2 < 0
    assert state.pitch.setpoint == 0.0


@pytest.mark.parametrize(
    ("surge", "heave", "yaw", "field_name"),
    [(math.nan, 0.0, 0.0, "surge"), (0.0, 5.0, 0.0, "heave"), (0.0, 0.0, -math.inf, "yaw")],
)
def test_bad_setpoints_rejected(
    rig: Rig, surge: float, heave: float, yaw: float, field_name: str
) -> None:
    with pytest.raises(InvalidSetpoint) as info:
        rig.stub.set_setpoint(surge, heave, yaw)
    assert info.value.field == field_name
    with pytest.raises(o2ca2.InvalidArgument, match="surge"):
        rig.stub.set_setpoint("fast", 0.0, 0.0)  # type: ignore[arg-type]


def test_watchdog_zeroes_old_setpoints(rig: Rig) -> None:
    rig.stub.set_setpoint_max_age(0.15)
    rig.stub.set_setpoint(0.3, 0.0, 0.0)
    rig.wait(lambda s: s.setpoint.surge == 0.3)
    state = rig.wait(lambda s: s.setpoint_expired)
    assert state.setpoint.surge == 0.0
    assert state.stop_reason == StopReason.STOP_NONE  # not a stop: the PIDs brake to rest
    with pytest.raises(InvalidGains):
        rig.stub.set_setpoint_max_age(0.0)


def test_invalid_localization_stops_the_vehicle(rig: Rig) -> None:
    rig.stub.set_setpoint(0.3, 0.0, 0.0)
    rig.wait(lambda s: s.rpm_x1 > 0)
    rig.loc.valid = False
    state = rig.wait(lambda s: s.stop_reason == StopReason.STOP_LOCALIZATION_INVALID)
    assert state.rpm_x1 == 0.0 and rig.last("x1") == 0.0
    assert "invalid" in state.detail
    rig.loc.valid, rig.loc.age_s = True, 2.0  # valid but stale: also stopped
    rig.wait(lambda s: "old" in s.detail)
    rig.loc.age_s = 0.0
    rig.wait(lambda s: s.stop_reason == StopReason.STOP_NONE and s.rpm_x1 > 0)
    kinds = [n.kind for n in rig.notes]
    assert "control_stopped" in kinds and "control_resumed" in kinds


def test_unreachable_localization_stops_the_vehicle(rig: Rig) -> None:
    rig.stub.set_setpoint(0.3, 0.0, 0.0)
    rig.wait(lambda s: s.rpm_x1 > 0)
    rig.loc.down = True
    state = rig.wait(lambda s: s.stop_reason == StopReason.STOP_LOCALIZATION_UNREACHABLE)
    assert state.rpm_x1 == 0.0 and "localization" in state.detail


def test_water_leak_stops_and_latches(rig: Rig) -> None:
    rig.stub.set_setpoint(0.3, 0.0, 0.0)
    rig.wait(lambda s: s.rpm_x1 > 0)
    rig.leak.leak = True
    state = rig.wait(lambda s: s.stop_reason == StopReason.STOP_WATER_LEAK)
    assert state.rpm_x1 == 0.0 and all(t.commands[-1] == 0.0 for t in rig.thrusters.values())
    rig.leak.leak = False
    time.sleep(5 * PERIOD_S)
    assert rig.stub.state().stop_reason == StopReason.STOP_WATER_LEAK  # latched
    rig.stub.enable_control()
    rig.stub.set_setpoint(0.3, 0.0, 0.0)
    rig.wait(lambda s: s.stop_reason == StopReason.STOP_NONE and s.rpm_x1 > 0)
    stop = next(n for n in rig.notes if n.kind == "control_stopped")
    assert stop.data["reason"] == "water_leak"


def test_disable_sets_zero_once_then_leaves_thrusters_alone(rig: Rig) -> None:
    rig.stub.set_setpoint(0.3, 0.0, 0.0)
    rig.wait(lambda s: s.rpm_x1 > 0)
    rig.stub.disable_control()
    state = rig.wait(lambda s: s.stop_reason == StopReason.STOP_DISABLED)
    assert not state.control_enabled
    time.sleep(3 * PERIOD_S)
    count = len(rig.thrusters["x1"].commands)
    assert rig.last("x1") == 0.0
    time.sleep(5 * PERIOD_S)
    assert len(rig.thrusters["x1"].commands) == count
    rig.stub.enable_control()
    rig.stub.set_setpoint(0.3, 0.0, 0.0)
    rig.wait(lambda s: s.rpm_x1 > 0)


def test_gains_online(rig: Rig) -> None:
    gains = rig.stub.get_gains(ControlDof.DOF_YAW)
    assert gains.kp > 0
    new = PidSettings(kp=1.0, ki=0.5, kd=0.0, kff=0.0, u_max=2.0, i_max=1.0)
    rig.stub.set_gains(ControlDof.DOF_YAW, new)
    assert rig.stub.get_gains(ControlDof.DOF_YAW) == new
    rig.stub.set_setpoint(0.0, 0.0, 0.5)
    state = rig.wait(lambda s: s.yaw.p_term == pytest.approx(0.5))
    assert state.yaw.output <= 2.0
    with pytest.raises(InvalidGains, match="u_max"):
        rig.stub.set_gains(ControlDof.DOF_YAW, new.model_copy(update={"u_max": -1.0}))
    with pytest.raises(InvalidGains, match="kp"):
        rig.stub.set_gains(ControlDof.DOF_SURGE, new.model_copy(update={"kp": math.nan}))


class ServedLocalization(LocalizationSkeleton):
    """The vision engineer's localization interface, served as an o2ca2 object."""

    def __init__(self) -> None:
        self.velocity = Velocity()

    def step(self, tick: o2ca2.Tick) -> None:
        pass

    def odometry(self) -> Odometry:
        return Odometry(
            stamp=TimeStamp(time_s=self.clock.now()), velocity=self.velocity, valid=True
        )

    def last_state(self) -> LocalizationState:
        return LocalizationState(odometry=self.odometry())

    def reset(self) -> None:
        pass

    def state(self) -> LocalizationState:
        return self.last_state()


class DrySensors:
    wet = (False,) * 5

    def read(self) -> Any:
        return self


class ServedMotor(MotorDriverSkeleton):
    def __init__(self) -> None:
        self.rpm = 0.0

    def set_speed(self, rpm: float) -> None:
        self.rpm = rpm

    def enable(self) -> None:
        pass

    def disable(self) -> None:
        self.rpm = 0.0

    def read(self) -> MotorState:
        return MotorState(speed_rpm=self.rpm, current_a=0.83 * (self.rpm / 1500) ** 2)

    def max_speed_rpm(self) -> float:
        return 1500.0


def test_onboard_chain_by_name() -> None:
    """Low-level controller → thruster objects → motor drivers, localization, all by name."""
    motors = {name: ServedMotor() for name in ("x1", "x2", "z1", "z2")}
    with memory_system() as h:
        h.serve(ServedLocalization(), "localization", period_s=1.0)
        h.serve(WaterLeakage(DrySensors()), "water_leakage")
        for name, motor in motors.items():
            h.serve(motor, f"motor_{name}")
            h.serve(Thruster(f"motor_{name}"), f"thruster_{name}")
        stub = h.serve_and_connect(LowLevelController(), "low_level", LowLevelControllerStub,
                                   period_s=PERIOD_S)  # fmt: skip
        stub.set_setpoint(0.0, 0.0, -0.3)  # turn to port: X2 forward, X1 backward
        deadline = time.monotonic() + 3.0
        while motors["x2"].rpm <= 0.0 and time.monotonic() < deadline:
            time.sleep(PERIOD_S)
        assert motors["x2"].rpm > 0.0 > motors["x1"].rpm
        state = stub.state()
        assert state.stop_reason == StopReason.STOP_NONE and state.detail == ""


def test_simulated_leak_stops_the_thrusters() -> None:
    """Simulator leak input → water_sensors device → water_leakage → low-level stop."""
    thrusters = _fakes()
    with memory_system() as h:
        h.serve(SimulatorObject(seed=2, world_name="leak"), "simulator")
        h.serve(WaterSensorsDevice(world_name="leak"), "water_sensors")
        h.serve(WaterLeakage("water_sensors"), "water_leakage")
        llc = LowLevelController(FakeLocalization(), "water_leakage", thrusters)
        stub = h.serve_and_connect(llc, "low_level", LowLevelControllerStub, period_s=PERIOD_S)
        stub.set_setpoint(0.3, 0.0, 0.0)
        rig = Rig(stub, FakeLocalization(), FakeLeak(), thrusters, [])
        rig.wait(lambda s: s.rpm_x1 > 0)
        h.connect("simulator", SimulationStub).set_leak("thruster_z2", True)
        state = rig.wait(lambda s: s.stop_reason == StopReason.STOP_WATER_LEAK)
        assert state.rpm_x1 == 0.0 and thrusters["x1"].commands[-1] == 0.0
