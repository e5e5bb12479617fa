# Generated from idl/devices/water_sensors.idl by o2ca2 0.1 — do not edit.
"""Water-leak sensors device (thesis §6.1.3): five digital inputs using the conductivity of water,
inside the cases of thrusters X1, X2, Z1, Z2 and in the lower part of the hull. Served by the
simulator as water_sensors; leaks are injected through the simulation control.
"""

from __future__ import annotations

from abc import abstractmethod
from typing import Annotated

from pydantic import Field

from o2ca2.generated_runtime import IdlStruct, MaxLen
from o2ca2.interface import InterfaceSpec, OperationSpec, Skeleton, Stub

__all__ = [
    "WATER_SENSORS_INTERFACE",
    "LeakInputs",
    "WaterSensorsSkeleton",
    "WaterSensorsStub",
]


class LeakInputs(IdlStruct):
    """IDL struct ``devices::LeakInputs``."""

    wet: Annotated[list[bool], MaxLen(5)] = Field(default_factory=list)
    """thruster_x1, thruster_x2, thruster_z1, thruster_z2, hull"""
    stamp_s: float = 0.0
    """o2ca2 clock time of the reading [s]"""


class _WaterSensors_read_Args(IdlStruct):
    """Arguments of ``devices::WaterSensors::read``."""


class _WaterSensors_read_Reply(IdlStruct):
    """Reply of ``devices::WaterSensors::read``."""

    result: LeakInputs


_WATER_SENSORS_IDL = (
    "@priority(value=40) interface devices::WaterSensors {\n"
    "  @timeout(value=0.2) devices::LeakInputs read();\n"
    "};\n"
    "struct devices::LeakInputs {\n"
    "  sequence<boolean, 5> wet;\n"
    '  @unit(value="s") double stamp_s;\n'
    "};\n"
)

WATER_SENSORS_INTERFACE = InterfaceSpec(
    name="devices::WaterSensors",
    idl_text=_WATER_SENSORS_IDL,
    version_hash="333e46e9d27e2abd",
    operations={
        "read": OperationSpec(
            name="read",
            method="read",
            kind="operation",
            parameters=(),
            args_model=_WaterSensors_read_Args,
            reply_model=_WaterSensors_read_Reply,
            has_result=True,
            timeout_s=0.2,
        ),
    },
    priority=40,
)


class WaterSensorsSkeleton(Skeleton):
    """IDL interface ``devices::WaterSensors``."""

    interface = WATER_SENSORS_INTERFACE

    @abstractmethod
    def read(self) -> LeakInputs:
        """IDL ``@timeout(value=0.2) devices::LeakInputs read();``."""


class WaterSensorsStub(Stub):
    """IDL interface ``devices::WaterSensors``."""

    interface = WATER_SENSORS_INTERFACE

    def read(self, *, timeout: float | None = None) -> LeakInputs:
        """IDL ``@timeout(value=0.2) devices::LeakInputs read();``."""
        return self._call["read"]({}, timeout).result
