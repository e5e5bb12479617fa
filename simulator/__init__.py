"""URIS simulator: the only part of o2ca2 that knows the true state of the world.

Facade of the library (headless) part; see ``docs/simulator.md``.

* :class:`Simulator` — URIS (6-DOF Fossen model, RK4 at 10 ms), 4 thrusters, tank contacts,
  target scenarios, 5 leak inputs and both cameras; ``step``/``run_for``, ``set_thruster``,
  ``read_thruster``, ``render_forward``/``render_downward``, ``ground_truth``.
* :mod:`simulator.pattern` — THE coded floor pattern (thesis §6.3.2) and its decoder.
* :mod:`simulator.camera_model` — eq. 6.1–6.3 camera model, mounts, JSON parameter file.
* :mod:`simulator.frames` — frames {T}, {R}, {C}, Euler angles, time ticks, tank geometry.
* :mod:`simulator.params` — every parameter with its unit and the assumption behind it.
"""

from simulator.camera_model import (
    CameraModel,
    Intrinsics,
    Mount,
    default_downward_camera,
    default_forward_camera,
)
from simulator.leaks import LEAK_SENSOR_NAMES
from simulator.params import SimulatorParams
from simulator.pattern import CodedPattern, Colour, GlobalMark, decode_mark, locate_mark, pattern
from simulator.target import SCENARIOS, CirclePath
from simulator.thrusters import THRUSTER_NAMES, MotorReading, PropellerFault
from simulator.world import Frame, GroundTruth, Simulator

__all__ = [
    "LEAK_SENSOR_NAMES",
    "SCENARIOS",
    "THRUSTER_NAMES",
    "CameraModel",
    "CirclePath",
    "CodedPattern",
    "Colour",
    "Frame",
    "GlobalMark",
    "GroundTruth",
    "Intrinsics",
    "MotorReading",
    "Mount",
    "PropellerFault",
    "Simulator",
    "SimulatorParams",
    "decode_mark",
    "default_downward_camera",
    "default_forward_camera",
    "locate_mark",
    "pattern",
]
