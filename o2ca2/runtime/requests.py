"""The requests side of a servant: its bounded queue, queued requests and counters."""

from __future__ import annotations

import queue
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from pydantic import BaseModel

from o2ca2.runtime.stats import DurationStats
from o2ca2.transport.base import IncomingQuery

if TYPE_CHECKING:
    from o2ca2.runtime.dispatch import Dispatch

__all__ = ["BoundedQueue", "Request", "Stats"]


@dataclass
class Stats:
    steps: int = 0
    overruns: int = 0
    missed_periods: int = 0
    step_errors: int = 0
    requests: int = 0
    request_errors: int = 0
    busy: int = 0
    lateness: DurationStats = field(default_factory=DurationStats)
    execution: DurationStats = field(default_factory=DurationStats)
    latency: DurationStats = field(default_factory=DurationStats)


# One queued request, built on the transport thread for every call: a plain tuple (no Python
# frame to build it) of the operation's Dispatch (o2ca2.runtime.dispatch), the query (None: an
# in-process oneway call), the arguments (already validated in-process, or None: decode them
# from the query) and the enqueue time (perf_counter [s]).
Request = tuple["Dispatch", IncomingQuery | None, BaseModel | None, float]


class BoundedQueue(queue.SimpleQueue):  # type: ignore[type-arg]
    """A bounded FIFO: ``queue.SimpleQueue`` (C, about twice as fast to wake as ``Queue``, and
    its ``get`` runs without a Python frame) plus a size limit on ``put_nowait``."""

    def __init__(self, maxsize: int) -> None:
        super().__init__()
        self.maxsize = maxsize

    def put_nowait(self, item: Request | None) -> None:
        """Enqueue, or raise ``queue.Full`` (``None``, the stop marker, always fits)."""
        if item is not None and self.qsize() >= self.maxsize:
            raise queue.Full
        self.put(item)
