# Generated from idl/sensors/target_tracking.idl by o2ca2 0.1 — do not edit.
"""Target tracking with the forward colour camera (thesis §6.2): the vision computer's object that
finds the red target 12.5 times per second and gives its normalized position f = (f_x, f_y, f_z)
(each in -1..1, Fig. 6.5) and velocity df/dt from a causal Savitzky-Golay filter.
"""

from __future__ import annotations

from abc import abstractmethod

from pydantic import Field

from idl.common.types import TimeStamp
from o2ca2.generated_runtime import IdlStruct, UInt64
from o2ca2.interface import InterfaceSpec, OperationSpec, Skeleton, Stub, Tick

__all__ = [
    "TARGET_TRACKING_INTERFACE",
    "TargetState",
    "TargetTrackingSkeleton",
    "TargetTrackingStub",
    "TargetVector",
]


class TargetVector(IdlStruct):
    """A normalized target coordinate triple, or its rate of change [1/s]."""

    f_x: float = 0.0
    """size-based distance: -1 closest (largest), +1 farthest (smallest)"""
    f_y: float = 0.0
    """horizontal angle: + to starboard (right in the image)"""
    f_z: float = 0.0
    """vertical angle: + down"""


class TargetState(IdlStruct):
    """The last measurement (published after every step)."""

    stamp: TimeStamp = Field(default_factory=TimeStamp)
    """time stamp of the frame"""
    detected: bool = False
    """false: position and velocity are zeros"""
    position: TargetVector = Field(default_factory=TargetVector)
    """f"""
    velocity: TargetVector = Field(default_factory=TargetVector)
    """df/dt [1/s]"""
    size_px: float = 0.0
    """mean side of the bounding rectangle [px]"""
    u_px: float = 0.0
    """centre column [px]"""
    v_px: float = 0.0
    """centre row [px]"""
    frames: UInt64 = 0
    """frames processed since start"""
    detections: UInt64 = 0


class _TargetTracking_target_Args(IdlStruct):
    """Arguments of ``sensors::TargetTracking::target``."""


class _TargetTracking_target_Reply(IdlStruct):
    """Reply of ``sensors::TargetTracking::target``."""

    result: TargetState


class _TargetTracking_get_state_Args(IdlStruct):
    """Arguments of ``sensors::TargetTracking::_get_state``."""


class _TargetTracking_get_state_Reply(IdlStruct):
    """Reply of ``sensors::TargetTracking::_get_state``."""

    result: TargetState


_TARGET_TRACKING_IDL = (
    "@period(value=0.08) @priority(value=35) interface sensors::TargetTracking {\n"
    "  @timeout(value=0.2) sensors::TargetState target();\n"
    "  @published readonly attribute sensors::TargetState state;\n"
    "};\n"
    "struct common::TimeStamp {\n"
    '  @unit(value="s") double time_s;\n'
    "};\n"
    "struct sensors::TargetState {\n"
    "  common::TimeStamp stamp;\n"
    "  boolean detected;\n"
    "  sensors::TargetVector position;\n"
    "  sensors::TargetVector velocity;\n"
    '  @unit(value="px") double size_px;\n'
    '  @unit(value="px") double u_px;\n'
    '  @unit(value="px") double v_px;\n'
    "  uint64 frames;\n"
    "  uint64 detections;\n"
    "};\n"
    "struct sensors::TargetVector {\n"
    "  double f_x;\n"
    "  double f_y;\n"
    "  double f_z;\n"
    "};\n"
)

TARGET_TRACKING_INTERFACE = InterfaceSpec(
    name="sensors::TargetTracking",
    idl_text=_TARGET_TRACKING_IDL,
    version_hash="b2c7b9f82a73acba",
    operations={
        "target": OperationSpec(
            name="target",
            method="target",
            kind="operation",
            parameters=(),
            args_model=_TargetTracking_target_Args,
            reply_model=_TargetTracking_target_Reply,
            has_result=True,
            timeout_s=0.2,
            doc="The last measurement of the target.",
        ),
        "_get_state": OperationSpec(
            name="_get_state",
            method="state",
            kind="getter",
            parameters=(),
            args_model=_TargetTracking_get_state_Args,
            reply_model=_TargetTracking_get_state_Reply,
            has_result=True,
            allowed_when_disabled=True,
        ),
    },
    period_s=0.08,
    priority=35,
    published=("state",),
)


class TargetTrackingSkeleton(Skeleton):
    """IDL interface ``sensors::TargetTracking``.

    Periodic thread: default period 0.08 s, priority 35.
    """

    interface = TARGET_TRACKING_INTERFACE

    @abstractmethod
    def step(self, tick: Tick) -> None:
        """One step of the periodic thread, every period (see ``tick``)."""

    @abstractmethod
    def target(self) -> TargetState:
        """The last measurement of the target."""

    @abstractmethod
    def state(self) -> TargetState:
        """IDL ``@published readonly attribute sensors::TargetState state;``."""


class TargetTrackingStub(Stub):
    """IDL interface ``sensors::TargetTracking``."""

    interface = TARGET_TRACKING_INTERFACE

    def target(self, *, timeout: float | None = None) -> TargetState:
        """The last measurement of the target."""
        return self._call["target"]({}, timeout).result

    def state(self, *, timeout: float | None = None) -> TargetState:
        """IDL ``@published readonly attribute sensors::TargetState state;``."""
        return self._call["_get_state"]({}, timeout).result
