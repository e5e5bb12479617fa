"""The simulator's objects in their own host process, reached over Zenoh on loopback."""

from __future__ import annotations

import time

import pytest

from idl.devices.camera import CameraStub
from idl.devices.ground_truth import GroundTruthStub
from idl.devices.motor_driver import MotorDriverStub
from idl.devices.simulation import SimulationStub
from o2ca2.testing import zenoh_system
from objects.sensors.camera_source import decode_frame

pytestmark = [pytest.mark.zenoh, pytest.mark.slow]

SIMULATOR_OBJECTS = [
    {"name": "simulator", "class": "simulator.objects:SimulatorObject", "params": {"seed": 3}},
    {"name": "ground_truth", "class": "simulator.objects:GroundTruthDevice"},
    {
        "name": "motor_x1",
        "class": "simulator.objects:MotorDriverDevice",
        "params": {"thruster": "x1"},
    },
    {
        "name": "camera_forward",
        "class": "simulator.objects:CameraDevice",
        "params": {"camera": "forward"},
    },
]


def test_simulator_host_over_zenoh() -> None:
    with zenoh_system() as h:
        h.spawn_host(SIMULATOR_OBJECTS)
        sim = h.client.connect("simulator", SimulationStub, 10.0)
        cam = h.client.connect("camera_forward", CameraStub, 10.0)
        motor = h.client.connect("motor_x1", MotorDriverStub, 10.0)
        truth = h.client.connect("ground_truth", GroundTruthStub, 10.0)
        deadline = time.monotonic() + 10.0
        while sim.status().sim_time_s < 0.5 and time.monotonic() < deadline:
            time.sleep(0.05)
        assert sim.status().seed == 3
        grab = decode_frame(cam.grab())
        assert grab.image.shape == (288, 384, 3)
        received: list[int] = []
        handle = h.client.watch(cam, "frame", lambda f: received.append(len(f.data)))
        motor.set_speed(1200.0)
        time.sleep(1.0)
        handle.undeclare()
        assert received and all(n == 384 * 288 * 3 for n in received)
        assert truth.state().speed_rpm[0] > 1100
