# Generated from idl/sensors/localization.idl by o2ca2 0.1 — do not edit.
"""Vision-based localization on the coded floor pattern (thesis §6.3): the vision computer's
object that estimates the robot's pose in the tank frame {T} and its velocity in the robot
frame {R} from the downward camera, 12.5 times per second. An invalid estimate (too few dots,
no global position, implausible jump as in the shadow mode) stops the low-level controller.
"""

from __future__ import annotations

import enum
from abc import abstractmethod

from pydantic import Field

from idl.common.types import Odometry, Pose
from o2ca2.generated_runtime import IdlStruct, Int32, UInt64
from o2ca2.interface import InterfaceSpec, OperationSpec, Skeleton, Stub, Tick

__all__ = [
    "LOCALIZATION_INTERFACE",
    "LocalizationSkeleton",
    "LocalizationState",
    "LocalizationStub",
    "PositionSource",
]


class PositionSource(enum.IntEnum):
    """How the global position of the dots was established."""

    SOURCE_NONE = 0
    SOURCE_MARK = 1
    SOURCE_TRACKING = 2


class LocalizationState(IdlStruct):
    """Everything about the last processed frame (published after every step)."""

    odometry: Odometry = Field(default_factory=Odometry)
    """filtered pose {T}, velocity {R}, validity, frame time stamp"""
    raw_pose: Pose = Field(default_factory=Pose)
    """unfiltered pose of the last frame (last valid one if none)"""
    dots_used: Int32 = 0
    """dots that entered the pose estimation"""
    source: PositionSource = PositionSource.SOURCE_NONE
    reason: str = ""
    """why the estimate is invalid; empty when valid"""
    reprojection_px: float = 0.0
    """RMS reprojection error of the pose (NaN when none) [px]"""
    frames: UInt64 = 0
    """frames processed since start"""
    valid_frames: UInt64 = 0


class _Localization_odometry_Args(IdlStruct):
    """Arguments of ``sensors::Localization::odometry``."""


class _Localization_odometry_Reply(IdlStruct):
    """Reply of ``sensors::Localization::odometry``."""

    result: Odometry


class _Localization_last_state_Args(IdlStruct):
    """Arguments of ``sensors::Localization::last_state``."""


class _Localization_last_state_Reply(IdlStruct):
    """Reply of ``sensors::Localization::last_state``."""

    result: LocalizationState


class _Localization_reset_Args(IdlStruct):
    """Arguments of ``sensors::Localization::reset``."""


class _Localization_reset_Reply(IdlStruct):
    """Reply of ``sensors::Localization::reset``."""


class _Localization_get_state_Args(IdlStruct):
    """Arguments of ``sensors::Localization::_get_state``."""


class _Localization_get_state_Reply(IdlStruct):
    """Reply of ``sensors::Localization::_get_state``."""

    result: LocalizationState


_LOCALIZATION_IDL = (
    "@period(value=0.08) @priority(value=35) interface sensors::Localization {\n"
    "  @timeout(value=0.2) common::Odometry odometry();\n"
    "  @timeout(value=0.2) sensors::LocalizationState last_state();\n"
    "  void reset();\n"
    "  @published readonly attribute sensors::LocalizationState state;\n"
    "};\n"
    "struct common::Odometry {\n"
    "  common::TimeStamp stamp;\n"
    "  common::Pose pose;\n"
    "  common::Velocity velocity;\n"
    "  boolean valid;\n"
    "};\n"
    "struct common::Pose {\n"
    '  @unit(value="m") double x;\n'
    '  @unit(value="m") double y;\n'
    '  @unit(value="m") double z;\n'
    '  @unit(value="rad") double roll;\n'
    '  @unit(value="rad") double pitch;\n'
    '  @unit(value="rad") double yaw;\n'
    "};\n"
    "struct common::TimeStamp {\n"
    '  @unit(value="s") double time_s;\n'
    "};\n"
    "struct common::Velocity {\n"
    '  @unit(value="m/s") double u;\n'
    '  @unit(value="m/s") double v;\n'
    '  @unit(value="m/s") double w;\n'
    '  @unit(value="rad/s") double p;\n'
    '  @unit(value="rad/s") double q;\n'
    '  @unit(value="rad/s") double r;\n'
    "};\n"
    "struct sensors::LocalizationState {\n"
    "  common::Odometry odometry;\n"
    "  common::Pose raw_pose;\n"
    "  int32 dots_used;\n"
    "  sensors::PositionSource source;\n"
    "  string reason;\n"
    '  @unit(value="px") double reprojection_px;\n'
    "  uint64 frames;\n"
    "  uint64 valid_frames;\n"
    "};\n"
    "enum sensors::PositionSource { SOURCE_NONE=0, SOURCE_MARK=1, SOURCE_TRACKING=2 };\n"
)

LOCALIZATION_INTERFACE = InterfaceSpec(
    name="sensors::Localization",
    idl_text=_LOCALIZATION_IDL,
    version_hash="ef0173a98996e8c2",
    operations={
        "odometry": OperationSpec(
            name="odometry",
            method="odometry",
            kind="operation",
            parameters=(),
            args_model=_Localization_odometry_Args,
            reply_model=_Localization_odometry_Reply,
            has_result=True,
            timeout_s=0.2,
            doc="The last estimate: pose, velocity, validity and the time stamp of its frame.",
        ),
        "last_state": OperationSpec(
            name="last_state",
            method="last_state",
            kind="operation",
            parameters=(),
            args_model=_Localization_last_state_Args,
            reply_model=_Localization_last_state_Reply,
            has_result=True,
            timeout_s=0.2,
            doc="The last estimate with its diagnostics (dots used, source, reason).",
        ),
        "reset": OperationSpec(
            name="reset",
            method="reset",
            kind="operation",
            parameters=(),
            args_model=_Localization_reset_Args,
            reply_model=_Localization_reset_Reply,
            has_result=False,
            doc="Forget the previous frames (tracking prior, filter): the next position needs a global mark.",
        ),
        "_get_state": OperationSpec(
            name="_get_state",
            method="state",
            kind="getter",
            parameters=(),
            args_model=_Localization_get_state_Args,
            reply_model=_Localization_get_state_Reply,
            has_result=True,
            allowed_when_disabled=True,
        ),
    },
    period_s=0.08,
    priority=35,
    published=("state",),
)


class LocalizationSkeleton(Skeleton):
    """IDL interface ``sensors::Localization``.

    Periodic thread: default period 0.08 s, priority 35.
    """

    interface = LOCALIZATION_INTERFACE

    @abstractmethod
    def step(self, tick: Tick) -> None:
        """One step of the periodic thread, every period (see ``tick``)."""

    @abstractmethod
    def odometry(self) -> Odometry:
        """The last estimate: pose, velocity, validity and the time stamp of its frame."""

    @abstractmethod
    def last_state(self) -> LocalizationState:
        """The last estimate with its diagnostics (dots used, source, reason)."""

    @abstractmethod
    def reset(self) -> None:
        """Forget the previous frames (tracking prior, filter): the next position needs a global mark."""

    @abstractmethod
    def state(self) -> LocalizationState:
        """IDL ``@published readonly attribute sensors::LocalizationState state;``."""


class LocalizationStub(Stub):
    """IDL interface ``sensors::Localization``."""

    interface = LOCALIZATION_INTERFACE

    def odometry(self, *, timeout: float | None = None) -> Odometry:
        """The last estimate: pose, velocity, validity and the time stamp of its frame."""
        return self._call["odometry"]({}, timeout).result

    def last_state(self, *, timeout: float | None = None) -> LocalizationState:
        """The last estimate with its diagnostics (dots used, source, reason)."""
        return self._call["last_state"]({}, timeout).result

    def reset(self, *, timeout: float | None = None) -> None:
        """Forget the previous frames (tracking prior, filter): the next position needs a global mark."""
        self._call["reset"]({}, timeout)

    def state(self, *, timeout: float | None = None) -> LocalizationState:
        """IDL ``@published readonly attribute sensors::LocalizationState state;``."""
        return self._call["_get_state"]({}, timeout).result
