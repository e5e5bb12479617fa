"""The thruster object through its generated stub on the in-memory transport."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import pytest

import o2ca2
from idl.actuators.thruster import (
    DriverUnavailable,
    OutOfRange,
    ThrusterFault,
    ThrusterStub,
)
from idl.devices.motor_driver import MotorDriverSkeleton, MotorState, SpeedOutOfRange
from idl.devices.simulation import PropellerFault, SimulationStub
from o2ca2.testing import check_object, memory_system
from objects.actuators.fault import CurrentModel, FaultMonitor, PropellerCondition
from objects.actuators.thruster import Thruster
from simulator.objects import MotorDriverDevice, SimulatorObject


@dataclass
class Reading:
    speed_rpm: float
    current_a: float


@dataclass
class FakeMotor:
    """A motor driver double: speed follows the set-point at once; faults can be injected."""

    fault: str = "none"
    down: bool = False
    commands: list[float] = field(default_factory=list)
    model: CurrentModel = field(default_factory=CurrentModel)

    def set_speed(self, rpm: float) -> None:
        if self.down:
            raise o2ca2.Unavailable("motor_x1", "set_speed", "gone")
        self.commands.append(rpm)

    def read(self) -> Reading:
        if self.down:
            raise o2ca2.Unavailable("motor_x1", "read", "gone")
        rpm = self.commands[-1] if self.commands else 0.0
        if self.fault == "blocked":
            return Reading(0.0, 2.5 if rpm else 0.0)
        if self.fault == "lost":
            return Reading(rpm, 0.08 * abs(rpm) / 1500)
        return Reading(rpm, self.model.normal_current_a(rpm))


@pytest.fixture
def rig() -> Any:
    motor = FakeMotor()
    notes: list[o2ca2.Notification] = []
    with memory_system() as h:
        stub = h.serve_and_connect(Thruster(motor), "thruster_x1", ThrusterStub)
        h.client.watch("thruster_x1", "notifications", notes.append)
        yield stub, motor, notes


def test_check_object() -> None:
    assert check_object(Thruster(FakeMotor()), step=False) == []


def test_set_velocity_drives_the_motor_and_read_reports(rig: Any) -> None:
    stub, motor, _ = rig
    stub.set_velocity(1200.0)
    assert motor.commands[-1] == 1200.0
    reading = stub.read()
    assert reading.setpoint_rpm == 1200.0
    assert reading.speed_rpm == 1200.0
    assert reading.current_a == pytest.approx(CurrentModel().normal_current_a(1200.0))
    assert reading.enabled and reading.fault == ThrusterFault.FAULT_NONE
    assert stub.max_rpm() == 1500.0


@pytest.mark.parametrize("bad", [1500.5, -2000.0, math.inf, math.nan])
def test_out_of_range_is_rejected_not_clamped(rig: Any, bad: float) -> None:
    stub, motor, _ = rig
    stub.set_velocity(100.0)
    with pytest.raises(OutOfRange) as info:
        stub.set_velocity(bad)
    assert info.value.limit == 1500.0
    assert motor.commands[-1] == 100.0


def test_wrong_type_is_rejected(rig: Any) -> None:
    stub, _, _ = rig
    with pytest.raises(o2ca2.InvalidArgument, match="rpm"):
        stub.set_velocity("fast")  # type: ignore[arg-type]


def test_disabled_thruster_holds_zero(rig: Any) -> None:
    stub, motor, _ = rig
    stub.set_velocity(800.0)
    stub.disable()
    assert motor.commands[-1] == 0.0
    stub.set_velocity(900.0)  # remembered, not applied
    assert motor.commands[-1] == 0.0
    assert not stub.read().enabled
    stub.enable()
    assert motor.commands[-1] == 0.0  # restarts from rest
    stub.set_velocity(300.0)
    assert motor.commands[-1] == 300.0


def test_blocked_propeller_raises_a_fault_notification(rig: Any) -> None:
    stub, motor, notes = rig
    motor.fault = "blocked"
    for _ in range(4):
        stub.set_velocity(1000.0)
    assert stub.read().fault == ThrusterFault.FAULT_BLOCKED
    motor.fault = "none"
    for _ in range(4):
        stub.read()
    assert stub.read().fault == ThrusterFault.FAULT_NONE
    kinds = _wait_kinds(notes, {"thruster_fault", "thruster_fault_cleared"})
    assert "thruster_fault" in kinds and "thruster_fault_cleared" in kinds


def test_lost_propeller_is_detected(rig: Any) -> None:
    stub, motor, _ = rig
    motor.fault = "lost"
    for _ in range(4):
        stub.set_velocity(-1200.0)
    assert stub.read().fault == ThrusterFault.FAULT_LOST_PROPELLER


def test_driver_down_gives_a_declared_error(rig: Any) -> None:
    stub, motor, notes = rig
    motor.down = True
    with pytest.raises(DriverUnavailable, match="motor"):
        stub.set_velocity(100.0)
    motor.down = False
    stub.set_velocity(100.0)
    assert _wait_kinds(notes, {"driver_unavailable", "driver_restored"}) >= {
        "driver_unavailable",
        "driver_restored",
    }


def test_fault_monitor_debounces_and_ignores_transients() -> None:
    monitor = FaultMonitor(persistence=3)
    # spin-up: speed lags the set-point, current follows the speed -> never "blocked"
    for speed in (0.0, 400.0, 800.0, 1100.0, 1300.0, 1450.0):
        assert not monitor.update(1500.0, speed, CurrentModel().normal_current_a(speed))
    assert monitor.condition is PropellerCondition.NORMAL
    assert not monitor.update(1500.0, 0.0, 2.5)
    assert not monitor.update(1500.0, 0.0, 2.5)
    assert monitor.update(1500.0, 0.0, 2.5)
    assert monitor.condition is PropellerCondition.BLOCKED
    assert monitor.classify(0.0, 0.0, 0.0) is PropellerCondition.NORMAL  # at rest: nothing to say


def _wait_kinds(notes: list[o2ca2.Notification], wanted: set[str]) -> set[str]:
    deadline = time.monotonic() + 2.0
    while time.monotonic() < deadline:
        kinds = {n.kind for n in notes}
        if wanted <= kinds:
            return kinds
        time.sleep(0.01)
    return {n.kind for n in notes}


class ServedMotor(MotorDriverSkeleton):
    """A motor driver device double served as an o2ca2 object (the simulator's interface)."""

    def __init__(self) -> None:
        self.rpm, self.enabled = 0.0, True

    def set_speed(self, rpm: float) -> None:
        if abs(rpm) > 1500.0:
            raise SpeedOutOfRange(value=rpm, limit=1500.0)
        self.rpm = rpm

    def enable(self) -> None:
        self.enabled = True

    def disable(self) -> None:
        self.enabled, self.rpm = False, 0.0

    def read(self) -> MotorState:
        rpm = self.rpm if self.enabled else 0.0
        return MotorState(
            speed_rpm=rpm,
            current_a=CurrentModel().normal_current_a(rpm),
            setpoint_rpm=rpm,
            enabled=self.enabled,
        )

    def max_speed_rpm(self) -> float:
        return 1500.0


def test_thruster_reaches_its_motor_driver_by_name() -> None:
    motor = ServedMotor()
    with memory_system() as h:
        h.serve(motor, "motor_x1")
        stub = h.serve_and_connect(Thruster("motor_x1"), "thruster_x1", ThrusterStub)
        stub.set_velocity(-700.0)
        assert motor.rpm == -700.0
        assert stub.read().speed_rpm == -700.0
        stub.disable()
        assert not motor.enabled and motor.rpm == 0.0
        stub.enable()
        assert motor.enabled


@pytest.mark.parametrize(
    ("fault", "expected"),
    [
        (PropellerFault.PROPELLER_OK, ThrusterFault.FAULT_NONE),
        (PropellerFault.PROPELLER_BLOCKED, ThrusterFault.FAULT_BLOCKED),
        (PropellerFault.PROPELLER_LOST, ThrusterFault.FAULT_LOST_PROPELLER),
    ],
)
def test_faults_of_the_simulated_thruster_are_detected(
    fault: PropellerFault, expected: ThrusterFault
) -> None:
    """On the simulator's own motor model (servo lag, current model, noise)."""
    with memory_system() as h:
        h.serve(SimulatorObject(seed=5, world_name=f"faults-{fault.name}"), "simulator")
        h.serve(MotorDriverDevice("x1", world_name=f"faults-{fault.name}"), "motor_x1")
        stub = h.serve_and_connect(Thruster("motor_x1"), "thruster_x1", ThrusterStub)
        h.connect("simulator", SimulationStub).inject_fault("x1", fault)
        reading = None
        for _ in range(10):  # 1 s at the low-level controller rate
            stub.set_velocity(1200.0)
            reading = stub.read()
            time.sleep(0.1)
        assert reading is not None and reading.fault == expected, reading
