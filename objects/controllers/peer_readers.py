"""Read the vision objects' outputs into the controllers' own types, tolerating every failure.

The high-level controller needs the robot's horizontal pose and depth (localization) and the
target's normalized position and velocity (target tracking). Each reader returns ``None`` when the
peer is unreachable or answers garbage, appending a one-line reason to ``details``; it never raises.

Shapes expected from the peers (the vision objects' IDL):

* localization ``odometry()`` → ``common::Odometry``: ``valid``, ``stamp.time_s`` [s], ``pose``
  (x, y, z [m], roll, pitch, yaw [rad]) in the tank frame, ``velocity`` in the body frame;
* target tracking ``target()`` → ``sensors::TargetState``: ``stamp.time_s`` [s], ``detected``,
  ``position`` (f_x, f_y, f_z) and ``velocity`` (their rates [1/s], thesis §6.2.2).

An estimate older than ``max_age_s`` counts as invalid (localization) / not available (target).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import o2ca2
from objects.controllers.behaviour_layer import TargetObservation
from objects.controllers.behaviours import Pose2D
from objects.controllers.link import Link, LinkDown

__all__ = ["PoseReading", "read_pose", "read_target"]


@dataclass(frozen=True)
class PoseReading:
    """Horizontal pose for the behaviours plus the depth and the full pose for reports."""

    pose: Pose2D
    depth_m: float
    roll_rad: float
    pitch_rad: float


def read_pose(
    link: Link[Any], now_s: float, max_age_s: float, details: list[str]
) -> PoseReading | None:
    """The robot pose from localization, or None (unreachable / garbage)."""
    raw = _call(link, "odometry", details)
    if raw is None:
        return None
    try:
        p = raw.pose
        age = now_s - float(raw.stamp.time_s)
        valid = bool(raw.valid) and age <= max_age_s
        values = [float(v) for v in (p.x, p.y, p.z, p.roll, p.pitch, p.yaw)]
    except (AttributeError, TypeError, ValueError) as exc:
        details.append(f"{link.name}: unexpected odometry ({exc})")
        return None
    if not raw.valid:
        details.append(f"{link.name}: invalid estimate")
    elif not valid:
        details.append(f"{link.name}: estimate {age:.2f} s old")
    x, y, z, roll, pitch, yaw = values
    return PoseReading(Pose2D(x, y, yaw, valid=valid), z, roll, pitch)


def read_target(
    link: Link[Any], now_s: float, max_age_s: float, details: list[str]
) -> TargetObservation | None:
    """The target as seen by target tracking, or None (unreachable / stale / garbage)."""
    raw = _call(link, "target", details)
    if raw is None:
        return None
    try:
        age = now_s - float(raw.stamp.time_s)
        observation = TargetObservation(
            detected=bool(raw.detected),
            f_x=float(raw.position.f_x),
            f_y=float(raw.position.f_y),
            fv_x=float(raw.velocity.f_x),
            fv_y=float(raw.velocity.f_y),
        )
    except (AttributeError, TypeError, ValueError) as exc:
        details.append(f"{link.name}: unexpected target ({exc})")
        return None
    if age > max_age_s or not math.isfinite(age):
        details.append(f"{link.name}: measurement {age:.2f} s old")
        return None
    return observation


def _call(link: Link[Any], method: str, details: list[str]) -> Any:
    try:
        return link.call(method)
    except LinkDown as exc:
        details.append(str(exc))
    except o2ca2.IdlException as exc:
        details.append(f"{link.name}.{method}: {type(exc).__name__}: {exc}")
    return None
