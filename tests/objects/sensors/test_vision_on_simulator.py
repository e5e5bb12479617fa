"""Both vision objects on the simulator's camera devices (in memory), against ground truth."""

from __future__ import annotations

import time

import numpy as np
import pytest

from idl.devices.ground_truth import GroundTruthStub
from idl.devices.simulation import SimulationStub
from idl.sensors.localization import LocalizationStub
from idl.sensors.target_tracking import TargetTrackingStub
from o2ca2.testing import memory_system
from objects.sensors.localization.service import LocalizationObject
from objects.sensors.target_tracking.service import TargetTrackingObject
from simulator.objects import CameraDevice, GroundTruthDevice, SimulatorObject

pytestmark = pytest.mark.slow
T = 3.0  # generous call timeouts [s]: the shared test machine may be heavily loaded


def test_localization_and_tracking_on_the_simulator_devices() -> None:
    world = "vision_e2e"
    with memory_system() as h:
        h.serve(SimulatorObject(seed=4, world_name=world), "simulator")
        simulation = h.connect("simulator", SimulationStub)
        simulation.reset(
            4, -0.08, 0.03, 0.5, 0.0, timeout=T
        )  # the camera over the mark at the tank centre
        simulation.set_scenario(
            "static", 1.4, 0.1, 0.6, 0.0, timeout=T
        )  # target ahead, slightly right
        h.serve(CameraDevice("downward", world_name=world), "camera_downward")
        h.serve(CameraDevice("forward", world_name=world), "camera_forward")
        truth = h.serve_and_connect(
            GroundTruthDevice(world_name=world), "ground_truth", GroundTruthStub
        )
        loc = h.serve_and_connect(LocalizationObject(), "localization", LocalizationStub)
        trk = h.serve_and_connect(TargetTrackingObject(), "target_tracking", TargetTrackingStub)
        deadline = time.monotonic() + 30.0
        while time.monotonic() < deadline:
            if (
                loc.last_state(timeout=T).valid_frames >= 5
                and trk.target(timeout=T).detections >= 5
            ):
                break
            time.sleep(0.1)
        odo, world_state = loc.odometry(timeout=T), truth.state(timeout=T)
        target = trk.target(timeout=T)
        assert odo.valid, loc.last_state(timeout=T).reason
        est = np.array([odo.pose.x, odo.pose.y, odo.pose.z])
        true = np.array([world_state.pose.x, world_state.pose.y, world_state.pose.z])
        # the robot drifts slowly (buoyancy, < 0.1 m/s) between the frame and the truth read
        lag_s = abs(world_state.stamp_s - odo.stamp.time_s)
        assert np.max(np.abs(est - true)) < 0.01 + 0.1 * lag_s
        assert abs(odo.pose.yaw - world_state.pose.yaw) < 0.01
        assert target.detected and target.position.f_y > 0 and abs(target.position.f_x) < 1
