"""The simulator as o2ca2 objects on the in-memory transport, with the robot's own device users."""

from __future__ import annotations

import itertools
import math
import time

import numpy as np
import pytest

import o2ca2
from idl.devices.camera import CameraStub, NoFrame
from idl.devices.ground_truth import GroundTruthStub
from idl.devices.motor_driver import MotorDriverStub, SpeedOutOfRange
from idl.devices.simulation import BadRequest, PropellerFault, SimulationStub
from idl.devices.water_sensors import WaterSensorsStub
from o2ca2.testing import check_object, memory_system
from objects.sensors.camera_source import decode_frame
from simulator.live import world
from simulator.objects import (
    CameraDevice,
    GroundTruthDevice,
    MotorDriverDevice,
    SimulatorObject,
    WaterSensorsDevice,
)

_WORLDS = itertools.count()


@pytest.fixture
def rig():
    """Every simulator object served on a fresh in-memory system, on a world of its own."""
    name = f"test-{next(_WORLDS)}"
    with memory_system() as h:
        stubs = {
            "sim": h.serve_and_connect(
                SimulatorObject(world_name=name), "simulator", SimulationStub
            ),
            "truth": h.serve_and_connect(GroundTruthDevice(name), "ground_truth", GroundTruthStub),
            "leaks": h.serve_and_connect(
                WaterSensorsDevice(name), "water_sensors", WaterSensorsStub
            ),
        }
        for t in ("x1", "x2", "z1", "z2"):
            stubs[t] = h.serve_and_connect(
                MotorDriverDevice(t, name), f"motor_{t}", MotorDriverStub
            )
        for c in ("forward", "downward"):
            stubs[c] = h.serve_and_connect(CameraDevice(c, name), f"camera_{c}", CameraStub)
        stubs["world"] = world(name)
        stubs["harness"] = h
        yield stubs


def wait_for(predicate, timeout_s: float = 3.0) -> None:
    end = time.monotonic() + timeout_s
    while not predicate():
        if time.monotonic() > end:
            raise AssertionError("condition not reached in time")
        time.sleep(0.02)


def test_objects_implement_their_skeletons() -> None:
    for obj in (
        SimulatorObject(world_name="check"),
        MotorDriverDevice("z2", "check"),
        CameraDevice("downward", "check"),
        WaterSensorsDevice("check"),
        GroundTruthDevice("check"),
    ):
        check_object(obj)


def test_the_physics_runs_to_each_release_whenever_the_step_wakes_up() -> None:
    """A 20 ms period runs two 10 ms physics steps per step, up to the step's release: a step
    that woke up earlier after its release than the first one did still runs both, and the
    camera tick at 80 ms is taken by the step released at 80 ms."""
    name = f"release-{next(_WORLDS)}"
    sim, live = SimulatorObject(world_name=name), world(name)
    start_s, lateness_s = 50.0, [0.004, 0.0001, 0.002, 0.0, 0.0003]
    serials = []
    for k, late_s in enumerate(lateness_s):
        release_s = start_s + 0.02 * k
        sim.step(o2ca2.Tick(k, release_s, release_s + late_s, 0.02))
        assert live.sim.time_s == pytest.approx(0.02 * k)
        serials.append(live.wait_snapshot(0, 0.0))
    assert serials == [1, 1, 1, 1, 2]  # the first step's snapshot, then the one at 80 ms
    assert live.frame("forward").stamp_s == pytest.approx(start_s + 0.08)


def test_real_time_physics_cameras_and_motor_drivers(rig) -> None:
    wait_for(lambda: rig["sim"].status().sim_time_s > 0.6)
    status = rig["sim"].status()
    assert 0.5 < status.real_time_factor < 1.5
    fwd, down = rig["forward"].grab(), rig["downward"].grab()
    assert (fwd.width_px, fwd.height_px, fwd.channels, fwd.encoding) == (384, 288, 3, "bgr8")
    assert (down.channels, down.encoding, len(down.data)) == (1, "mono8", 384 * 288)
    grab = decode_frame(fwd)
    assert grab.image.shape == (288, 384, 3) and grab.image.dtype == np.uint8
    assert abs(down.stamp_s - o2ca2.clock.now()) < 0.5  # stamps are on the o2ca2 clock
    assert rig["downward"].info().period_s == pytest.approx(0.08)
    rig["x1"].set_speed(1500)
    rig["x2"].set_speed(1500)
    wait_for(lambda: rig["truth"].state().velocity.u > 0.3)
    state = rig["x1"].read()
    assert state.speed_rpm == pytest.approx(1500, abs=20) and state.current_a > 0.7
    assert rig["truth"].state().thrust_n[0] == pytest.approx(10.0, abs=0.3)


def test_frames_are_published_once_per_new_frame(rig) -> None:
    numbers: list[int] = []
    h = rig["harness"].system().watch(rig["downward"], "frame", lambda f: numbers.append(f.number))
    try:
        wait_for(lambda: len(numbers) >= 4)
    finally:
        h.undeclare()
    assert len(set(numbers)) == len(numbers)  # no duplicates
    assert all(b > a for a, b in itertools.pairwise(numbers))


def test_bad_requests_are_rejected_and_the_world_is_unchanged(rig) -> None:
    sim, w = rig["sim"], rig["world"]
    with pytest.raises(SpeedOutOfRange):
        rig["z1"].set_speed(2000.0)
    with pytest.raises(SpeedOutOfRange):
        rig["z1"].set_speed(math.nan)
    with pytest.raises(BadRequest, match="unknown scenario"):
        sim.set_scenario("spiral", 0, 0, 0, 0)
    with pytest.raises(BadRequest, match="outside the tank"):
        sim.move_target(3.0, 0.0, 0.5, 0.1)
    with pytest.raises(BadRequest, match="finite"):
        sim.reset(-1, math.inf, 0.0, 0.6, 0.0)
    with pytest.raises(BadRequest, match="outside the tank"):
        sim.reset(-1, 2.2, 0.0, 0.6, 0.0)
    with pytest.raises(BadRequest, match="unknown thruster"):
        sim.inject_fault("y9", PropellerFault.PROPELLER_LOST)
    with pytest.raises(BadRequest, match="unknown leak sensor"):
        sim.set_leak("battery", True)
    with w.lock:
        assert not w.sim.thrusters.setpoint_rpm.any()
        assert w.sim.target.scenario == "static"
    # still running (on a loaded machine its first step may come after these requests)
    wait_for(lambda: rig["sim"].status().sim_time_s > 0)


def test_control_services(rig) -> None:
    sim = rig["sim"]
    sim.set_leak("hull", True)
    assert rig["leaks"].read().wet == [False, False, False, False, True]
    sim.inject_fault("x2", PropellerFault.PROPELLER_BLOCKED)
    rig["x2"].set_speed(800)
    wait_for(lambda: rig["x2"].read().current_a > 2.0)
    sim.set_scenario("circle", 1.2, 0.0, 0.6, 0.3)
    wait_for(lambda: rig["truth"].state().scenario == "circle")
    sim.move_target(1.0, 0.5, 0.6, 0.0)
    t = rig["truth"].state()
    assert (t.target.x, t.target.y, t.target.z) == pytest.approx((1.0, 0.5, 0.6))
    sim.set_sunlight(True)
    assert sim.status().sunlight
    sim.pause()
    frozen = sim.status().sim_time_s
    time.sleep(0.2)
    assert sim.status().sim_time_s == pytest.approx(frozen) and sim.status().paused
    sim.resume()
    wait_for(lambda: sim.status().sim_time_s > frozen + 0.1)
    sim.reset(5, 0.5, 0.5, 0.5, 1.0)
    s = rig["truth"].state()
    assert s.pose.x == pytest.approx(0.5) and s.pose.yaw == pytest.approx(1.0)
    assert sim.status().seed == 5


def test_grab_before_the_first_frame_raises_no_frame() -> None:
    with memory_system() as h:
        cam = h.serve_and_connect(CameraDevice("forward", "never-stepped"), "cam", CameraStub)
        with pytest.raises(NoFrame):
            cam.grab()


def test_robot_objects_drive_the_simulator_through_its_devices(rig) -> None:
    from idl.actuators.thruster import ThrusterStub
    from idl.sensors.water_leakage import WaterLeakageStub
    from objects.actuators.thruster import Thruster
    from objects.sensors.water_leakage import WaterLeakage

    h = rig["harness"]
    x1 = h.serve_and_connect(Thruster(motor="motor_x1"), "thruster_x1", ThrusterStub)
    leak = h.serve_and_connect(
        WaterLeakage(sensors="water_sensors"), "water_leakage", WaterLeakageStub
    )
    x1.set_velocity(1000.0)
    wait_for(lambda: rig["truth"].state().speed_rpm[0] > 995)
    assert rig["truth"].state().thrust_n[0] == pytest.approx(10.0 * (1000 / 1500) ** 2, rel=0.05)
    rig["sim"].set_leak("thruster_z2", True)
    state = leak.state()
    assert state.thruster_z2 and state.leak and not state.hull


@pytest.mark.timeout(60)
@pytest.mark.parametrize("on_snapshot", [True, False])
def test_a_camera_publishes_each_snapshot_when_it_is_taken(on_snapshot: bool) -> None:
    """Its periodic step (30 s here) runs once at the start; only the grabber thread, woken by
    each snapshot, can publish the frames of the snapshots taken after it."""
    name = f"grabber-{next(_WORLDS)}"
    live = world(name)
    with memory_system() as h:
        cam = CameraDevice("forward", name, on_snapshot=on_snapshot)
        stub = h.serve_and_connect(cam, "camera_forward", CameraStub, period_s=30.0)
        numbers: list[int] = []
        handle = h.system().watch(stub, "frame", lambda f: numbers.append(f.number))
        try:
            time.sleep(0.2)  # the first (empty) step has run
            now = 0.0  # the world's pace is the caller's: 10 ms steps here
            for k in range(30):  # 0.3 s of simulated time: snapshots at 0 and every 80 ms
                live.advance_to(now + 0.01 * k)
                time.sleep(0.01)
            deadline = time.monotonic() + 3.0
            while on_snapshot and len(numbers) < 4 and time.monotonic() < deadline:
                time.sleep(0.02)
        finally:
            handle.undeclare()
        assert len(numbers) >= 4 if on_snapshot else numbers == []
        assert len(set(numbers)) == len(numbers)
