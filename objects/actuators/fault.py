"""Propeller fault detection from the servo unit's speed and current (thesis §6.1.3).

"If the current is much higher or much lower than in normal conditions, it may mean that the helix
has been blocked or has been lost." The normal current of a URIS thruster at speed n [rpm] is
modelled as a no-load share growing with |n| plus a propeller load growing with n²::

    I_normal(n) = I_0 |n| / n_max + (I_full - I_0) (n / n_max)^2

(defaults: I_0 = 0.08 A, I_full = 0.83 A at n_max = 1500 rpm, i.e. 20 W at 24 V).

* **blocked**: the set-point asks for at least ``min_rpm`` but the current exceeds
  ``high_factor · I_normal(set-point) + margin_a`` (a held rotor draws the servo's stall current);
* **lost propeller**: the rotor turns at least ``min_rpm`` but the current is below
  ``low_factor · I_normal(speed)`` (no load on the motor).

A condition must hold for ``persistence`` consecutive readings to be reported, and clears after the
same number of normal readings, so speed transients and noise do not raise false alarms.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

__all__ = ["CurrentModel", "FaultMonitor", "PropellerCondition"]


class PropellerCondition(enum.StrEnum):
    NORMAL = "normal"
    BLOCKED = "blocked"
    LOST = "lost"


@dataclass(frozen=True)
class CurrentModel:
    """Normal motor current versus speed: ``no_load_a`` and ``full_load_a`` at ``max_rpm``."""

    no_load_a: float = 0.08
    full_load_a: float = 0.83
    max_rpm: float = 1500.0

    def normal_current_a(self, rpm: float) -> float:
        """Current [A] a healthy thruster draws at ``rpm``."""
        frac = abs(rpm) / self.max_rpm
        return self.no_load_a * min(1.0, frac) + (self.full_load_a - self.no_load_a) * frac * frac


@dataclass
class FaultMonitor:
    """Debounced blocked / lost-propeller detector; feed it every reading with :meth:`update`."""

    model: CurrentModel = CurrentModel()
    min_rpm: float = 300.0
    high_factor: float = 2.0
    margin_a: float = 0.3
    low_factor: float = 0.5
    persistence: int = 3
    condition: PropellerCondition = PropellerCondition.NORMAL
    _candidate: PropellerCondition = PropellerCondition.NORMAL
    _count: int = 0

    def classify(
        self, setpoint_rpm: float, speed_rpm: float, current_a: float
    ) -> PropellerCondition:
        """The condition one reading suggests, without debouncing."""
        if abs(setpoint_rpm) >= self.min_rpm:
            limit = self.high_factor * self.model.normal_current_a(setpoint_rpm) + self.margin_a
            if current_a > limit:
                return PropellerCondition.BLOCKED
        low = self.low_factor * self.model.normal_current_a(speed_rpm)
        if abs(speed_rpm) >= self.min_rpm and current_a < low:
            return PropellerCondition.LOST
        return PropellerCondition.NORMAL

    def update(self, setpoint_rpm: float, speed_rpm: float, current_a: float) -> bool:
        """Feed one reading; return True when :attr:`condition` changed."""
        seen = self.classify(setpoint_rpm, speed_rpm, current_a)
        if seen == self.condition:
            self._candidate, self._count = seen, 0
            return False
        if seen == self._candidate:
            self._count += 1
        else:
            self._candidate, self._count = seen, 1
        if self._count >= self.persistence:
            self.condition, self._count = seen, 0
            return True
        return False
