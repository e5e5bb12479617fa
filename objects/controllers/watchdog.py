"""Set-point watchdog: a set-point older than a maximum age counts as zero (issue 5, safety).

The low-level controller keeps the last set-points received from the high-level controller with the
time they arrived on the o2ca2 clock. If the high-level controller stops sending (crash, network
loss), the set-points expire after ``max_age_s`` [s] and the vehicle is brought to rest instead of
running on the last command.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

__all__ = ["SetpointWatchdog", "WatchedValue"]


@dataclass(frozen=True)
class WatchedValue:
    """What :meth:`SetpointWatchdog.read` returns: the values to use, their age [s], staleness."""

    values: tuple[float, ...]
    age_s: float  # inf before the first set-point
    stale: bool


class SetpointWatchdog:
    """Holds a vector of set-points and their arrival time; reads zeros once they are too old."""

    def __init__(self, size: int, max_age_s: float = 1.0) -> None:
        if size < 1:
            raise ValueError(f"SetpointWatchdog.size: must be >= 1, got {size}")
        self._size = size
        self._values: tuple[float, ...] = (0.0,) * size
        self._stamp_s: float | None = None
        self.max_age_s = max_age_s

    @property
    def max_age_s(self) -> float:
        return self._max_age_s

    @max_age_s.setter
    def max_age_s(self, value: float) -> None:
        if not (value > 0.0 and not math.isnan(value)):
            raise ValueError(f"SetpointWatchdog.max_age_s: must be > 0 s, got {value}")
        self._max_age_s = value

    def set(self, values: Sequence[float], now_s: float) -> None:
        """Store new set-points received at ``now_s`` [s]."""
        if len(values) != self._size:
            raise ValueError(
                f"SetpointWatchdog.set: expected {self._size} values, got {len(values)}"
            )
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"SetpointWatchdog.set: values must be finite, got {tuple(values)}")
        self._values = tuple(float(v) for v in values)
        self._stamp_s = now_s

    def clear(self) -> None:
        """Forget the set-points (they read as zero and stale until the next :meth:`set`)."""
        self._values = (0.0,) * self._size
        self._stamp_s = None

    def read(self, now_s: float) -> WatchedValue:
        """The set-points to apply at ``now_s``: the stored ones, or zeros when stale."""
        if self._stamp_s is None:
            return WatchedValue((0.0,) * self._size, math.inf, True)
        age = max(0.0, now_s - self._stamp_s)
        if age > self._max_age_s:
            return WatchedValue((0.0,) * self._size, age, True)
        return WatchedValue(self._values, age, False)
