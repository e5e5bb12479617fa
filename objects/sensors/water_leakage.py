"""Water leakage detection (thesis §6.1.3, §6.4.2): requests thread only, five digital sensors.

Sensors, in the device's order: inside the cases of thrusters X1, X2, Z1, Z2, and in the lower part
of the hull. :meth:`WaterLeakage.state` reads the device every time it is asked; the first reading
that finds water publishes a ``water_leak`` notification at once (``data``: which sensors), and
the first dry reading after it a ``water_leak_cleared``. The object has no periodic thread, as in
the thesis: its client, the low-level controller, reads it every 0.1 s, which bounds the alarm
latency.

The device is the simulator's water-sensors object (or real hardware): anything with ``read()``
returning ``wet``, the five booleans in the order above.
"""

from __future__ import annotations

from typing import Any, Protocol

from idl.sensors.water_leakage import LeakSensorsUnavailable, LeakState, WaterLeakageSkeleton
from objects.controllers.link import Link, LinkDown

__all__ = ["SENSOR_NAMES", "WATER_SENSORS_STUB", "WaterLeakage", "WaterSensorsLike"]

SENSOR_NAMES: tuple[str, ...] = ("thruster_x1", "thruster_x2", "thruster_z1", "thruster_z2", "hull")
WATER_SENSORS_STUB = "idl.devices.water_sensors:WaterSensorsStub"
"""Where the simulator's generated water-sensors stub lives (resolved on first use)."""


class WaterSensorsLike(Protocol):
    """What the object needs from the sensors' device."""

    def read(self) -> Any: ...  # has .wet: five booleans in SENSOR_NAMES order


class WaterLeakage(WaterLeakageSkeleton):
    """The five leak sensors; publishes an alarm as soon as a reading finds water."""

    def __init__(
        self,
        sensors: str | WaterSensorsLike = "water_sensors",
        sensors_stub: str = WATER_SENSORS_STUB,
    ) -> None:
        self._device: Link[WaterSensorsLike] = Link(sensors, sensors_stub, owner=self)
        self._wet_before: tuple[str, ...] = ()

    def state(self) -> LeakState:
        try:
            raw = self._device.call("read")
        except LinkDown as exc:
            raise LeakSensorsUnavailable(reason=str(exc)) from None
        wet = tuple(bool(v) for v in raw.wet)
        if len(wet) != len(SENSOR_NAMES):
            raise LeakSensorsUnavailable(
                reason=f"{self._device.name}: expected {len(SENSOR_NAMES)} sensors, got {len(wet)}"
            )
        values = dict(zip(SENSOR_NAMES, wet, strict=True))
        now_wet = tuple(name for name, is_wet in values.items() if is_wet)
        self._report(now_wet)
        return LeakState(**values, leak=bool(now_wet), stamp_s=self.clock.now())

    def _report(self, now_wet: tuple[str, ...]) -> None:
        if now_wet and now_wet != self._wet_before:
            self.notify(
                "water_leak",
                f"{self.object_name or 'water_leakage'}: water detected by {', '.join(now_wet)}",
                sensors=list(now_wet),
            )
        elif not now_wet and self._wet_before:
            self.notify("water_leak_cleared", f"{self.object_name}: all sensors dry", sensors=[])
        self._wet_before = now_wet
