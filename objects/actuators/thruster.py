"""One URIS thruster (thesis §6.1.2, §6.4.2): requests thread only, drives its motor driver device.

Four instances run on the onboard computer: ``thruster_x1``, ``thruster_x2`` (surge and yaw) and
``thruster_z1``, ``thruster_z2`` (heave and pitch); conventions in
:mod:`objects.controllers.allocation` (positive rpm = positive thrust along +x or +z of the body).

* A set-point outside ±``max_rpm`` (or not a number) is rejected with ``OutOfRange``, never clamped.
* A disabled thruster holds its motor at 0 rpm; set-points received meanwhile are remembered but
  not applied, and :meth:`Thruster.enable` restarts from 0 rpm.
* Every exchange with the driver (``set_velocity`` and ``read``) feeds the
  :class:`~objects.actuators.fault.FaultMonitor`; a change of propeller condition publishes a
  ``thruster_fault`` notification (blocked or lost propeller, §6.1.3) or ``thruster_fault_cleared``.

The motor driver is a device object of the simulator (or of real hardware): anything with
``set_speed(rpm)`` and ``read()`` returning ``speed_rpm`` [rpm] and ``current_a`` [A].
"""

from __future__ import annotations

import math
from typing import Any, Protocol

import o2ca2
from idl.actuators.thruster import (
    DriverUnavailable,
    OutOfRange,
    ThrusterFault,
    ThrusterReading,
    ThrusterSkeleton,
)
from objects.actuators.fault import CurrentModel, FaultMonitor, PropellerCondition
from objects.controllers.link import Link, LinkDown

__all__ = ["MOTOR_DRIVER_STUB", "MotorDriverLike", "Thruster"]

MOTOR_DRIVER_STUB = "idl.devices.motor_driver:MotorDriverStub"
"""Where the simulator's generated motor-driver stub lives (resolved on first use)."""

_FAULTS = {
    PropellerCondition.NORMAL: ThrusterFault.FAULT_NONE,
    PropellerCondition.BLOCKED: ThrusterFault.FAULT_BLOCKED,
    PropellerCondition.LOST: ThrusterFault.FAULT_LOST_PROPELLER,
}


class MotorDriverLike(Protocol):
    """What a thruster needs from its motor driver device (``enable``/``disable`` optional)."""

    def set_speed(self, rpm: float) -> None: ...

    def read(self) -> Any: ...  # has .speed_rpm [rpm] and .current_a [A]


class Thruster(ThrusterSkeleton):
    """One thruster: validated set-points to the motor driver, enable/disable, readings, faults."""

    def __init__(
        self,
        motor: str | MotorDriverLike = "motor_x1",
        max_rpm: float = 1500.0,
        no_load_current_a: float = 0.08,
        full_load_current_a: float = 0.83,
        motor_stub: str = MOTOR_DRIVER_STUB,
    ) -> None:
        if not (max_rpm > 0.0 and math.isfinite(max_rpm)):
            raise ValueError(f"Thruster.max_rpm: must be a positive number, got {max_rpm}")
        self._motor: Link[MotorDriverLike] = Link(motor, motor_stub, owner=self)
        self._max_rpm = float(max_rpm)
        self._monitor = FaultMonitor(
            CurrentModel(no_load_current_a, full_load_current_a, self._max_rpm)
        )
        self._enabled = True
        self._applied_rpm = 0.0  # what the driver was last told
        self._requested_rpm = 0.0  # last valid set-point received
        self._driver_down = False
        self._last = ThrusterReading(enabled=True)

    # ------------------------------------------------------------------ lifecycle

    def on_start(self) -> None:
        self._try_stop_motor()

    def on_stop(self) -> None:
        self._try_stop_motor()

    def on_disable(self) -> None:
        """Meta-service ``disable`` (if the runtime calls this hook): hold the motor at 0 rpm."""
        self._try_stop_motor()

    # ------------------------------------------------------------------ operations

    def set_velocity(self, rpm: float) -> None:
        if not math.isfinite(rpm) or abs(rpm) > self._max_rpm:
            raise OutOfRange(value=rpm, limit=self._max_rpm)
        self._requested_rpm = float(rpm)
        if not self._enabled:
            return
        self._drive(self._requested_rpm)
        self._measure()

    def enable(self) -> None:
        self._servo("enable")
        self._drive(0.0)
        self._requested_rpm = 0.0
        self._enabled = True

    def disable(self) -> None:
        self._enabled = False
        self._drive(0.0)
        self._servo("disable")

    def read(self) -> ThrusterReading:
        return self._measure()

    def max_rpm(self) -> float:
        return self._max_rpm

    # ------------------------------------------------------------------ internals

    def _drive(self, rpm: float) -> None:
        try:
            self._motor.call("set_speed", rpm)
        except LinkDown as exc:
            self._driver_lost(str(exc))
            raise DriverUnavailable(reason=str(exc)) from None
        except o2ca2.IdlException as exc:  # the driver's own range check (SpeedOutOfRange)
            raise DriverUnavailable(reason=f"{self._motor.name} refused {rpm} rpm: {exc}") from None
        self._applied_rpm = rpm

    def _servo(self, operation: str) -> None:
        """Enable or disable the servo amplifier itself (drivers without it are left alone)."""
        if not hasattr(self._motor.get_or_none(), operation):
            return
        try:
            self._motor.call(operation)
        except LinkDown as exc:
            self._driver_lost(str(exc))
            raise DriverUnavailable(reason=str(exc)) from None

    def _measure(self) -> ThrusterReading:
        try:
            raw = self._motor.call("read")
        except LinkDown as exc:
            self._driver_lost(str(exc))
            raise DriverUnavailable(reason=str(exc)) from None
        if self._driver_down:
            self._driver_down = False
            self.notify("driver_restored", f"{self.object_name}: motor driver answers again")
        speed, current = float(raw.speed_rpm), float(raw.current_a)
        if self._monitor.update(self._applied_rpm, speed, current):
            self._report_condition(speed, current)
        self._last = ThrusterReading(
            setpoint_rpm=self._applied_rpm,
            speed_rpm=speed,
            current_a=current,
            expected_current_a=self._monitor.model.normal_current_a(speed),
            enabled=self._enabled,
            fault=_FAULTS[self._monitor.condition],
            stamp_s=self.clock.now(),
        )
        return self._last

    def _report_condition(self, speed: float, current: float) -> None:
        condition = self._monitor.condition
        data = {
            "condition": condition.value,
            "setpoint_rpm": self._applied_rpm,
            "speed_rpm": speed,
            "current_a": current,
            "expected_current_a": self._monitor.model.normal_current_a(self._applied_rpm),
        }
        if condition is PropellerCondition.NORMAL:
            self.notify("thruster_fault_cleared", f"{self.object_name}: propeller normal", **data)
            return
        what = "blocked propeller" if condition is PropellerCondition.BLOCKED else "lost propeller"
        self.notify(
            "thruster_fault",
            f"{self.object_name}: {what} (set-point {self._applied_rpm:.0f} rpm, speed "
            f"{speed:.0f} rpm, current {current:.2f} A)",
            **data,
        )

    def _driver_lost(self, reason: str) -> None:
        if not self._driver_down:
            self._driver_down = True
            self.notify("driver_unavailable", f"{self.object_name}: {reason}")

    def _try_stop_motor(self) -> None:
        try:
            self._motor.call("set_speed", 0.0)
            self._applied_rpm = 0.0
        except LinkDown:
            pass
