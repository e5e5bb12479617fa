"""Frames, angles, time and tank geometry: the conventions every simulator user shares.

Coordinate frames (all right-handed, all in metres and radians)
----------------------------------------------------------------
{T} tank frame
    Origin at the centre of the water surface of the cylindrical tank, ``x`` and ``y``
    horizontal, ``z`` pointing **down** (depth). The tank wall is the cylinder
    ``x² + y² = TANK_RADIUS_M²``, the floor (which carries the coded pattern) is the plane
    ``z = TANK_DEPTH_M`` and the water surface is ``z = 0``. The pattern's main lines run
    along ``x_T`` and ``y_T`` (see :mod:`simulator.pattern`).
{R} robot frame (thesis Fig. 6.2, Fossen's body frame)
    Origin at the centre of the spherical hull, ``x`` forward (surge), ``y`` starboard
    (sway), ``z`` down (heave). Roll ``φ``, pitch ``θ``, yaw ``ψ`` turn about ``x``, ``y``,
    ``z`` of {R}.
{C} camera frame (thesis Fig. 6.7)
    Origin at the camera's focal point, ``z`` along the optical axis, ``x`` along the image
    columns (pixel ``u`` grows), ``y`` along the image rows (pixel ``v`` grows, downwards in
    the picture). Each camera's pose in {R} is its *mount* (:mod:`simulator.camera_model`).

Euler angles
------------
ZYX (yaw–pitch–roll) as in thesis eq. 6.4: the rotation taking {R} coordinates to {T}
coordinates is ``R_TR = Rz(ψ) · Ry(θ) · Rx(φ)``, so a point ``p_R`` in {R} is
``p_T = R_TR p_R + t_TR`` in {T}. Yaw 0 points the robot along ``+x_T``; positive yaw turns
it towards ``+y_T`` (clockwise seen from above, because ``z`` is down). Pose vectors are
``η = (x, y, z, φ, θ, ψ)`` in {T}; velocity vectors are ``ν = (u, v, w, p, q, r)`` in {R}.

Time
----
Simulation time is an integer number of ticks of ``TICK_S`` (1 ms) since the start of the run,
so that periods which are multiples of a tick never drift. Physics advances by
``PHYSICS_TICKS`` (10 ms); cameras sample every ``CAMERA_TICKS`` (80 ms, 12.5 Hz, thesis
§6.2/§6.3). Timestamps handed out are ``ticks * TICK_S`` seconds.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "CAMERA_TICKS",
    "PHYSICS_TICKS",
    "ROBOT_RADIUS_M",
    "TANK_DEPTH_M",
    "TANK_RADIUS_M",
    "TICK_S",
    "euler_from_rotation",
    "rotation_tank_from_robot",
    "wrap_angle",
]

TANK_RADIUS_M = 2.25
"""Inner radius of the cylindrical tank [m] (thesis §6.3.2: 4.5 m diameter)."""
TANK_DEPTH_M = 1.2
"""Water depth = height of the tank, surface to floor [m] (thesis §6.3.2: 1.2 m)."""
ROBOT_RADIUS_M = 0.175
"""Radius of the spherical hull [m] (thesis §6.1.1: 350 mm diameter); used for contacts."""

TICK_S = 0.001
"""Duration of one simulation tick [s]."""
PHYSICS_TICKS = 10
"""Physics step in ticks (10 ms, RK4)."""
CAMERA_TICKS = 80
"""Camera frame period in ticks (80 ms = 12.5 Hz, thesis §6.2)."""


def rotation_tank_from_robot(roll_rad: float, pitch_rad: float, yaw_rad: float) -> NDArray:
    """Return ``R_TR = Rz(yaw) Ry(pitch) Rx(roll)`` (3×3), mapping {R} vectors into {T}."""
    cf, sf = math.cos(roll_rad), math.sin(roll_rad)
    ct, st = math.cos(pitch_rad), math.sin(pitch_rad)
    cp, sp = math.cos(yaw_rad), math.sin(yaw_rad)
    return np.array(
        [
            [cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * st * cf],
            [sp * ct, cp * cf + sp * st * sf, -cp * sf + sp * st * cf],
            [-st, ct * sf, ct * cf],
        ]
    )


def euler_from_rotation(rotation: NDArray) -> tuple[float, float, float]:
    """Inverse of :func:`rotation_tank_from_robot`: ``(roll, pitch, yaw)`` [rad]."""
    r = np.asarray(rotation, dtype=float)
    pitch = -math.asin(max(-1.0, min(1.0, float(r[2, 0]))))
    roll = math.atan2(float(r[2, 1]), float(r[2, 2]))
    yaw = math.atan2(float(r[1, 0]), float(r[0, 0]))
    return roll, pitch, yaw


def wrap_angle(angle_rad: float) -> float:
    """Wrap an angle to ``[-π, π)`` [rad]."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi
