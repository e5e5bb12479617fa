# Generated from idl/devices/motor_driver.idl by o2ca2 0.1 — do not edit.
"""Motor driver device of one URIS thruster (thesis §6.1.2): the servo amplifier that closes the
speed loop on a tachodynamo and reports speed and current. Served by the simulator as
motor_x1, motor_x2, motor_z1, motor_z2 (it stands for the analog interface of the real robot).
"""

from __future__ import annotations

from abc import abstractmethod

from o2ca2.errors import IdlException
from o2ca2.generated_runtime import IdlStruct
from o2ca2.interface import InterfaceSpec, OperationSpec, ParameterSpec, Skeleton, Stub

__all__ = [
    "MOTOR_DRIVER_INTERFACE",
    "MotorDriverSkeleton",
    "MotorDriverStub",
    "MotorState",
    "SpeedOutOfRange",
    "SpeedOutOfRangeFields",
]


class SpeedOutOfRangeFields(IdlStruct):
    """Members of the IDL exception ``devices::SpeedOutOfRange``."""

    value: float = 0.0
    """requested set-point [rpm]"""
    limit: float = 0.0
    """largest allowed magnitude [rpm]"""


class SpeedOutOfRange(IdlException):
    """A speed set-point that is not a number or exceeds the motor's range (rejected, never clamped)."""

    idl_name = "devices::SpeedOutOfRange"
    fields_model = SpeedOutOfRangeFields
    value: float
    limit: float


class MotorState(IdlStruct):
    """What the servo unit measures."""

    speed_rpm: float = 0.0
    """tachometer reading (with measurement noise) [rpm]"""
    current_a: float = 0.0
    """motor current (blocked propeller: high; lost: low) [A]"""
    setpoint_rpm: float = 0.0
    """set-point the servo follows (0 while disabled) [rpm]"""
    enabled: bool = False
    stamp_s: float = 0.0
    """o2ca2 clock time of the reading [s]"""


class _MotorDriver_set_speed_Args(IdlStruct):
    """Arguments of ``devices::MotorDriver::set_speed``."""

    rpm: float


class _MotorDriver_set_speed_Reply(IdlStruct):
    """Reply of ``devices::MotorDriver::set_speed``."""


class _MotorDriver_enable_Args(IdlStruct):
    """Arguments of ``devices::MotorDriver::enable``."""


class _MotorDriver_enable_Reply(IdlStruct):
    """Reply of ``devices::MotorDriver::enable``."""


class _MotorDriver_disable_Args(IdlStruct):
    """Arguments of ``devices::MotorDriver::disable``."""


class _MotorDriver_disable_Reply(IdlStruct):
    """Reply of ``devices::MotorDriver::disable``."""


class _MotorDriver_read_Args(IdlStruct):
    """Arguments of ``devices::MotorDriver::read``."""


class _MotorDriver_read_Reply(IdlStruct):
    """Reply of ``devices::MotorDriver::read``."""

    result: MotorState


class _MotorDriver_get_max_speed_rpm_Args(IdlStruct):
    """Arguments of ``devices::MotorDriver::_get_max_speed_rpm``."""


class _MotorDriver_get_max_speed_rpm_Reply(IdlStruct):
    """Reply of ``devices::MotorDriver::_get_max_speed_rpm``."""

    result: float


_MOTOR_DRIVER_IDL = (
    "@priority(value=40) interface devices::MotorDriver {\n"
    "  @timeout(value=0.2) void set_speed(in double rpm) raises (devices::SpeedOutOfRange);\n"
    "  @timeout(value=0.2) void enable();\n"
    "  @timeout(value=0.2) void disable();\n"
    "  @timeout(value=0.2) devices::MotorState read();\n"
    "  readonly attribute double max_speed_rpm;\n"
    "};\n"
    "struct devices::MotorState {\n"
    '  @unit(value="rpm") double speed_rpm;\n'
    '  @unit(value="A") double current_a;\n'
    '  @unit(value="rpm") double setpoint_rpm;\n'
    "  boolean enabled;\n"
    '  @unit(value="s") double stamp_s;\n'
    "};\n"
    "exception devices::SpeedOutOfRange {\n"
    "  double value;\n"
    "  double limit;\n"
    "};\n"
)

MOTOR_DRIVER_INTERFACE = InterfaceSpec(
    name="devices::MotorDriver",
    idl_text=_MOTOR_DRIVER_IDL,
    version_hash="5e265a8e6afcf4f6",
    operations={
        "set_speed": OperationSpec(
            name="set_speed",
            method="set_speed",
            kind="operation",
            parameters=(ParameterSpec("rpm", "in", float),),
            args_model=_MotorDriver_set_speed_Args,
            reply_model=_MotorDriver_set_speed_Reply,
            has_result=False,
            raises=(SpeedOutOfRange,),
            timeout_s=0.2,
            doc="New speed set-point [rpm]; the rotor follows it through the servo's first-order loop.",
        ),
        "enable": OperationSpec(
            name="enable",
            method="enable",
            kind="operation",
            parameters=(),
            args_model=_MotorDriver_enable_Args,
            reply_model=_MotorDriver_enable_Reply,
            has_result=False,
            timeout_s=0.2,
            doc="Enable the servo amplifier (set-points are followed again).",
        ),
        "disable": OperationSpec(
            name="disable",
            method="disable",
            kind="operation",
            parameters=(),
            args_model=_MotorDriver_disable_Args,
            reply_model=_MotorDriver_disable_Reply,
            has_result=False,
            timeout_s=0.2,
            doc="Disable the servo amplifier: the motor is driven to 0 rpm.",
        ),
        "read": OperationSpec(
            name="read",
            method="read",
            kind="operation",
            parameters=(),
            args_model=_MotorDriver_read_Args,
            reply_model=_MotorDriver_read_Reply,
            has_result=True,
            timeout_s=0.2,
            doc="Speed and current now.",
        ),
        "_get_max_speed_rpm": OperationSpec(
            name="_get_max_speed_rpm",
            method="max_speed_rpm",
            kind="getter",
            parameters=(),
            args_model=_MotorDriver_get_max_speed_rpm_Args,
            reply_model=_MotorDriver_get_max_speed_rpm_Reply,
            has_result=True,
            allowed_when_disabled=True,
            doc="[rpm]",
        ),
    },
    priority=40,
    exceptions={
        "devices::SpeedOutOfRange": SpeedOutOfRange,
    },
)


class MotorDriverSkeleton(Skeleton):
    """IDL interface ``devices::MotorDriver``."""

    interface = MOTOR_DRIVER_INTERFACE

    @abstractmethod
    def set_speed(self, rpm: float) -> None:
        """New speed set-point [rpm]; the rotor follows it through the servo's first-order loop.

        Raises: SpeedOutOfRange.
        """

    @abstractmethod
    def enable(self) -> None:
        """Enable the servo amplifier (set-points are followed again)."""

    @abstractmethod
    def disable(self) -> None:
        """Disable the servo amplifier: the motor is driven to 0 rpm."""

    @abstractmethod
    def read(self) -> MotorState:
        """Speed and current now."""

    @abstractmethod
    def max_speed_rpm(self) -> float:
        """[rpm]"""


class MotorDriverStub(Stub):
    """IDL interface ``devices::MotorDriver``."""

    interface = MOTOR_DRIVER_INTERFACE

    def set_speed(self, rpm: float, *, timeout: float | None = None) -> None:
        """New speed set-point [rpm]; the rotor follows it through the servo's first-order loop.

        Raises: SpeedOutOfRange.
        """
        self._call["set_speed"]({"rpm": rpm}, timeout)

    def enable(self, *, timeout: float | None = None) -> None:
        """Enable the servo amplifier (set-points are followed again)."""
        self._call["enable"]({}, timeout)

    def disable(self, *, timeout: float | None = None) -> None:
        """Disable the servo amplifier: the motor is driven to 0 rpm."""
        self._call["disable"]({}, timeout)

    def read(self, *, timeout: float | None = None) -> MotorState:
        """Speed and current now."""
        return self._call["read"]({}, timeout).result

    def max_speed_rpm(self, *, timeout: float | None = None) -> float:
        """[rpm]"""
        return self._call["_get_max_speed_rpm"]({}, timeout).result
