"""The water leakage object through its generated stub on the in-memory transport."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import pytest

import o2ca2
from idl.devices.water_sensors import LeakInputs, WaterSensorsSkeleton
from idl.sensors.water_leakage import LeakSensorsUnavailable, WaterLeakageStub
from o2ca2.testing import check_object, memory_system
from objects.sensors.water_leakage import WaterLeakage


@dataclass
class FakeSensors:
    wet: list[bool] = field(default_factory=lambda: [False] * 5)
    down: bool = False

    def read(self) -> Any:
        if self.down:
            raise o2ca2.CallTimeout("water_sensors", "read", "no reply within 0.2 s")
        return self


@pytest.fixture
def rig() -> Any:
    device = FakeSensors()
    notes: list[o2ca2.Notification] = []
    with memory_system() as h:
        stub = h.serve_and_connect(WaterLeakage(device), "water_leakage", WaterLeakageStub)
        h.client.watch("water_leakage", "notifications", notes.append)
        yield stub, device, notes


def test_check_object() -> None:
    assert check_object(WaterLeakage(FakeSensors()), step=False) == []


def test_dry(rig: Any) -> None:
    stub, _, notes = rig
    state = stub.state()
    assert not state.leak
    assert not any((state.thruster_x1, state.thruster_x2, state.thruster_z1, state.hull))
    time.sleep(0.05)
    assert not [n for n in notes if n.kind == "water_leak"]


def test_leak_raises_alarm_once_and_clears(rig: Any) -> None:
    stub, device, notes = rig
    device.wet[4] = True  # hull
    state = stub.state()
    assert state.leak and state.hull and not state.thruster_x1
    stub.state()  # same sensors still wet: no second alarm
    device.wet[2] = True  # then the Z1 case
    assert stub.state().thruster_z1
    device.wet = [False] * 5
    assert not stub.state().leak
    kinds = _wait(notes, 3)
    assert kinds == ["water_leak", "water_leak", "water_leak_cleared"]
    alarm = next(n for n in notes if n.kind == "water_leak")
    assert alarm.data["sensors"] == ["hull"]


def test_device_down_is_a_declared_error(rig: Any) -> None:
    stub, device, _ = rig
    device.down = True
    with pytest.raises(LeakSensorsUnavailable, match="water_sensors"):
        stub.state()


def _wait(notes: list[o2ca2.Notification], count: int) -> list[str]:
    deadline = time.monotonic() + 1.0
    while time.monotonic() < deadline and len(notes) < count:
        time.sleep(0.01)
    return [n.kind for n in notes if n.kind.startswith("water_leak")]


class ServedSensors(WaterSensorsSkeleton):
    """The simulator's water-sensors device interface, served as an o2ca2 object."""

    def __init__(self) -> None:
        self.wet = [False] * 5

    def read(self) -> LeakInputs:
        return LeakInputs(wet=list(self.wet))


def test_reaches_the_device_by_name() -> None:
    device = ServedSensors()
    with memory_system() as h:
        h.serve(device, "water_sensors")
        stub = h.serve_and_connect(WaterLeakage("water_sensors"), "water_leakage", WaterLeakageStub)
        assert not stub.state().leak
        device.wet[0] = True
        state = stub.state()
        assert state.leak and state.thruster_x1
