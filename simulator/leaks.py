"""Water-leak sensors: five digital inputs (thesis §6.1.3), in the thruster cases and the hull.

A sensor reads ``True`` once water reaches it; leaks are injected (and cleared, as after
drying the robot) through :class:`LeakSensors`.
"""

from __future__ import annotations

__all__ = ["LEAK_SENSOR_NAMES", "LeakSensors"]

LEAK_SENSOR_NAMES: tuple[str, ...] = (
    "thruster_x1",
    "thruster_x2",
    "thruster_z1",
    "thruster_z2",
    "hull",
)
"""The five inputs, in the order of :meth:`LeakSensors.states`."""


class LeakSensors:
    """The five leak inputs."""

    def __init__(self) -> None:
        self._wet = dict.fromkeys(LEAK_SENSOR_NAMES, False)

    @staticmethod
    def _check(name: str) -> str:
        if name not in LEAK_SENSOR_NAMES:
            raise ValueError(f"unknown leak sensor {name!r}; expected one of {LEAK_SENSOR_NAMES}")
        return name

    def inject(self, name: str) -> None:
        """Water reaches sensor ``name``."""
        self._wet[self._check(name)] = True

    def clear(self, name: str | None = None) -> None:
        """Dry sensor ``name`` (all sensors when ``None``)."""
        for n in [self._check(name)] if name is not None else LEAK_SENSOR_NAMES:
            self._wet[n] = False

    def states(self) -> tuple[bool, ...]:
        """The five inputs in :data:`LEAK_SENSOR_NAMES` order (True = water detected)."""
        return tuple(self._wet[n] for n in LEAK_SENSOR_NAMES)
