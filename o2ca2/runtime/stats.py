"""Running statistics of durations: count, mean, p50, p99, max over a bounded window."""

from __future__ import annotations

import threading
from collections import deque

from pydantic import BaseModel

__all__ = ["DurationStats", "Summary"]


class Summary(BaseModel):
    """A statistics snapshot [s]; ``count`` covers all samples, percentiles the last window."""

    count: int = 0
    mean_s: float = 0.0
    p50_s: float = 0.0
    p99_s: float = 0.0
    max_s: float = 0.0


class DurationStats:
    """Thread-safe accumulator of durations [s]; percentiles over the last ``window`` samples."""

    def __init__(self, window: int = 2000) -> None:
        self._lock = threading.Lock()
        self._window: deque[float] = deque(maxlen=window)
        self._count = 0
        self._total = 0.0
        self._max = 0.0

    def add(self, value_s: float) -> None:
        # No lock: deque.append is atomic; the counters may at worst miss a concurrent sample.
        self._window.append(value_s)
        self._count += 1
        self._total += value_s
        if value_s > self._max:
            self._max = value_s

    def summary(self) -> Summary:
        with self._lock:
            if not self._count:
                return Summary()
            ordered = sorted(list(self._window))
            count, total, peak = self._count, self._total, self._max

        def pct(q: float) -> float:
            return ordered[min(len(ordered) - 1, int(q * (len(ordered) - 1) + 0.5))]

        return Summary(
            count=count, mean_s=total / count, p50_s=pct(0.5), p99_s=pct(0.99), max_s=peak
        )
