"""The simulator as o2ca2 objects: simulation control plus the device objects the robot uses.

All objects of one process share one :class:`~simulator.live.LiveWorld` (``world_name``):

* ``simulator`` — :class:`SimulatorObject`, ``devices::Simulation``: 10 ms physics steps on the
  o2ca2 clock, run up to each periodic step's release, a camera snapshot every 80 ms;
  scenarios, faults, leaks, sunlight, pause, status;
* ``motor_x1`` … ``motor_z2`` — :class:`MotorDriverDevice`, ``devices::MotorDriver``: set
  speed, enable, disable, read speed and current;
* ``camera_forward``, ``camera_downward`` — :class:`CameraDevice`, ``devices::Camera``: renders
  each snapshot as soon as it is taken, in a grabber thread of its own (its periodic step renders
  any snapshot the grabber missed); ``grab`` and the ``frame`` attribute, published once per new
  frame (binary, 12.5 Hz);
* ``water_sensors`` — :class:`WaterSensorsDevice`, ``devices::WaterSensors``: the five inputs;
* ``ground_truth`` — :class:`GroundTruthDevice`, ``devices::GroundTruth``: evaluation and the
  console only, published at 10 Hz.

They must run in one process (one deployment *group*); each object creates the shared world
if it does not exist yet, so their start order does not matter. Bad arguments are rejected
with the IDL exceptions and never change the simulation.
"""

from __future__ import annotations

import math
import sys
import threading
from typing import Any

import o2ca2
from idl.common.types import Pose, Velocity
from idl.devices.camera import CameraInfo, CameraSkeleton, Frame, NoFrame
from idl.devices.ground_truth import Contacts, GroundTruthSkeleton, Point, WorldState
from idl.devices.motor_driver import MotorDriverSkeleton, MotorState, SpeedOutOfRange
from idl.devices.simulation import (
    BadRequest,
    PropellerFault,
    SimulationSkeleton,
    SimulationStatus,
)
from idl.devices.water_sensors import LeakInputs, WaterSensorsSkeleton
from o2ca2.runtime.priority import apply_thread_priority
from simulator.frames import CAMERA_TICKS, TICK_S
from simulator.live import LiveWorld, world
from simulator.params import SimulatorParams
from simulator.thrusters import THRUSTER_NAMES

__all__ = [
    "CameraDevice",
    "GroundTruthDevice",
    "MotorDriverDevice",
    "SimulatorObject",
    "WaterSensorsDevice",
]

SWITCH_INTERVAL_S = 0.001
"""Interpreter switch interval set by the simulator object for its process [s]."""
GRAB_WAIT_S = 0.1
"""Longest wait of a camera's grabber thread for a snapshot before it checks its stop flag [s]."""
REPORT_FRAMES = 375
"""A camera logs how late its frames were published every this many frames (30 s)."""

_FAULTS = {
    PropellerFault.PROPELLER_OK: "none",
    PropellerFault.PROPELLER_BLOCKED: "blocked",
    PropellerFault.PROPELLER_LOST: "lost",
}


def _finite(**values: float) -> None:
    for name, value in values.items():
        if not math.isfinite(value):
            raise BadRequest(reason=f"{name} must be a finite number, got {value}")


class SimulatorObject(SimulationSkeleton):
    """Steps the shared world on the o2ca2 clock, every period (10 ms by the IDL: one physics
    step; a longer period runs the physics steps due), and serves simulation control.

    ``params`` is a :class:`~simulator.params.SimulatorParams` as a dict (from a deployment
    file), ``params_file`` a JSON file of one; ``seed`` overrides the parameters' seed.
    """

    def __init__(
        self,
        params: dict | None = None,
        params_file: str | None = None,
        seed: int | None = None,
        world_name: str = "uris",
    ) -> None:
        if params_file is not None:
            with open(params_file, encoding="utf-8") as fh:
                p = SimulatorParams.model_validate_json(fh.read())
        else:
            p = SimulatorParams.model_validate(params or {})
        if seed is not None:
            p = p.model_copy(update={"seed": int(seed)})
        self._world = world(world_name)
        self._world.configure(p)
        # The physics thread (10 or 20 ms) shares its process (and interpreter) with the device
        # objects: a thread that wants the GIL waits up to the switch interval (default 5 ms,
        # half the IDL's period) before the holder is asked to drop it; 1 ms bounds that wait.
        sys.setswitchinterval(min(sys.getswitchinterval(), SWITCH_INTERVAL_S))

    def step(self, tick: o2ca2.Tick) -> None:
        # Up to the step's release, not to when it woke up: simulated time then runs on the
        # period's grid, a camera tick (80 ms, a multiple of the period) falls on a release and
        # its snapshot is taken at once. Paced by the wake-up, which is a little later at one
        # step than at the first (the origin), the last physics step of a period was often not
        # due yet and waited, with the snapshot, for the next period (a frame a period older).
        self._world.advance_to(tick.scheduled_s)

    def reset(self, seed: int, x: float, y: float, z: float, yaw: float) -> None:
        _finite(x=x, y=y, z=z, yaw=yaw)
        try:
            self._world.reset(seed=seed if seed >= 0 else None, eta=(x, y, z, 0.0, 0.0, yaw))
        except ValueError as exc:
            raise BadRequest(reason=str(exc)) from None

    def set_scenario(self, name: str, x: float, y: float, z: float, speed: float) -> None:
        _finite(x=x, y=y, z=z, speed=speed)
        if name == "static":
            kwargs = {"x": x, "y": y, "z": z}
        elif name == "moved":
            kwargs = {"x": x, "y": y, "z": z, "speed": speed} if speed else {"x": x, "y": y, "z": z}
        elif name == "circle":
            kwargs = {"radius": x, "depth": z, "speed": speed}
        else:
            raise BadRequest(reason=f"unknown scenario {name!r}; expected static, moved or circle")
        with self._world.lock:
            try:
                self._world.sim.set_scenario(name, **kwargs)
            except ValueError as exc:
                raise BadRequest(reason=str(exc)) from None

    def move_target(self, x: float, y: float, z: float, speed: float) -> None:
        self.set_scenario("moved", x, y, z, speed)

    def inject_fault(self, thruster: str, fault: PropellerFault) -> None:
        with self._world.lock:
            try:
                self._world.sim.inject_fault(thruster, _FAULTS[PropellerFault(fault)])
            except ValueError as exc:
                raise BadRequest(reason=str(exc)) from None

    def set_leak(self, sensor: str, wet: bool) -> None:
        with self._world.lock:
            leaks = self._world.sim.leaks
            try:
                leaks.inject(sensor) if wet else leaks.clear(sensor)
            except ValueError as exc:
                raise BadRequest(reason=str(exc)) from None

    def set_sunlight(self, on: bool) -> None:
        with self._world.lock:
            self._world.sim.sunlight = bool(on)

    def pause(self) -> None:
        with self._world.lock:
            self._world.paused = True

    def resume(self) -> None:
        with self._world.lock:
            self._world.paused = False

    def status(self) -> SimulationStatus:
        w = self._world
        with w.lock:
            rtf = w.real_time_factor()
            return SimulationStatus(
                sim_time_s=w.sim.time_s,
                real_time_factor=rtf if math.isfinite(rtf) else 0.0,
                paused=w.paused,
                sunlight=w.sim.sunlight,
                scenario=w.sim.target.scenario,
                physics_steps=w.physics_steps,
                frames=w.frames_rendered,
                lagging_steps=w.lagging_steps,
                seed=w.sim.params.seed,
            )


class MotorDriverDevice(MotorDriverSkeleton):
    """The servo unit of thruster ``thruster`` (``x1``, ``x2``, ``z1`` or ``z2``)."""

    def __init__(self, thruster: str = "x1", world_name: str = "uris") -> None:
        if thruster.lower() not in THRUSTER_NAMES:
            raise ValueError(f"MotorDriverDevice.thruster: expected one of {THRUSTER_NAMES}")
        self._name = thruster.lower()
        self._world_name = world_name
        world(world_name)  # create it now (not during a call) if no simulator object did yet

    @property
    def _world(self) -> LiveWorld:
        return world(self._world_name)

    def set_speed(self, rpm: float) -> None:
        w = self._world
        with w.lock:
            limit = w.sim.params.thrusters.max_speed_rpm
            if not math.isfinite(rpm) or abs(rpm) > limit:
                raise SpeedOutOfRange(value=rpm, limit=limit)
            w.sim.set_thruster(self._name, rpm)

    def enable(self) -> None:
        with self._world.lock:
            self._world.sim.thrusters.set_enabled(self._name, True)

    def disable(self) -> None:
        with self._world.lock:
            self._world.sim.thrusters.set_enabled(self._name, False)

    def read(self) -> MotorState:
        w = self._world
        with w.lock:
            bank = w.sim.thrusters
            i = bank.index(self._name)
            reading = bank.read(self._name)
            return MotorState(
                speed_rpm=reading.speed_rpm,
                current_a=reading.current_a,
                setpoint_rpm=float(bank.setpoint_rpm[i]) if bank.enabled[i] else 0.0,
                enabled=bool(bank.enabled[i]),
                stamp_s=w.stamp(),
            )

    def max_speed_rpm(self) -> float:
        return self._world.sim.params.thrusters.max_speed_rpm


class CameraDevice(CameraSkeleton):
    """The frame grabber of camera ``camera`` (``forward`` or ``downward``).

    Served, it renders and publishes each snapshot as soon as the simulator takes it (a grabber
    thread at the object's priority, outside the object lock: the lock is taken only to read
    the frame attribute); the 20 ms periodic step then only stands in for a grabber that is not
    running. ``on_snapshot=False`` leaves the work to the periodic step (up to 20 ms later).
    Every :data:`REPORT_FRAMES` frames the log gets how long after the exposure the frames were
    published (``published``), the render time (``render``), the time the publication took
    (``send``: encoding and the transport's put) and how many camera ticks got no frame.
    """

    def __init__(
        self, camera: str = "forward", world_name: str = "uris", on_snapshot: bool = True
    ) -> None:
        if camera not in ("forward", "downward"):
            raise ValueError("CameraDevice.camera: expected 'forward' or 'downward'")
        self._camera = camera
        self._world_name = world_name
        self._published = -1
        self._on_snapshot = on_snapshot
        self._stop = threading.Event()
        self._grabbing: threading.Thread | None = None
        self._publishing = threading.Lock()  # one frame is published once, by one thread
        self._timing: dict[str, list[float]] = {"published": [], "render": [], "send": []}
        self._last_stamp_s: float | None = None
        self._unpublished = 0  # camera ticks with no frame published, since the last log line
        world(world_name)

    def _latest(self) -> Frame | None:
        live = world(self._world_name).frame(self._camera)
        if live is None:
            return None
        img = live.image
        channels = 1 if img.ndim == 2 else img.shape[2]
        return Frame(
            data=img.tobytes(),
            width_px=img.shape[1],
            height_px=img.shape[0],
            channels=channels,
            encoding="mono8" if channels == 1 else "bgr8",
            stamp_s=live.stamp_s,
            number=live.number,
        )

    def on_start(self) -> None:
        servant = getattr(self, "_o2ca2_servant", None)
        if self._on_snapshot and servant is not None:
            self._stop.clear()
            self._grabbing = threading.Thread(
                target=self._grabber, args=(servant,), name=f"{servant.name}:grabber", daemon=True
            )
            self._grabbing.start()

    def on_stop(self) -> None:
        self._stop.set()  # the grabber ends within GRAB_WAIT_S

    def step(self, tick: o2ca2.Tick) -> None:
        """Render the newest camera tick (if any) and publish it once, unless the grabber does."""
        if self._grabbing is not None and self._grabbing.is_alive():
            return
        if self._publishing.acquire(blocking=False):  # (never waits: the step holds the lock)
            try:
                self._publish_new()
            finally:
                self._publishing.release()

    def _publish_new(self) -> None:
        """Render the newest snapshot if it is not published yet, and publish it (callers hold
        ``_publishing``, so no frame is published twice)."""
        w = world(self._world_name)
        t0 = self.clock.now()
        live = w.frame(self._camera)
        if live is None or live.number == self._published:
            return
        self._published = live.number
        if self._last_stamp_s is not None and live.stamp_s > self._last_stamp_s:
            ticks = round((live.stamp_s - self._last_stamp_s) / (CAMERA_TICKS * TICK_S))
            self._unpublished += max(0, ticks - 1)
        self._last_stamp_s = live.stamp_s
        rendered = self.clock.now()
        self.publish("frame")
        sent = self.clock.now()
        self._timing["render"].append(rendered - t0)
        self._timing["send"].append(sent - rendered)
        self._timing["published"].append(sent - live.stamp_s)
        if len(self._timing["published"]) >= REPORT_FRAMES:
            parts = [
                f"{key} mean {1e3 * sum(v) / len(v):.0f} ms max {1e3 * max(v):.0f} ms (n {len(v)})"
                for key, v in sorted(self._timing.items())
            ]
            self.log.info(
                "%s: last %d frames: %s; %d camera ticks without a frame",
                self.object_name,
                REPORT_FRAMES,
                ", ".join(parts),
                self._unpublished,
            )
            self._timing = {"published": [], "render": [], "send": []}
            self._unpublished = 0

    def _grabber(self, servant: Any) -> None:
        """Wait for each snapshot of the shared world; render and publish it at once."""
        apply_thread_priority(servant.priority, servant.name, servant.system.config.priorities)
        serial = -1
        while not self._stop.is_set():
            latest = world(self._world_name).wait_snapshot(serial, GRAB_WAIT_S)
            if latest == serial:
                continue
            serial = latest
            try:
                with self._publishing:
                    if not self._stop.is_set():
                        self._publish_new()
            except Exception:  # a bad frame must not end the thread
                self.log.exception("%s: grabbing a frame failed", self.object_name)

    def grab(self) -> Frame:
        frame = self._latest()
        if frame is None:
            raise NoFrame(reason=f"camera {self._camera}: no frame taken yet")
        return frame

    def frame(self) -> Frame:
        return self._latest() or Frame()

    def info(self) -> CameraInfo:
        cams = world(self._world_name).sim.params.cameras
        colour = self._camera == "forward"
        return CameraInfo(
            name=self._camera,
            width_px=cams.width_px,
            height_px=cams.height_px,
            channels=3 if colour else 1,
            encoding="bgr8" if colour else "mono8",
            period_s=CAMERA_TICKS * TICK_S,
        )


class WaterSensorsDevice(WaterSensorsSkeleton):
    """The five leak inputs."""

    def __init__(self, world_name: str = "uris") -> None:
        self._world_name = world_name
        world(world_name)

    def read(self) -> LeakInputs:
        w = world(self._world_name)
        with w.lock:
            return LeakInputs(wet=list(w.sim.leaks.states()), stamp_s=w.stamp())


class GroundTruthDevice(GroundTruthSkeleton):
    """The true state, published at 10 Hz, for evaluation and the console only."""

    def __init__(self, world_name: str = "uris") -> None:
        self._world_name = world_name
        world(world_name)

    def step(self, tick: o2ca2.Tick) -> None:
        """Nothing to compute: ``world`` is published after every step."""

    def state(self) -> WorldState:
        w = world(self._world_name)
        with w.lock:
            g = w.sim.ground_truth()
            eta, nu = g.eta, g.nu
            return WorldState(
                time_s=g.time_s,
                stamp_s=w.stamp(),
                pose=Pose(x=eta[0], y=eta[1], z=eta[2], roll=eta[3], pitch=eta[4], yaw=eta[5]),
                velocity=Velocity(u=nu[0], v=nu[1], w=nu[2], p=nu[3], q=nu[4], r=nu[5]),
                target=Point(x=g.target_m[0], y=g.target_m[1], z=g.target_m[2]),
                scenario=w.sim.target.scenario,
                thrust_n=list(g.thrust_n),
                speed_rpm=list(g.speed_rpm),
                contacts=Contacts(**g.contacts),
            )

    def world(self) -> WorldState:
        return self.state()
