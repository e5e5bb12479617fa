"""End-to-end smoke run: the whole onboard + vision architecture on the simulator, in memory.

Simulator devices → thrusters, water leakage, localization, target tracking → low-level and
high-level controllers with both SONQL behaviours. The target sits out of view to starboard: the
target-recovery behaviour must turn the robot towards it until target tracking detects it.
"""

from __future__ import annotations

import math
import time

import pytest

from idl.controllers.high_level_controller import HighLevelControllerStub, HighLevelState
from idl.devices.simulation import SimulationStub
from o2ca2.testing import memory_system
from objects.actuators.thruster import Thruster
from objects.controllers.high_level_controller import HighLevelController
from objects.controllers.low_level_controller import LowLevelController
from objects.controllers.sonql_behaviour import SonqlBehaviour
from objects.sensors.localization.service import LocalizationObject
from objects.sensors.target_tracking.service import TargetTrackingObject
from objects.sensors.water_leakage import WaterLeakage
from simulator.objects import CameraDevice, MotorDriverDevice, SimulatorObject, WaterSensorsDevice

pytestmark = pytest.mark.slow

THRUSTERS = ("x1", "x2", "z1", "z2")


@pytest.mark.timeout(90)
def test_robot_turns_towards_an_unseen_target() -> None:
    with memory_system() as h:
        h.serve(SimulatorObject(seed=3, world_name="smoke"), "simulator")
        simulation = h.connect("simulator", SimulationStub)
        simulation.set_scenario("static", 1.2, 1.0, 0.6, 0.0)  # 40° to starboard, out of view
        time.sleep(0.3)  # frames rendered from now on show the target there
        for name in THRUSTERS:
            h.serve(MotorDriverDevice(name, world_name="smoke"), f"motor_{name}")
            h.serve(Thruster(f"motor_{name}"), f"thruster_{name}")
        h.serve(CameraDevice("forward", world_name="smoke"), "camera_forward")
        h.serve(CameraDevice("downward", world_name="smoke"), "camera_downward")
        h.serve(WaterSensorsDevice(world_name="smoke"), "water_sensors")
        h.serve(WaterLeakage(), "water_leakage")
        h.serve(LocalizationObject(), "localization")
        h.serve(TargetTrackingObject(), "target_tracking")
        h.serve(LowLevelController(), "low_level_controller")
        h.serve(SonqlBehaviour("x", seed=1), "sonql_x")
        h.serve(SonqlBehaviour("yaw", seed=2), "sonql_yaw")
        hlc = h.serve_and_connect(HighLevelController(), "high_level", HighLevelControllerStub)

        seen: HighLevelState | None = None
        recovering = False
        deadline = time.monotonic() + 25.0
        while time.monotonic() < deadline:
            state = hlc.state()
            recovering |= state.target_recovery.activation == 1.0 and state.pose_valid
            if state.target_detected and state.pose_valid:
                seen = state
                break
            time.sleep(0.1)
        assert recovering, f"target recovery never acted; last state {hlc.state()}"
        assert seen is not None, f"target never detected; last state {hlc.state()}"
        assert seen.pose.yaw > math.radians(5.0)  # it turned to starboard, towards the target
        assert seen.target_following.activation == 1.0
