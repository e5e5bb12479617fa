# Generated from idl/devices/camera.idl by o2ca2 0.1 — do not edit.
"""Camera device (frame grabber) of URIS: the forward colour camera (camera_forward, BGR, 3
channels) and the downward B/W camera (camera_downward, 1 channel), 12.5 frames per second
(thesis §6.2, §6.3). Pixels travel as raw bytes, row-major, top row first, no padding.
"""

from __future__ import annotations

from abc import abstractmethod

from o2ca2.errors import IdlException
from o2ca2.generated_runtime import IdlStruct, Octet, UInt16, UInt32
from o2ca2.interface import InterfaceSpec, OperationSpec, Skeleton, Stub, Tick

__all__ = [
    "CAMERA_INTERFACE",
    "CameraInfo",
    "CameraSkeleton",
    "CameraStub",
    "Frame",
    "NoFrame",
    "NoFrameFields",
]


class NoFrameFields(IdlStruct):
    """Members of the IDL exception ``devices::NoFrame``."""

    reason: str = ""


class NoFrame(IdlException):
    """No frame has been taken yet."""

    idl_name = "devices::NoFrame"
    fields_model = NoFrameFields
    reason: str


class Frame(IdlStruct):
    """One image."""

    data: bytes = b""
    """width_px * height_px * channels bytes (BGR order for colour)"""
    width_px: UInt16 = 0
    height_px: UInt16 = 0
    channels: Octet = 0
    """1 (mono8) or 3 (bgr8)"""
    encoding: str = ""
    """'mono8' or 'bgr8'"""
    stamp_s: float = 0.0
    """o2ca2 clock time of the exposure [s]"""
    number: UInt32 = 0
    """0, 1, 2, … since the camera started"""


class CameraInfo(IdlStruct):
    """What a client needs to know about the camera (not its calibration: vision objects use
    their own calibrated camera file).
    """

    name: str = ""
    """'forward' or 'downward'"""
    width_px: UInt16 = 0
    height_px: UInt16 = 0
    channels: Octet = 0
    encoding: str = ""
    period_s: float = 0.0
    """frame period [s]"""


class _Camera_grab_Args(IdlStruct):
    """Arguments of ``devices::Camera::grab``."""


class _Camera_grab_Reply(IdlStruct):
    """Reply of ``devices::Camera::grab``."""

    result: Frame


class _Camera_info_Args(IdlStruct):
    """Arguments of ``devices::Camera::info``."""


class _Camera_info_Reply(IdlStruct):
    """Reply of ``devices::Camera::info``."""

    result: CameraInfo


class _Camera_get_frame_Args(IdlStruct):
    """Arguments of ``devices::Camera::_get_frame``."""


class _Camera_get_frame_Reply(IdlStruct):
    """Reply of ``devices::Camera::_get_frame``."""

    result: Frame


_CAMERA_IDL = (
    "@period(value=0.02) @priority(value=30) interface devices::Camera {\n"
    "  @timeout(value=0.3) devices::Frame grab() raises (devices::NoFrame);\n"
    "  @timeout(value=0.2) devices::CameraInfo info();\n"
    "  readonly attribute devices::Frame frame;\n"
    "};\n"
    "struct devices::CameraInfo {\n"
    "  string name;\n"
    "  uint16 width_px;\n"
    "  uint16 height_px;\n"
    "  octet channels;\n"
    "  string encoding;\n"
    '  @unit(value="s") double period_s;\n'
    "};\n"
    "struct devices::Frame {\n"
    "  sequence<octet> data;\n"
    "  uint16 width_px;\n"
    "  uint16 height_px;\n"
    "  octet channels;\n"
    "  string encoding;\n"
    '  @unit(value="s") double stamp_s;\n'
    "  uint32 number;\n"
    "};\n"
    "exception devices::NoFrame {\n"
    "  string reason;\n"
    "};\n"
)

CAMERA_INTERFACE = InterfaceSpec(
    name="devices::Camera",
    idl_text=_CAMERA_IDL,
    version_hash="1c4e464c08f28739",
    operations={
        "grab": OperationSpec(
            name="grab",
            method="grab",
            kind="operation",
            parameters=(),
            args_model=_Camera_grab_Args,
            reply_model=_Camera_grab_Reply,
            has_result=True,
            raises=(NoFrame,),
            timeout_s=0.3,
            doc="The latest frame.",
        ),
        "info": OperationSpec(
            name="info",
            method="info",
            kind="operation",
            parameters=(),
            args_model=_Camera_info_Args,
            reply_model=_Camera_info_Reply,
            has_result=True,
            timeout_s=0.2,
        ),
        "_get_frame": OperationSpec(
            name="_get_frame",
            method="frame",
            kind="getter",
            parameters=(),
            args_model=_Camera_get_frame_Args,
            reply_model=_Camera_get_frame_Reply,
            has_result=True,
            allowed_when_disabled=True,
            doc="The latest frame, published once per new frame (binary payload).",
        ),
    },
    period_s=0.02,
    priority=30,
    exceptions={
        "devices::NoFrame": NoFrame,
    },
)


class CameraSkeleton(Skeleton):
    """IDL interface ``devices::Camera``.

    Periodic thread: default period 0.02 s, priority 30.
    """

    interface = CAMERA_INTERFACE

    @abstractmethod
    def step(self, tick: Tick) -> None:
        """One step of the periodic thread, every period (see ``tick``)."""

    @abstractmethod
    def grab(self) -> Frame:
        """The latest frame.

        Raises: NoFrame.
        """

    @abstractmethod
    def info(self) -> CameraInfo:
        """IDL ``@timeout(value=0.2) devices::CameraInfo info();``."""

    @abstractmethod
    def frame(self) -> Frame:
        """The latest frame, published once per new frame (binary payload)."""


class CameraStub(Stub):
    """IDL interface ``devices::Camera``."""

    interface = CAMERA_INTERFACE

    def grab(self, *, timeout: float | None = None) -> Frame:
        """The latest frame.

        Raises: NoFrame.
        """
        return self._call["grab"]({}, timeout).result

    def info(self, *, timeout: float | None = None) -> CameraInfo:
        """IDL ``@timeout(value=0.2) devices::CameraInfo info();``."""
        return self._call["info"]({}, timeout).result

    def frame(self, *, timeout: float | None = None) -> Frame:
        """The latest frame, published once per new frame (binary payload)."""
        return self._call["_get_frame"]({}, timeout).result
