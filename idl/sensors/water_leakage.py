# Generated from idl/sensors/water_leakage.idl by o2ca2 0.1 — do not edit.
"""Water leakage detection (thesis §6.1.3, §6.4.2): five conductivity sensors, one inside each
thruster case and one in the lower part of the hull. Requests thread only.
"""

from __future__ import annotations

from abc import abstractmethod

from o2ca2.errors import IdlException
from o2ca2.generated_runtime import IdlStruct
from o2ca2.interface import InterfaceSpec, OperationSpec, Skeleton, Stub

__all__ = [
    "WATER_LEAKAGE_INTERFACE",
    "LeakSensorsUnavailable",
    "LeakSensorsUnavailableFields",
    "LeakState",
    "WaterLeakageSkeleton",
    "WaterLeakageStub",
]


class LeakSensorsUnavailableFields(IdlStruct):
    """Members of the IDL exception ``sensors::LeakSensorsUnavailable``."""

    reason: str = ""


class LeakSensorsUnavailable(IdlException):
    """The sensors' device did not answer."""

    idl_name = "sensors::LeakSensorsUnavailable"
    fields_model = LeakSensorsUnavailableFields
    reason: str


class LeakState(IdlStruct):
    """State of the five sensors (true = water detected)."""

    thruster_x1: bool = False
    thruster_x2: bool = False
    thruster_z1: bool = False
    thruster_z2: bool = False
    hull: bool = False
    leak: bool = False
    """any of the five"""
    stamp_s: float = 0.0
    """o2ca2 clock time of the reading [s]"""


class _WaterLeakage_state_Args(IdlStruct):
    """Arguments of ``sensors::WaterLeakage::state``."""


class _WaterLeakage_state_Reply(IdlStruct):
    """Reply of ``sensors::WaterLeakage::state``."""

    result: LeakState


_WATER_LEAKAGE_IDL = (
    "@priority(value=30) interface sensors::WaterLeakage {\n"
    "  @timeout(value=0.2) sensors::LeakState state() raises (sensors::LeakSensorsUnavailable);\n"
    "};\n"
    "exception sensors::LeakSensorsUnavailable {\n"
    "  string reason;\n"
    "};\n"
    "struct sensors::LeakState {\n"
    "  boolean thruster_x1;\n"
    "  boolean thruster_x2;\n"
    "  boolean thruster_z1;\n"
    "  boolean thruster_z2;\n"
    "  boolean hull;\n"
    "  boolean leak;\n"
    "  double stamp_s;\n"
    "};\n"
)

WATER_LEAKAGE_INTERFACE = InterfaceSpec(
    name="sensors::WaterLeakage",
    idl_text=_WATER_LEAKAGE_IDL,
    version_hash="94303337d6546234",
    operations={
        "state": OperationSpec(
            name="state",
            method="state",
            kind="operation",
            parameters=(),
            args_model=_WaterLeakage_state_Args,
            reply_model=_WaterLeakage_state_Reply,
            has_result=True,
            raises=(LeakSensorsUnavailable,),
            timeout_s=0.2,
            doc='Read the five sensors now; any wet sensor also publishes a "water_leak" notification.',
        ),
    },
    priority=30,
    exceptions={
        "sensors::LeakSensorsUnavailable": LeakSensorsUnavailable,
    },
)


class WaterLeakageSkeleton(Skeleton):
    """IDL interface ``sensors::WaterLeakage``."""

    interface = WATER_LEAKAGE_INTERFACE

    @abstractmethod
    def state(self) -> LeakState:
        """Read the five sensors now; any wet sensor also publishes a "water_leak" notification.

        Raises: LeakSensorsUnavailable.
        """


class WaterLeakageStub(Stub):
    """IDL interface ``sensors::WaterLeakage``."""

    interface = WATER_LEAKAGE_INTERFACE

    def state(self, *, timeout: float | None = None) -> LeakState:
        """Read the five sensors now; any wet sensor also publishes a "water_leak" notification.

        Raises: LeakSensorsUnavailable.
        """
        return self._call["state"]({}, timeout).result
