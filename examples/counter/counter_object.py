"""The counter object: implements the skeleton the compiler generated from ``counter.idl``.

The runtime runs ``add``/``reset`` on the object's requests thread and ``step`` on its periodic
thread (every 0.5 s, the IDL's ``@period``), never both at once: no locks here.
"""

from __future__ import annotations

import o2ca2
from examples.counter.counter import CounterSkeleton, Reading, TooBig

__all__ = ["Counter"]


class Counter(CounterSkeleton):
    """A count that refuses to pass ``limit``, publishing its rate of additions every period."""

    def __init__(self, limit: int = 1000) -> None:
        if limit <= 0:
            raise ValueError(f"Counter: limit must be > 0, got {limit}")
        self._limit = limit
        self._count = 0
        self._additions = 0  # since the last step
        self._reading = Reading()

    def add(self, n: int) -> int:
        if self._count + n > self._limit:
            raise TooBig(count=self._count, limit=self._limit)
        self._count += n
        self._additions += 1
        return self._count

    def reset(self) -> None:
        self._count = 0

    def reading(self) -> Reading:
        return self._reading

    def step(self, tick: o2ca2.Tick) -> None:
        # published after this step (the IDL's @published)
        rate = self._additions / tick.period_s
        self._reading = Reading(count=self._count, rate_per_s=rate, stamp_s=tick.scheduled_s)
        self._additions = 0
