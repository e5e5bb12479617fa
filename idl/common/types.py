# Generated from idl/common/types.idl by o2ca2 0.1 — do not edit.
"""Shared URIS types: time stamps, 6-DOF pose and velocity, set-points and motor readings.
Frames follow the thesis (§6.1, §6.3): the tank frame {T} has Z pointing down; the robot frame
{R} has X forward (surge), Y to starboard (sway), Z down (heave); angles are roll, pitch, yaw.
"""

from __future__ import annotations

import enum

from pydantic import Field

from o2ca2.generated_runtime import IdlStruct

__all__ = [
    "Dof",
    "MotorReading",
    "Odometry",
    "PidGains",
    "Pose",
    "TimeStamp",
    "Vector",
    "Velocity",
    "VelocitySetpoint",
]


class TimeStamp(IdlStruct):
    """A time on the o2ca2 clock."""

    time_s: float = 0.0
    """seconds since the system epoch (scaled clock) [s]"""


class Pose(IdlStruct):
    """Position and attitude of the robot in the tank frame."""

    x: float = 0.0
    """[m]"""
    y: float = 0.0
    """[m]"""
    z: float = 0.0
    """[m]"""
    roll: float = 0.0
    """[rad]"""
    pitch: float = 0.0
    """[rad]"""
    yaw: float = 0.0
    """[rad]"""


class Velocity(IdlStruct):
    """Linear and angular velocity of the robot in its own frame."""

    u: float = 0.0
    """surge [m/s]"""
    v: float = 0.0
    """sway [m/s]"""
    w: float = 0.0
    """heave [m/s]"""
    p: float = 0.0
    """roll rate [rad/s]"""
    q: float = 0.0
    """pitch rate [rad/s]"""
    r: float = 0.0
    """yaw rate [rad/s]"""


class Odometry(IdlStruct):
    """A pose with its velocity, time stamp and validity (localization output)."""

    stamp: TimeStamp = Field(default_factory=TimeStamp)
    pose: Pose = Field(default_factory=Pose)
    velocity: Velocity = Field(default_factory=Velocity)
    valid: bool = False
    """false when the estimate is not reliable"""


class VelocitySetpoint(IdlStruct):
    """The 3-DOF velocity set-point of the low-level controller (pitch is kept at 0)."""

    surge: float = 0.0
    """[m/s]"""
    heave: float = 0.0
    """[m/s]"""
    yaw: float = 0.0
    """[rad/s]"""


class MotorReading(IdlStruct):
    """One thruster's measured state."""

    speed_rpm: float = 0.0
    """measured shaft speed [rpm]"""
    current_a: float = 0.0
    """measured motor current [A]"""


class PidGains(IdlStruct):
    """PID gains of one degree of freedom."""

    kp: float = 0.0
    ki: float = 0.0
    kd: float = 0.0


class Dof(enum.IntEnum):
    """Degrees of freedom the controllers act on."""

    SURGE = 0
    SWAY = 1
    HEAVE = 2
    ROLL = 3
    PITCH = 4
    YAW = 5


Vector = list[float]
