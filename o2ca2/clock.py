"""The o2ca2 clock: scaled time [s] since one start epoch, the same in every process of a system.

``now()`` is ``(wall - start_epoch) * scale``: with ``scale = 4`` a 0.1 s period lasts 25 ms of wall
time. The wall time comes from ``time.monotonic()`` re-based once on ``time.time()``, so the clock
never jumps when NTP adjusts the wall clock, yet every process (and every host with synchronised
clocks) that shares ``start_epoch`` reads the same value.
"""

from __future__ import annotations

import threading
import time

__all__ = ["Clock", "clock"]


class Clock:
    """Scaled time shared by a system. Thread-safe; reconfigure with :meth:`configure`."""

    def __init__(self, scale: float = 1.0, start_epoch: float | None = None) -> None:
        self._lock = threading.Lock()
        self._scale = 1.0
        self._epoch = 0.0
        self._configured = False
        self._offset = time.time() - time.monotonic()  # monotonic -> epoch seconds [s]
        self.configure(scale, start_epoch)

    def configure(self, scale: float = 1.0, start_epoch: float | None = None) -> None:
        """Set the time scale (> 0) and the start epoch (UNIX time [s]).

        ``start_epoch=None`` keeps the current epoch when the scale does not change (so a second
        system in the same process does not make the clock jump), and restarts the clock at 0 now
        when it does.
        """
        if not scale > 0:
            raise ValueError(f"clock: time scale must be > 0, got {scale!r}")
        with self._lock:
            if start_epoch is not None:
                self._epoch = float(start_epoch)
            elif float(scale) != self._scale or not self._configured:
                self._epoch = time.time()
            self._scale = float(scale)
            self._configured = True

    @property
    def scale(self) -> float:
        """How many o2ca2 seconds pass per wall second."""
        return self._scale

    @property
    def start_epoch(self) -> float:
        """UNIX time [s] at which the o2ca2 clock read 0."""
        return self._epoch

    def now(self) -> float:
        """Scaled seconds since the start epoch [s]."""
        return (time.monotonic() + self._offset - self._epoch) * self._scale

    def to_wall(self, t_s: float) -> float:
        """The ``time.monotonic()`` value at which the clock reads ``t_s``."""
        return t_s / self._scale + self._epoch - self._offset

    def sleep(self, duration_s: float) -> None:
        """Sleep ``duration_s`` o2ca2 seconds (``duration_s / scale`` wall seconds)."""
        if duration_s > 0:
            time.sleep(duration_s / self._scale)

    def sleep_until(self, t_s: float, stop: threading.Event | None = None) -> bool:
        """Sleep until the clock reads ``t_s``; return False if ``stop`` was set meanwhile."""
        while True:
            remaining = self.to_wall(t_s) - time.monotonic()
            if remaining <= 0:
                return True
            if stop is not None:
                if stop.wait(remaining):
                    return False
            else:
                time.sleep(remaining)

    def wall_duration(self, duration_s: float) -> float:
        """Wall seconds that ``duration_s`` o2ca2 seconds last."""
        return duration_s / self._scale


clock = Clock()
"""The process-wide clock; :func:`o2ca2.init` configures it from the system config."""
