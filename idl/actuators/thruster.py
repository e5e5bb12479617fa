# Generated from idl/actuators/thruster.idl by o2ca2 0.1 — do not edit.
"""One URIS thruster actuator (thesis §6.1.2, §6.4.2): X1, X2 (surge, yaw), Z1, Z2 (heave, pitch).
Requests thread only. Drives its motor driver device; monitors speed and current for faults.
"""

from __future__ import annotations

import enum
from abc import abstractmethod

from o2ca2.errors import IdlException
from o2ca2.generated_runtime import IdlStruct
from o2ca2.interface import InterfaceSpec, OperationSpec, ParameterSpec, Skeleton, Stub

__all__ = [
    "THRUSTER_INTERFACE",
    "DriverUnavailable",
    "DriverUnavailableFields",
    "OutOfRange",
    "OutOfRangeFields",
    "ThrusterFault",
    "ThrusterReading",
    "ThrusterSkeleton",
    "ThrusterStub",
]


class OutOfRangeFields(IdlStruct):
    """Members of the IDL exception ``actuators::OutOfRange``."""

    value: float = 0.0
    """requested set-point [rpm]"""
    limit: float = 0.0
    """largest allowed magnitude [rpm]"""


class OutOfRange(IdlException):
    """A set-point outside the motor's range (it is rejected, never clamped)."""

    idl_name = "actuators::OutOfRange"
    fields_model = OutOfRangeFields
    value: float
    limit: float


class DriverUnavailableFields(IdlStruct):
    """Members of the IDL exception ``actuators::DriverUnavailable``."""

    reason: str = ""


class DriverUnavailable(IdlException):
    """The motor driver device did not answer."""

    idl_name = "actuators::DriverUnavailable"
    fields_model = DriverUnavailableFields
    reason: str


class ThrusterFault(enum.IntEnum):
    """Propeller condition inferred from the motor current (thesis §6.1.3)."""

    FAULT_NONE = 0
    FAULT_BLOCKED = 1
    FAULT_LOST_PROPELLER = 2
    FAULT_NO_DRIVER = 3


class ThrusterReading(IdlStruct):
    """IDL struct ``actuators::ThrusterReading``."""

    setpoint_rpm: float = 0.0
    """set-point sent to the driver (0 while disabled) [rpm]"""
    speed_rpm: float = 0.0
    """measured by the servo unit's tachometer [rpm]"""
    current_a: float = 0.0
    """measured motor current [A]"""
    expected_current_a: float = 0.0
    """normal current for the measured speed [A]"""
    enabled: bool = False
    fault: ThrusterFault = ThrusterFault.FAULT_NONE
    stamp_s: float = 0.0
    """o2ca2 clock time of the measurement [s]"""


class _Thruster_set_velocity_Args(IdlStruct):
    """Arguments of ``actuators::Thruster::set_velocity``."""

    rpm: float


class _Thruster_set_velocity_Reply(IdlStruct):
    """Reply of ``actuators::Thruster::set_velocity``."""


class _Thruster_enable_Args(IdlStruct):
    """Arguments of ``actuators::Thruster::enable``."""


class _Thruster_enable_Reply(IdlStruct):
    """Reply of ``actuators::Thruster::enable``."""


class _Thruster_disable_Args(IdlStruct):
    """Arguments of ``actuators::Thruster::disable``."""


class _Thruster_disable_Reply(IdlStruct):
    """Reply of ``actuators::Thruster::disable``."""


class _Thruster_read_Args(IdlStruct):
    """Arguments of ``actuators::Thruster::read``."""


class _Thruster_read_Reply(IdlStruct):
    """Reply of ``actuators::Thruster::read``."""

    result: ThrusterReading


class _Thruster_get_max_rpm_Args(IdlStruct):
    """Arguments of ``actuators::Thruster::_get_max_rpm``."""


class _Thruster_get_max_rpm_Reply(IdlStruct):
    """Reply of ``actuators::Thruster::_get_max_rpm``."""

    result: float


_THRUSTER_IDL = (
    "@priority(value=20) interface actuators::Thruster {\n"
    "  @timeout(value=0.2) void set_velocity(in double rpm) raises (actuators::OutOfRange, actuators::DriverUnavailable);\n"
    "  @timeout(value=0.2) void enable() raises (actuators::DriverUnavailable);\n"
    "  @timeout(value=0.2) void disable() raises (actuators::DriverUnavailable);\n"
    "  @timeout(value=0.2) actuators::ThrusterReading read() raises (actuators::DriverUnavailable);\n"
    "  readonly attribute double max_rpm;\n"
    "};\n"
    "exception actuators::DriverUnavailable {\n"
    "  string reason;\n"
    "};\n"
    "exception actuators::OutOfRange {\n"
    "  double value;\n"
    "  double limit;\n"
    "};\n"
    "enum actuators::ThrusterFault { FAULT_NONE=0, FAULT_BLOCKED=1, FAULT_LOST_PROPELLER=2, FAULT_NO_DRIVER=3 };\n"
    "struct actuators::ThrusterReading {\n"
    "  double setpoint_rpm;\n"
    "  double speed_rpm;\n"
    "  double current_a;\n"
    "  double expected_current_a;\n"
    "  boolean enabled;\n"
    "  actuators::ThrusterFault fault;\n"
    "  double stamp_s;\n"
    "};\n"
)

THRUSTER_INTERFACE = InterfaceSpec(
    name="actuators::Thruster",
    idl_text=_THRUSTER_IDL,
    version_hash="ba6798897ef265ac",
    operations={
        "set_velocity": OperationSpec(
            name="set_velocity",
            method="set_velocity",
            kind="operation",
            parameters=(ParameterSpec("rpm", "in", float),),
            args_model=_Thruster_set_velocity_Args,
            reply_model=_Thruster_set_velocity_Reply,
            has_result=False,
            raises=(OutOfRange, DriverUnavailable),
            timeout_s=0.2,
            doc="New velocity set-point [rpm], |rpm| <= max_rpm; ignored (held at 0) while disabled.",
        ),
        "enable": OperationSpec(
            name="enable",
            method="enable",
            kind="operation",
            parameters=(),
            args_model=_Thruster_enable_Args,
            reply_model=_Thruster_enable_Reply,
            has_result=False,
            raises=(DriverUnavailable,),
            timeout_s=0.2,
            doc="Enable the thruster: set-points are applied again.",
        ),
        "disable": OperationSpec(
            name="disable",
            method="disable",
            kind="operation",
            parameters=(),
            args_model=_Thruster_disable_Args,
            reply_model=_Thruster_disable_Reply,
            has_result=False,
            raises=(DriverUnavailable,),
            timeout_s=0.2,
            doc="Disable the thruster: the motor is driven to 0 rpm and held there.",
        ),
        "read": OperationSpec(
            name="read",
            method="read",
            kind="operation",
            parameters=(),
            args_model=_Thruster_read_Args,
            reply_model=_Thruster_read_Reply,
            has_result=True,
            raises=(DriverUnavailable,),
            timeout_s=0.2,
            doc="Read the real velocity and current from the driver (and update the fault state).",
        ),
        "_get_max_rpm": OperationSpec(
            name="_get_max_rpm",
            method="max_rpm",
            kind="getter",
            parameters=(),
            args_model=_Thruster_get_max_rpm_Args,
            reply_model=_Thruster_get_max_rpm_Reply,
            has_result=True,
            allowed_when_disabled=True,
            doc="[rpm]",
        ),
    },
    priority=20,
    exceptions={
        "actuators::DriverUnavailable": DriverUnavailable,
        "actuators::OutOfRange": OutOfRange,
    },
)


class ThrusterSkeleton(Skeleton):
    """IDL interface ``actuators::Thruster``."""

    interface = THRUSTER_INTERFACE

    @abstractmethod
    def set_velocity(self, rpm: float) -> None:
        """New velocity set-point [rpm], |rpm| <= max_rpm; ignored (held at 0) while disabled.

        Raises: OutOfRange, DriverUnavailable.
        """

    @abstractmethod
    def enable(self) -> None:
        """Enable the thruster: set-points are applied again.

        Raises: DriverUnavailable.
        """

    @abstractmethod
    def disable(self) -> None:
        """Disable the thruster: the motor is driven to 0 rpm and held there.

        Raises: DriverUnavailable.
        """

    @abstractmethod
    def read(self) -> ThrusterReading:
        """Read the real velocity and current from the driver (and update the fault state).

        Raises: DriverUnavailable.
        """

    @abstractmethod
    def max_rpm(self) -> float:
        """[rpm]"""


class ThrusterStub(Stub):
    """IDL interface ``actuators::Thruster``."""

    interface = THRUSTER_INTERFACE

    def set_velocity(self, rpm: float, *, timeout: float | None = None) -> None:
        """New velocity set-point [rpm], |rpm| <= max_rpm; ignored (held at 0) while disabled.

        Raises: OutOfRange, DriverUnavailable.
        """
        self._call["set_velocity"]({"rpm": rpm}, timeout)

    def enable(self, *, timeout: float | None = None) -> None:
        """Enable the thruster: set-points are applied again.

        Raises: DriverUnavailable.
        """
        self._call["enable"]({}, timeout)

    def disable(self, *, timeout: float | None = None) -> None:
        """Disable the thruster: the motor is driven to 0 rpm and held there.

        Raises: DriverUnavailable.
        """
        self._call["disable"]({}, timeout)

    def read(self, *, timeout: float | None = None) -> ThrusterReading:
        """Read the real velocity and current from the driver (and update the fault state).

        Raises: DriverUnavailable.
        """
        return self._call["read"]({}, timeout).result

    def max_rpm(self, *, timeout: float | None = None) -> float:
        """[rpm]"""
        return self._call["_get_max_rpm"]({}, timeout).result
