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

A :class:`Peer` named by its object name is read from what it *publishes* (``state``, after
each of its steps) through a :class:`~objects.controllers.link.Feed`: the controller's periodic
thread never waits for the vision computer, it takes the newest estimate and judges it by its
time stamp. A peer given as a ready client (a stub or a test double) is read by calling it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import o2ca2
from objects.controllers.behaviour_layer import TargetObservation
from objects.controllers.behaviours import Pose2D
from objects.controllers.link import Feed, Link, LinkDown

__all__ = ["Peer", "PoseReading", "localization_peer", "read_pose", "read_target", "target_peer"]


class Peer:
    """A peer read by subscription to its published ``attribute`` (``unwrap`` turns a sample
    into what ``method`` returns), or by calling ``method`` when it is a ready client."""

    def __init__(
        self,
        target: str | Any,
        stub: type[o2ca2.Stub] | str,
        *,
        method: str,
        attribute: str = "state",
        unwrap: Callable[[Any], Any] = lambda value: value,
        owner: Any = None,
    ) -> None:
        self.link: Link[Any] = Link(target, stub, owner=owner)
        self.feed: Feed[Any] = Feed(target, attribute, stub, owner=owner)
        self._method = method
        self._unwrap = unwrap
        self.arrived_s = math.nan  # when the last value read reached us [s, o2ca2 clock]

    @property
    def name(self) -> str:
        return self.link.name

    def read(self, details: list[str]) -> Any:
        """The newest value, or None with a reason appended to ``details`` (never raises)."""
        if not self.feed.watching:
            return _call(self.link, self._method, details)
        value, self.arrived_s = self.feed.latest_timed()
        if value is None:
            details.append(self.feed.last_error)
            return None
        try:
            return self._unwrap(value)
        except (AttributeError, TypeError) as exc:
            details.append(f"{self.name}: unexpected sample ({exc})")
            return None

    def close(self) -> None:
        self.feed.close()


def localization_peer(target: str | Any, stub: type[o2ca2.Stub] | str, owner: Any) -> Peer:
    """Localization: ``odometry()``, or the ``odometry`` of its published ``state``."""
    return Peer(target, stub, method="odometry", unwrap=lambda s: s.odometry, owner=owner)


def target_peer(target: str | Any, stub: type[o2ca2.Stub] | str, owner: Any) -> Peer:
    """Target tracking: ``target()``, or its published ``state`` (the same TargetState)."""
    return Peer(target, stub, method="target", owner=owner)


@dataclass(frozen=True)
class PoseReading:
    """Horizontal pose for the behaviours plus the depth and the full pose for reports."""

    pose: Pose2D
    depth_m: float
    roll_rad: float
    pitch_rad: float
    age_s: float = 0.0  # how old the estimate is (clock time now - its frame's stamp) [s]


def read_pose(peer: Peer, now_s: float, max_age_s: float, details: list[str]) -> PoseReading | None:
    """The robot pose from localization, or None (unreachable / garbage)."""
    raw = peer.read(details)
    if raw is None:
        return None
    try:
        p = raw.pose
        age = now_s - float(raw.stamp.time_s)
        valid = bool(raw.valid) and age <= max_age_s
        values = [float(v) for v in (p.x, p.y, p.z, p.roll, p.pitch, p.yaw)]
    except (AttributeError, TypeError, ValueError) as exc:
        details.append(f"{peer.name}: unexpected odometry ({exc})")
        return None
    if not raw.valid:
        details.append(f"{peer.name}: invalid estimate")
    elif not valid:
        details.append(f"{peer.name}: estimate {age:.2f} s old")
    x, y, z, roll, pitch, yaw = values
    return PoseReading(Pose2D(x, y, yaw, valid=valid), z, roll, pitch, age)


def read_target(
    peer: Peer,
    now_s: float,
    max_age_s: float,
    details: list[str],
    ages: dict[str, float] | None = None,
) -> TargetObservation | None:
    """The target as seen by target tracking, or None (unreachable / stale / garbage).

    ``ages["target"]`` is set to the measurement's age [s] when one was read."""
    raw = peer.read(details)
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
        details.append(f"{peer.name}: unexpected target ({exc})")
        return None
    if ages is not None:
        ages["target"] = age
    if age > max_age_s or not math.isfinite(age):
        details.append(f"{peer.name}: measurement {age:.2f} s old")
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
