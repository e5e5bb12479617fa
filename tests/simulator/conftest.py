"""Fixtures of the simulator tests: the device objects the generated stub tests drive
(``*_impl``). Each is a fresh object; they share one live world (building a world renders its
warm-up frames), reset before each test and dropped at the end of the session."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from idl.devices.simulation import PropellerFault
from simulator import live
from simulator.objects import (
    CameraDevice,
    GroundTruthDevice,
    MotorDriverDevice,
    SimulatorObject,
    WaterSensorsDevice,
)

_STUB_TEST_WORLD = "stub-tests"


@pytest.fixture(scope="session")
def _stub_test_world_name() -> Iterator[str]:
    yield _STUB_TEST_WORLD
    with live._WORLDS_LOCK:
        live._WORLDS.pop(_STUB_TEST_WORLD, None)


@pytest.fixture
def stub_test_world(_stub_test_world_name: str) -> str:
    """The name of the stub tests' live world, reset to its initial state."""
    live.world(_stub_test_world_name).reset()
    return _stub_test_world_name


@pytest.fixture
def simulation_impl(_stub_test_world_name: str) -> SimulatorObject:
    """A simulator (it rebuilds the world); the default examples (empty names, the origin, which
    is outside the tank) would all be refused, so its round trips use valid requests."""
    obj = SimulatorObject(world_name=_stub_test_world_name)
    inside = {"x": 0.5, "y": 0.0, "z": 0.5}
    obj.o2ca2_examples = {
        "reset": {"seed": 1, **inside, "yaw": 0.0},
        "set_scenario": {"name": "static", **inside, "speed": 0.0},
        "move_target": {**inside, "speed": 0.0},
        "inject_fault": {"thruster": "x1", "fault": PropellerFault.PROPELLER_BLOCKED},
        "set_leak": {"sensor": "hull", "wet": True},
    }
    return obj


@pytest.fixture
def motor_driver_impl(stub_test_world: str) -> MotorDriverDevice:
    return MotorDriverDevice("x1", stub_test_world)


@pytest.fixture
def camera_impl(stub_test_world: str) -> CameraDevice:
    """The forward camera, with a camera tick taken so that ``grab`` has a frame to return."""
    live.world(stub_test_world).advance_to(0.0)
    return CameraDevice("forward", stub_test_world)


@pytest.fixture
def water_sensors_impl(stub_test_world: str) -> WaterSensorsDevice:
    return WaterSensorsDevice(stub_test_world)


@pytest.fixture
def ground_truth_impl(stub_test_world: str) -> GroundTruthDevice:
    return GroundTruthDevice(stub_test_world)
